// XSPH velocity correction (Monaghan 1994; SPEC §1):
//   dr_a/dt = v_a + eps sum_b (m_b / rhobar_ab) v_ba W_ab,  eps = 0.5 by default.
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct XSPH {
  Real eps;
  // weight of v_ba in the sum for one pair
  RIADA_HD Real weight(Real m_b, Real rhobar, Real w_ab) const { return eps * m_b / rhobar * w_ab; }
};

}  // namespace riada::physics
