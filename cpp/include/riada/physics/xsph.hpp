// XSPH velocity correction (Monaghan 1994; SPEC §1):
//   dr_a/dt = v_a + eps sum_b (m_b / rhobar_ab) v_ba W_ab,  eps = 0.5 by default.
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct XSPH {
  Real eps;
  // weight of v_ba in the sum for one pair
  RIADA_HD Real weight(Real m_b, Real rhobar, Real w_ab) const { return eps * m_b / rhobar * w_ab; }

  // Wall guard (riada, docs/theory/xsph.md): inside the Lennard-Jones range of a wall
  // whose normal (into the fluid) is n, the part of the correction dx that points into
  // the wall is dropped. The wall force acts on v, not on the XSPH term; without the
  // guard the neighbours can carry a particle into the wall while its own v points
  // away, and the wall force then drives v up without limit.
  template <int Dim>
  RIADA_HD static Vec<Dim> wall_guard(Vec<Dim> dx, const Vec<Dim>& n) {
    const Real into = dot(dx, n);
    return into < Real(0) ? dx - n * into : dx;
  }
};

}  // namespace riada::physics
