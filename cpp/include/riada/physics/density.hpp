// Density treatments (SPEC §1 "Density filter").
//  * sigma clip (the paper's statistical filter): after each step, clip every fluid
//    density to [mean - k sigma, mean + k sigma] of all fluid densities (k = 2).
//  * delta-SPH diffusion, Molteni & Colagrossi (2009), added to the continuity sum:
//    D_a = delta h cs sum_b psi_ab . grad_a W_ab V_b,
//    psi_ab = 2 (rho_a - rho_b) r_ab / |r_ab|^2,  V_b = m_b / rho_b;
//    Fourtakas et al. (2019): rho_a - rho_b less its hydrostatic part (below).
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
  Real coef;               // delta * h * cs
  Real g_over_cs2[3] = {};  // rho0 g / cs^2 for Fourtakas et al. (2019); 0: Molteni & Colagrossi
  RIADA_HD static DeltaSPHMolteni2009 make(Real delta, Real h, Real cs) {
    return DeltaSPHMolteni2009{delta * h * cs};
  }
  // r_dot_gradw = r_ab . grad_a W_ab = r2 * f(r); r_ab = r_a - r_b
  RIADA_HD Real term(Real rho_a, Real rho_b, Real r_dot_gradw, Real r2, Real vol_b) const {
    return coef * Real(2) * (rho_a - rho_b) * r_dot_gradw / r2 * vol_b;
  }
  // Fourtakas, Dominguez, Vacondio & Rogers (2019), Comput. Fluids 190: the same with the
  // hydrostatic density difference taken out, rho_a - rho_b - (rho_a^H - rho_b^H), so that
  // a fluid at rest, whose density grows with depth, is not diffused. To first order in
  // rho0 |g| z_ab / B (under 0.1 over 2h in these tanks; the exact Tait form differs by
  // under 0.5 % of the term), rho_a^H - rho_b^H = rho0 g . r_ab / cs^2.
  template <int Dim>
  RIADA_HD Real term(Real rho_a, Real rho_b, const Vec<Dim>& rab, Real r_dot_gradw, Real r2, Real vol_b) const {
    Real hyd = Real(0);
    for (int d = 0; d < Dim; ++d) hyd += g_over_cs2[d] * rab[d];
    return coef * Real(2) * (rho_a - rho_b - hyd) * r_dot_gradw / r2 * vol_b;
  }
};

}  // namespace riada::physics
