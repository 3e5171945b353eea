// The first-order corrected interpolation at a point g (Liu & Liu 2006; the ghost-node fit
// of mDBC, English et al. 2022, and of the open boundaries' extrapolation, Tafuni et al.
// 2018): from the Taylor expansion f_b = f_g + grad f_g . (r_b - r_g), weighted by W_gb
// and grad W_gb over the neighbours b,
//
//   [ sum V_b W_gb        sum V_b (r_b - r_g)^T W_gb       ] [ f_g      ]   [ sum V_b f_b W_gb      ]
//   [ sum V_b gradW_gb    sum V_b gradW_gb (r_b - r_g)^T   ] [ grad f_g ] = [ sum V_b f_b gradW_gb  ]
//
// one matrix for NF fields. Where it is near singular (few neighbours, a free surface) the
// caller takes the Shepard value sum V f W / sum V W instead.
#pragma once

#include "riada/config.hpp"

namespace riada::interactions {

RIADA_HD Real abs_of(Real x) { return x < Real(0) ? -x : x; }

// x of A x = b for a small dense system (N = Dim + 1), Gaussian elimination with partial
// pivoting; returns det(A) (0 when a pivot vanishes; x is then left as it was).
template <int N>
RIADA_HD Real solve_small(Real (&A)[N][N], Real (&b)[N], Real (&x)[N]) {
  Real det = Real(1);
  for (int k = 0; k < N; ++k) {
    int piv = k;
    for (int i = k + 1; i < N; ++i)
      if (abs_of(A[i][k]) > abs_of(A[piv][k])) piv = i;
    if (A[piv][k] == Real(0)) return Real(0);
    if (piv != k) {
      for (int j = 0; j < N; ++j) {
        const Real t = A[k][j];
        A[k][j] = A[piv][j];
        A[piv][j] = t;
      }
      const Real t = b[k];
      b[k] = b[piv];
      b[piv] = t;
      det = -det;
    }
    det *= A[k][k];
    for (int i = k + 1; i < N; ++i) {
      const Real m = A[i][k] / A[k][k];
      for (int j = k; j < N; ++j) A[i][j] -= m * A[k][j];
      b[i] -= m * b[k];
    }
  }
  for (int i = N - 1; i >= 0; --i) {
    Real s = b[i];
    for (int j = i + 1; j < N; ++j) s -= A[i][j] * x[j];
    x[i] = s / A[i][i];
  }
  return det;
}

template <int Dim, int NF>
struct CorrectedFit {
  static constexpr int N = Dim + 1;
  Real A[N][N] = {}, b[NF][N] = {};

  // one neighbour: V its volume, W = W_gb, F with grad_g W_gb = F r_gb, r_gb = r_g - r_b,
  // Vf[k] = V_b f_b of field k (for the density, V_b rho_b = m exactly)
  RIADA_HD void add(Real V, Real W, Real F, const Vec<Dim>& rgb, const Real (&Vf)[NF]) {
    A[0][0] += V * W;
    for (int k = 0; k < NF; ++k) b[k][0] += Vf[k] * W;
    for (int j = 0; j < Dim; ++j) A[0][1 + j] -= V * rgb[j] * W;  // r_b - r_g = -r_gb
    for (int i = 0; i < Dim; ++i) {
      const Real gW = F * rgb[i];
      A[1 + i][0] += V * gW;
      for (int k = 0; k < NF; ++k) b[k][1 + i] += Vf[k] * gW;
      for (int j = 0; j < Dim; ++j) A[1 + i][1 + j] -= V * rgb[j] * gW;
    }
  }
  RIADA_HD bool dry() const { return !(A[0][0] > Real(0)); }
  RIADA_HD Real shepard(int k) const { return b[k][0] / A[0][0]; }
  // x = (f_g, grad f_g) of field k; returns det(A) (the matrix is copied: one solve per field)
  RIADA_HD Real solve(int k, Real (&x)[N]) const {
    Real M[N][N], r[N];
    for (int i = 0; i < N; ++i) {
      r[i] = b[k][i];
      for (int j = 0; j < N; ++j) M[i][j] = A[i][j];
    }
    return solve_small<N>(M, r, x);
  }
};

}  // namespace riada::interactions
