// alpha_vor: a Monaghan alpha per particle driven by its vorticity (paper eqs. 10-14,
// after Lopez 2010; SPEC §2; docs/theory/alpha_vor.md).
//   omega_a = | sum_b (m_b / rho_b) v_ba x grad_a W_ab |   (2D: the z component)
//   omega_min = c_min dp^k, omega_max = c_max dp^k        (c_min 0.02, c_max 0.03, k -1.7)
//   alpha_a = alpha_low                         omega_a <  omega_min   (0.001)
//           = slope dp (omega_a - omega_min)    omega_min <= omega_a <= omega_max (slope 3)
//           = dp omega_max                      omega_a >  omega_max
// The pair coefficient is the mean (alpha_a + alpha_b) / 2 (SPEC §2). With the
// paper's constants the law is continuous at omega_max (3 dp 0.01 dp^k = dp 0.03 dp^k)
// and jumps from 0.001 to 0 at omega_min.
#pragma once

#include <cmath>

#include "riada/config.hpp"

namespace riada::physics {

// Running sum of (m_b/rho_b) v_ba x grad_a W_ab; in 2D only z is non-zero.
template <int Dim>
struct CurlSum {
  Real c[3] = {Real(0), Real(0), Real(0)};
  // add V_b * (v_ba x g), with v_ba = -v_ab and g = grad_a W_ab
  RIADA_HD void add(Real V_b, const Vec<Dim>& vab, const Vec<Dim>& g) {
    if constexpr (Dim == 2) {
      c[2] -= V_b * (vab[0] * g[1] - vab[1] * g[0]);
    } else {
      c[0] -= V_b * (vab[1] * g[2] - vab[2] * g[1]);
      c[1] -= V_b * (vab[2] * g[0] - vab[0] * g[2]);
      c[2] -= V_b * (vab[0] * g[1] - vab[1] * g[0]);
    }
  }
  RIADA_HD Real magnitude() const { return sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]); }
};

struct AlphaVorLopez2010 {
  Real omega_min, omega_max, alpha_low, slope_dp, alpha_high;

  static AlphaVorLopez2010 make(double dp, double c_min, double c_max, double exponent, double alpha_low,
                                double slope) {
    const double s = std::pow(dp, exponent);
    return AlphaVorLopez2010{Real(c_min * s), Real(c_max * s), Real(alpha_low), Real(slope * dp),
                             Real(dp * c_max * s)};
  }
  RIADA_HD Real alpha(Real omega) const {
    if (omega < omega_min) return alpha_low;
    if (omega > omega_max) return alpha_high;
    return slope_dp * (omega - omega_min);
  }
  // the largest alpha the law can give (time-step bound before any vorticity is known)
  RIADA_HD Real max_alpha() const {
    const Real top = slope_dp * (omega_max - omega_min);
    Real m = alpha_low > alpha_high ? alpha_low : alpha_high;
    return m > top ? m : top;
  }
};

}  // namespace riada::physics
