// Tait equation of state (paper eq. 5, SPEC §1):
//   p = rho0 cs^2 / gamma * ((rho/rho0)^gamma - 1)
// cs is the engine's global, per-step sound speed (SPEC eqs. 7-9).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct TaitEOS {
  Real rho0, gamma, B;  // B = rho0 cs^2 / gamma

  RIADA_HD static TaitEOS make(Real rho0, Real cs, Real gamma) {
    return TaitEOS{rho0, gamma, rho0 * cs * cs / gamma};
  }
  RIADA_HD Real pressure(Real rho) const {
    const Real x = rho / rho0;
    if (gamma == Real(7)) {  // the usual case: avoid pow() in the hot loop
      const Real x2 = x * x;
      return B * (x2 * x2 * x2 * x - Real(1));
    }
    return B * (pow(x, gamma) - Real(1));
  }
  // Elastic energy per unit mass of a particle compressed from rho0 to rho (J/kg, >= 0):
  // e = int_rho0^rho p / rho'^2 drho' = (B / rho0) [((rho/rho0)^(gamma-1) - 1) / (gamma - 1)
  // + rho0 / rho - 1], about cs^2 x^2 / 2 at rho = rho0 (1 + x). In double: x^2 ~ 1e-6.
  // The energy budget's third term beside E_kin and E_pot (diagnostics, ucorr.md).
  RIADA_HD double energy(double rho) const {
    const double r0 = double(rho0), g = double(gamma), x = rho / r0;
    const double stored = g == 1.0 ? log(x) : (pow(x, g - 1.0) - 1.0) / (g - 1.0);
    return double(B) / r0 * (stored + 1.0 / x - 1.0);
  }
  RIADA_HD Real density(Real p) const { return rho0 * pow(p / B + Real(1), Real(1) / gamma); }
  // The density that keeps this particle's pressure when the stiffness changes from
  // `from` to this EOS (cs changed between steps): (rho'/rho0)^gamma - 1 =
  // ((rho/rho0)^gamma - 1) B_from / B. A tension beyond what the new stiffness can
  // hold is capped at p = -0.99 B (rho' > 0). docs/theory/eos.md.
  RIADA_HD Real density_keeping_pressure(Real rho, const TaitEOS& from) const {
    Real y = from.pressure(rho) / B + Real(1);
    if (y < Real(0.01)) y = Real(0.01);
    return rho0 * pow(y, Real(1) / gamma);
  }
};

}  // namespace riada::physics
