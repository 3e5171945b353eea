// Density of the dummy wall particles by mDBC, the modified dynamic boundary condition
// (English, Domínguez, Vacondio, Crespo, Stansby, Lind, Chiapponi, Gómez-Gesteira 2022,
// Comp. Part. Mech. 9, 1-15; DualSPHysics' default wall since v5.0; docs/theory/walls.md
// "mDBC"). Each dummy w has a ghost node g, its mirror image across the boundary
// interface (dp/2 off the wall face, into the fluid; case/build.py). Each stage, before
// the gather, the fluid around g gives the density there and its gradient by the
// first-order corrected interpolation (Liu & Liu 2006), from the Taylor expansion
// rho_f = rho_g + grad rho_g . (r_f - r_g) weighted by W_gf and grad W_gf:
//
//   [ sum V_f W_gf        sum V_f (r_f - r_g)^T W_gf       ] [ rho_g      ]   [ sum m W_gf      ]
//   [ sum V_f gradW_gf    sum V_f gradW_gf (r_f - r_g)^T   ] [ grad rho_g ] = [ sum m gradW_gf  ]
//
// with V_f = m / rho_f, and the dummy takes rho_w = rho_g + (r_w - r_g) . grad rho_g: a
// density field linear in space (the hydrostatic one) is continued into the wall
// exactly. Where the matrix is near singular (|det| < 1e-3: a ghost with few fluid
// neighbours, at the free surface), the Shepard value rho_g = sum m W / sum V W is
// taken and not extrapolated, as in DualSPHysics. p_w = Tait pressure of rho_w, floored
// at p_min (0 by default: a wall never pulls on the fluid, the dummy_adami2012 choice,
// which DualSPHysics makes as rho_w >= rho0); a dry ghost gives rho0. The pair terms
// with the dummies are those of dummy_adami2012 (interactions/fluid_rates.hpp).
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/eos.hpp"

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

template <int Dim, class Kernel, class Walk = neighbors::DirectWalk>
struct MdbcDensity {
  static constexpr Real det_min = Real(1e-3);  // below: Shepard, no extrapolation (DualSPHysics' threshold)
  Kernel kernel;
  physics::TaitEOS eos;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;  // fluid, sorted by cell
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> dummy;
  const Real* ghost;  // ghost node of each dummy, Dim blocks of dummy.n (the dummies' order)
  Real mass, p_min;
  Real* p_out;    // p_w
  Real* rho_out;  // rho_w

  // rho_w of dummy w from the fluid around its ghost node (rho0 when it has none)
  RIADA_HD Real density(Index w) const {
    const Vec<Dim> rg = particles::load<Dim>(ghost, dummy.n, w);
    const Real supp2 = kernel.support() * kernel.support();
    constexpr int N = Dim + 1;
    Real A[N][N] = {}, b[N] = {};
    int c[Dim] = {};
    if (grid.coords(rg, c)) {
      const particles::BoundaryView<Dim> near{fluid.pos, nullptr, fluid.n};
      neighbors::for_each_wall_within<Walk>(grid, cell_start, near, rg, c, supp2, [&](Index f, const Vec<Dim>& rgf, Real r2) {
        const Real r = sqrt(r2);
        const Real W = kernel.w(r), F = kernel.f(r);  // grad_g W_gf = F r_gf
        const Real V = mass / fluid.rho[f];
        A[0][0] += V * W;
        b[0] += mass * W;
        for (int j = 0; j < Dim; ++j) A[0][1 + j] -= V * rgf[j] * W;  // r_f - r_g = -r_gf
        for (int i = 0; i < Dim; ++i) {
          const Real gW = F * rgf[i];
          A[1 + i][0] += V * gW;
          b[1 + i] += mass * gW;
          for (int j = 0; j < Dim; ++j) A[1 + i][1 + j] -= V * rgf[j] * gW;
        }
      });
    }
    if (A[0][0] <= Real(0)) return eos.rho0;  // a dry ghost
    const Real shepard = b[0] / A[0][0];
    Real x[N] = {};
    const Real det = solve_small<N>(A, b, x);
    if (!(abs_of(det) >= det_min)) return shepard;
    const Vec<Dim> rw = dummy.r(w);
    Real rho = x[0];
    for (int d = 0; d < Dim; ++d) rho += (rw[d] - rg[d]) * x[1 + d];
    return rho;
  }

  RIADA_HD void operator()(Index w) const {
    const Real rho = density(w);
    const Real p = eos.pressure(rho);
    if (p < p_min) {
      p_out[w] = p_min;
      rho_out[w] = p_min == Real(0) ? eos.rho0 : eos.density(p_min);
    } else {
      p_out[w] = p;
      rho_out[w] = rho;
    }
  }
};

}  // namespace riada::interactions
