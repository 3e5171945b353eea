// Monaghan (1994) artificial viscosity (paper eqs. 3-4, SPEC §1):
//   Pi_ab = (-alpha_ab cbar mu_ab + beta mu_ab^2) / rhobar_ab   if v_ab . r_ab < 0, else 0
//   mu_ab = h v_ab . r_ab / (|r_ab|^2 + eta^2),  eta^2 = eta2_factor h^2 (0.01)
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct Monaghan1994 {
  Real h, eta2, beta;

  RIADA_HD static Monaghan1994 make(Real h, Real beta, Real eta2_factor) {
    return Monaghan1994{h, eta2_factor * h * h, beta};
  }
  // vr = v_ab . r_ab, r2 = |r_ab|^2, cbar = mean sound speed, rhobar = (rho_a + rho_b)/2
  RIADA_HD Real pi_ab(Real vr, Real r2, Real alpha_ab, Real cbar, Real rhobar) const {
    if (vr >= Real(0)) return Real(0);
    const Real mu = h * vr / (r2 + eta2);
    return (-alpha_ab * cbar * mu + beta * mu * mu) / rhobar;
  }
};

}  // namespace riada::physics
