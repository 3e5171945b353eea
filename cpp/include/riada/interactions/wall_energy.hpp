// The energy the Lennard-Jones walls (paper eq. 6) hold, for the energy budget
// (docs/theory/ucorr.md): sum_a m sum_b Phi(r_ab) over the wall particles b within r0 of
// the fluid particle a, Phi the wall's potential per unit mass (physics/walls.hpp). A particle
// pressed into the wall stores it and gets it back when it leaves, so E_kin + E_pot alone
// swings by it at every impact; the loss kind of U_corr counts it beside E_elastic.
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/walls.hpp"

namespace riada::interactions {

template <int Dim, class Walk = neighbors::DirectWalk>
struct WallEnergy {
  physics::LennardJones lj;
  neighbors::CellGrid<Dim> grid;
  const Index* wall_cell_start;  // walls sorted by cell (neighbors/wall_walk.hpp)
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> wall;
  Real mass;

  RIADA_HD double operator()(Index a) const {
    double e = 0.0;
    const Vec<Dim> ra = fluid.r(a);
    int c[Dim] = {};
    grid.coords(ra, c);
    neighbors::for_each_wall_within<Walk>(grid, wall_cell_start, wall, ra, c, lj.r02,
                                    [&](Index, const Vec<Dim>&, Real r2) { e += lj.potential(r2); });
    return double(mass) * e;
  }
};

}  // namespace riada::interactions
