// Density treatments (SPEC §1 "Density filter").
//  * sigma clip (the paper's statistical filter): after each step, clip every fluid
//    density to [mean - k sigma, mean + k sigma] of all fluid densities (k = 2).
//  * delta-SPH diffusion, Molteni & Colagrossi (2009), added to the continuity sum:
//    D_a = delta h cs sum_b psi_ab . grad_a W_ab V_b,
//    psi_ab = 2 (rho_a - rho_b) r_ab / |r_ab|^2,  V_b = m_b / rho_b.
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct SigmaClip {
  Real lo, hi;
  RIADA_HD static SigmaClip make(double mean, double sigma, double k) {
    return SigmaClip{Real(mean - k * sigma), Real(mean + k * sigma)};
  }
  RIADA_HD Real apply(Real rho) const { return rho < lo ? lo : (rho > hi ? hi : rho); }
};

struct DeltaSPHMolteni2009 {
  Real coef;  // delta * h * cs
  RIADA_HD static DeltaSPHMolteni2009 make(Real delta, Real h, Real cs) {
    return DeltaSPHMolteni2009{delta * h * cs};
  }
  // r_dot_gradw = r_ab . grad_a W_ab = r2 * f(r)
  RIADA_HD Real term(Real rho_a, Real rho_b, Real r_dot_gradw, Real r2, Real vol_b) const {
    return coef * Real(2) * (rho_a - rho_b) * r_dot_gradw / r2 * vol_b;
  }
};

}  // namespace riada::physics
