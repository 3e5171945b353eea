// Kernel-gradient correction of the pressure term (`physics.kernel_correction`,
// docs/theory/kernel_correction.md; Bonet & Lok 1999, in the symmetric form that keeps
// linear momentum, -sum_b m (P_a/rho_a^2 B_a + P_b/rho_b^2 B_b) grad_a W_ab, as the
// momentum step of SPHinXsys' Integration1stHalfCorrect has it; continuity uncorrected):
//   L_a = sum_b V_b (r_b - r_a) (x) grad_a W_ab = -sum_b V_b F r_ab (x) r_ab   (V_b = m / rho_b)
//   B_a = L_a^-1, so that sum_b V_b (f_b - f_a) B_a grad_a W_ab is exact for a linear f.
// L is symmetric, stored packed: 2D (xx, yy, xy), 3D (xx, yy, zz, xy, xz, yz).
// On a regular lattice at h = 1.3 dp, L = 0.974 I (Wendland C2): the uncorrected gradient of
// a hydrostatic pressure is 2.6 % short, and a column at rest steepens its profile to
// balance gravity (validation/hydrostatic/SOURCE.md, session 21).
// Where the support is badly truncated (a splash, a thin sheet, a free surface) L is near
// singular; B is blended toward I there, on g = det(L)^(1/Dim), the geometric mean of L's
// eigenvalues (0.974 inside, about 0.49 on a flat free surface in 2D and 3D alike): none for
// g <= lo, full for g >= hi (physics.kernel_correction_lo, _hi: 0.8, 0.95, so that only the
// fluid with a nearly full support is corrected, where L^-1 stays near the identity;
// docs/theory/kernel_correction.md).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

template <int Dim>
struct KernelCorrection {
  static constexpr int ncomp = Dim * (Dim + 1) / 2;

  // M r for a packed symmetric M
  RIADA_HD static Vec<Dim> apply(const Real* M, const Vec<Dim>& r) {
    Vec<Dim> o;
    if constexpr (Dim == 2) {
      o[0] = M[0] * r[0] + M[2] * r[1];
      o[1] = M[2] * r[0] + M[1] * r[1];
    } else {
      o[0] = M[0] * r[0] + M[3] * r[1] + M[4] * r[2];
      o[1] = M[3] * r[0] + M[1] * r[1] + M[5] * r[2];
      o[2] = M[4] * r[0] + M[5] * r[1] + M[2] * r[2];
    }
    return o;
  }

  // M += s r (x) r, packed (M has 6 entries whatever Dim: PairSums' arrays)
  RIADA_HD static void add_outer(Real* M, Real s, const Vec<Dim>& r) {
    M[0] += s * r[0] * r[0];
    M[1] += s * r[1] * r[1];
    if constexpr (Dim == 2) {
      M[2] += s * r[0] * r[1];
    } else {
      M[2] += s * r[2] * r[2];
      M[3] += s * r[0] * r[1];
      M[4] += s * r[0] * r[2];
      M[5] += s * r[1] * r[2];
    }
  }

  // the identity, packed
  RIADA_HD static void identity(Real* B) {
    for (int k = 0; k < ncomp; ++k) B[k] = k < Dim ? Real(1) : Real(0);
  }

  // B = s L^-1 + (1 - s) I, s = clamp((g - lo) / (hi - lo), 0, 1), g = det(L)^(1/Dim)
  RIADA_HD static void inverse(const Real* L, Real* B, Real lo, Real hi) {
    Real inv[ncomp];
    Real det;
    if constexpr (Dim == 2) {
      det = L[0] * L[1] - L[2] * L[2];
      const Real id = det != Real(0) ? Real(1) / det : Real(0);
      inv[0] = L[1] * id, inv[1] = L[0] * id, inv[2] = -L[2] * id;
    } else {
      const Real xx = L[0], yy = L[1], zz = L[2], xy = L[3], xz = L[4], yz = L[5];
      const Real c00 = yy * zz - yz * yz, c11 = xx * zz - xz * xz, c22 = xx * yy - xy * xy;
      const Real c01 = xz * yz - xy * zz, c02 = xy * yz - xz * yy, c12 = xy * xz - xx * yz;
      det = xx * c00 + xy * c01 + xz * c02;
      const Real id = det != Real(0) ? Real(1) / det : Real(0);
      inv[0] = c00 * id, inv[1] = c11 * id, inv[2] = c22 * id, inv[3] = c01 * id, inv[4] = c02 * id, inv[5] = c12 * id;
    }
    const Real g = det > Real(0) ? (Dim == 2 ? sqrt(det) : cbrt(det)) : Real(0);
    Real s = (g - lo) / (hi - lo);
    s = s < Real(0) ? Real(0) : (s > Real(1) ? Real(1) : s);
    for (int k = 0; k < ncomp; ++k) B[k] = s * inv[k] + (Real(1) - s) * (k < Dim ? Real(1) : Real(0));
  }
};

}  // namespace riada::physics
