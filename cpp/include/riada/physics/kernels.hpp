// Smoothing kernels with compact support 2h (SPEC §1 "Kernel").
//   w(r)  = W(r, h)
//   f(r)  = (1/r) dW/dr, so that grad_a W_ab = r_ab * f(|r_ab|); finite at r = 0.
// Wendland C2: Wendland (1995), normalisations as in Dehnen & Aly (2012).
// Cubic spline: Monaghan & Lattanzio (1985).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

constexpr Real kPi = Real(3.14159265358979323846);

// Shared part of every kernel: h, 1/h and sigma = c_Dim / h^Dim for the normalisation
// constant c_Dim of the dimension.
template <int Dim>
struct KernelScale {
  Real h, inv_h, sigma;
  RIADA_HD static KernelScale make(Real h_, Real c2, Real c3) {
    const Real ih = Real(1) / h_;
    return KernelScale{h_, ih, (Dim == 2) ? c2 * ih * ih : c3 * ih * ih * ih};
  }
};

template <int Dim>
struct WendlandC2 {
  static constexpr const char* name = "wendland_c2";
  Real h, inv_h, sigma;  // sigma: normalisation / h^Dim

  RIADA_HD static WendlandC2 make(Real h_) {
    const auto s = KernelScale<Dim>::make(h_, Real(7) / (Real(4) * kPi), Real(21) / (Real(16) * kPi));
    return WendlandC2{s.h, s.inv_h, s.sigma};
  }
  RIADA_HD Real support() const { return Real(2) * h; }
  RIADA_HD Real w(Real r) const {
    const Real q = r * inv_h;
    if (q >= Real(2)) return Real(0);
    const Real t = Real(1) - Real(0.5) * q;
    const Real t2 = t * t;
    return sigma * t2 * t2 * (Real(2) * q + Real(1));
  }
  // d/dq [(1-q/2)^4 (2q+1)] = -5 q (1-q/2)^3  =>  (1/r) dW/dr = -5 sigma (1-q/2)^3 / h^2
  RIADA_HD Real f(Real r) const {
    const Real q = r * inv_h;
    if (q >= Real(2)) return Real(0);
    const Real t = Real(1) - Real(0.5) * q;
    return Real(-5) * sigma * t * t * t * inv_h * inv_h;
  }
};

template <int Dim>
struct CubicSpline {
  static constexpr const char* name = "cubic_spline";
  Real h, inv_h, sigma;

  RIADA_HD static CubicSpline make(Real h_) {
    const auto s = KernelScale<Dim>::make(h_, Real(10) / (Real(7) * kPi), Real(1) / kPi);
    return CubicSpline{s.h, s.inv_h, s.sigma};
  }
  RIADA_HD Real support() const { return Real(2) * h; }
  RIADA_HD Real w(Real r) const {
    const Real q = r * inv_h;
    if (q >= Real(2)) return Real(0);
    if (q < Real(1)) return sigma * (Real(1) - Real(1.5) * q * q + Real(0.75) * q * q * q);
    const Real t = Real(2) - q;
    return sigma * Real(0.25) * t * t * t;
  }
  RIADA_HD Real f(Real r) const {
    const Real q = r * inv_h;
    if (q >= Real(2)) return Real(0);
    const Real s = sigma * inv_h * inv_h;
    if (q < Real(1)) return s * (Real(-3) + Real(2.25) * q);
    const Real t = Real(2) - q;
    return s * Real(-0.75) * t * t / q;
  }
};

}  // namespace riada::physics
