// Laminar viscosity (docs/theory/viscosity.md), the pair form of Morris, Fox & Zhu (1997)
// as Lo & Shao (2002) write it, the one DualSPHysics names "laminar":
//   dv_a/dt += sum_b m_b 4 nu (r_ab . grad_a W_ab) / ((rho_a + rho_b)(|r_ab|^2 + eta^2)) v_ab
// With grad_a W_ab = F r_ab (F < 0 inside the support) the pair pulls v_a toward v_b:
// a physical kinematic viscosity nu, beside (not instead of) Monaghan's artificial one.
// Its explicit time-step limit is dt <= 0.125 h^2 / nu (Morris et al. 1997).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

inline constexpr double kLaminarDtCoef = 0.125;  // dt <= 0.125 h^2 / nu

struct LaminarMorris1997 {
  Real nu4, eta2;  // 4 nu (m^2/s); eta^2 (m^2), the same regularisation as the artificial viscosity's

  RIADA_HD static LaminarMorris1997 make(Real nu, Real h, Real eta2_factor) {
    return LaminarMorris1997{Real(4) * nu, eta2_factor * h * h};
  }
  // the factor k of the pair's share k v_ab: mF = m F, r2 = |r_ab|^2
  RIADA_HD Real factor(Real mF, Real r2, Real rho_a, Real rho_b) const {
    return nu4 * mF * r2 / ((rho_a + rho_b) * (r2 + eta2));
  }
};

}  // namespace riada::physics
