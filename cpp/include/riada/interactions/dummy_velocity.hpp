// The no-slip velocity of dummy walls for the laminar viscosity (docs/theory/viscosity.md):
// each dummy w takes 2 v_w - v~ (Adami, Hu & Adams 2012), with v~ the Shepard average
// sum_f v_f W / sum_f W of the fluid around a point: the dummy itself (dummy_adami2012)
// or its ghost node (mdbc_english2022), and v_w = 0 (fixed walls). A pass of its own,
// run only when the laminar term is on, so that the pressure passes stay as they are.
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"

namespace riada::interactions {

template <int Dim, class Kernel, class Walk = neighbors::DirectWalk>
struct DummyNoSlipVelocity {
  Kernel kernel;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;  // fluid, sorted by cell
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> dummy;
  const Real* at;  // the ghost nodes (Dim blocks of dummy.n), or nullptr: the dummies' own positions
  Real* vel_out;   // Dim blocks of dummy.n

  RIADA_HD void operator()(Index w) const {
    const Vec<Dim> x = at ? particles::load<Dim>(at, dummy.n, w) : dummy.r(w);
    const Real supp2 = kernel.support() * kernel.support();
    Real S = Real(0);
    Vec<Dim> vs = Vec<Dim>::zero();
    int c[Dim] = {};
    if (grid.coords(x, c)) {
      const particles::BoundaryView<Dim> near{fluid.pos, nullptr, fluid.n};
      neighbors::for_each_wall_within<Walk>(grid, cell_start, near, x, c, supp2, [&](Index f, const Vec<Dim>&, Real r2) {
        const Real W = kernel.w(sqrt(r2));
        vs += fluid.v(f) * W;
        S += W;
      });
    }
    particles::store<Dim>(vel_out, dummy.n, w, S > Real(0) ? vs * (Real(-1) / S) : vs);  // 2 * 0 - v~
  }
};

}  // namespace riada::interactions
