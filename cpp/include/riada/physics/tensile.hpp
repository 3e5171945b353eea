// Artificial pressure against the tensile instability, Monaghan (2000), in the form
// of Gray, Monaghan & Swift (2001): the pair term P_a + P_b of the momentum equation
// gets R_ab (W_ab / W(dp))^n, n = 4, with R_a = eps |P_a| where P_a < 0, else 0
// (P = p / rho^2). Off (eps = 0) by default: not in the paper (docs/theory/clumping.md).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct ArtificialPressureMonaghan2000 {
  Real eps, inv_w_dp;  // inv_w_dp = 1 / W(dp)
  RIADA_HD Real term(Real P_a, Real P_b, Real w_ab) const {
    const Real Ra = P_a < Real(0) ? -eps * P_a : Real(0);
    const Real Rb = P_b < Real(0) ? -eps * P_b : Real(0);
    const Real f = w_ab * inv_w_dp;
    const Real f2 = f * f;
    return (Ra + Rb) * f2 * f2;
  }
};

}  // namespace riada::physics
