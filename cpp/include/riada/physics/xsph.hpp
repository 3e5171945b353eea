// XSPH velocity correction (Monaghan 1994; SPEC §1):
//   dr_a/dt = v_a + eps sum_b (m_b / rhobar_ab) v_ba W_ab,  eps = 0.5 by default.
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct XSPH {
  Real eps;
  bool bounded;  // riada's bound, docs/theory/xsph.md
  // weight of v_ba in the sum for one pair
  RIADA_HD Real weight(Real m_b, Real rhobar, Real w_ab) const { return eps * m_b / rhobar * w_ab; }

  // dr_a/dt = (1 - eps S) v_a + eps sum_b (m_b/rhobar) W_ab v_b with S = sum_b (m_b/rhobar) W_ab:
  // on a regular lattice S < 1, but next to a clumped neighbour S grows past 1/eps and
  // the particle's own velocity drops out of (or reverses in) its motion. Bounded: the
  // correction is divided by S where S > 1, so the own weight never falls below 1 - eps.
  RIADA_HD Real scale(Real S) const { return (bounded && S > Real(1)) ? Real(1) / S : Real(1); }
};

}  // namespace riada::physics
