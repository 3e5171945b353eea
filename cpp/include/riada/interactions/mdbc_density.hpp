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
#include "riada/interactions/corrected_fit.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/eos.hpp"

namespace riada::interactions {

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
    CorrectedFit<Dim, 1> fit;
    int c[Dim] = {};
    if (grid.coords(rg, c)) {
      const particles::BoundaryView<Dim> near{fluid.pos, nullptr, fluid.n};
      neighbors::for_each_wall_within<Walk>(grid, cell_start, near, rg, c, supp2, [&](Index f, const Vec<Dim>& rgf, Real r2) {
        const Real r = sqrt(r2);
        const Real Vf[1] = {mass};  // V_f rho_f
        fit.add(mass / fluid.rho[f], kernel.w(r), kernel.f(r), rgf, Vf);
      });
    }
    if (fit.dry()) return eos.rho0;  // a dry ghost
    const Real shepard = fit.shepard(0);
    Real x[Dim + 1] = {};
    if (!(abs_of(fit.solve(0, x)) >= det_min)) return shepard;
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
