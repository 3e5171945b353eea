// Third-order TVD Runge-Kutta (Shu & Osher 1988), low-storage form (SPEC §1):
//   u1      = u^n + dt L(u^n)
//   u2      = 3/4 u^n + 1/4 (u1 + dt L(u1))
//   u^{n+1} = 1/3 u^n + 2/3 (u2 + dt L(u2))
// Only u^n and the current stage u are stored: each stage is
//   u <- a_s u^n + b_s (u + dt L(u)).
#pragma once

#include "riada/config.hpp"

namespace riada::integrators {

struct TvdRk3Stage {
  Real a, b;  // weights of u^n and of the Euler-advanced stage
  RIADA_HD static TvdRk3Stage of(int stage) {
    if (stage == 0) return TvdRk3Stage{Real(0), Real(1)};
    if (stage == 1) return TvdRk3Stage{Real(0.75), Real(0.25)};
    return TvdRk3Stage{Real(1) / Real(3), Real(2) / Real(3)};
  }
  RIADA_HD Real update(Real u_n, Real u, Real rate, Real dt) const { return a * u_n + b * (u + dt * rate); }
};

constexpr int kTvdRk3Stages = 3;

}  // namespace riada::integrators
