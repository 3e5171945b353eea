// Pressure of the dummy wall particles (Adami, Hu & Adams 2012, J. Comput. Phys. 231,
// eq. 27; docs/theory/walls.md "Dummy walls"). Layers of fixed particles fill the
// solid behind each wall face; each stage, before the gather, every dummy w takes the
// pressure the fluid around it extrapolates to it, hydrostatics included:
//   p_w = ( sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf ) / sum_f W_wf
// with r_wf = r_w - r_f and a_w = 0 (riada's walls do not move). A dummy with no fluid
// within 2h reads 0. p_w is floored at p_min (0 by default): a wall that pulls on the
// fluid makes water stick to walls it should leave (the jet along the floor, the run-up
// falling back), so negative extrapolated pressures are not applied. The density the
// pair terms need is the Tait density of p_w.
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/eos.hpp"

namespace riada::interactions {

template <int Dim, class Kernel, class Walk = neighbors::DirectWalk>
struct DummyPressure {
  Kernel kernel;
  physics::TaitEOS eos;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;  // fluid, sorted by cell
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> dummy;
  Vec<Dim> gravity;  // g - a_w with a_w = 0
  Real p_min;
  Real* p_out;    // p_w
  Real* rho_out;  // rho_w = Tait density of p_w

  // p_w of dummy w (floored), from the fluid as it is now
  RIADA_HD Real pressure(Index w) const {
    const Vec<Dim> rw = dummy.r(w);
    const Real supp2 = kernel.support() * kernel.support();
    Real S = Real(0), num = Real(0);
    int c[Dim] = {};
    if (grid.coords(rw, c)) {
      // the fluid within 2h, through the backend's walk of neighbors/wall_walk.hpp
      const particles::BoundaryView<Dim> near{fluid.pos, nullptr, fluid.n};
      neighbors::for_each_wall_within<Walk>(grid, cell_start, near, rw, c, supp2, [&](Index f, const Vec<Dim>& rwf, Real r2) {
        const Real W = kernel.w(sqrt(r2));
        const Real rho_f = fluid.rho[f];
        num += (eos.pressure(rho_f) + rho_f * dot(gravity, rwf)) * W;
        S += W;
      });
    }
    const Real p = S > Real(0) ? num / S : Real(0);
    return p < p_min ? p_min : p;
  }

  RIADA_HD void operator()(Index w) const {
    const Real p = pressure(w);
    p_out[w] = p;
    rho_out[w] = p == Real(0) ? eos.rho0 : eos.density(p);  // most dummies are dry: no pow
  }
};

}  // namespace riada::interactions
