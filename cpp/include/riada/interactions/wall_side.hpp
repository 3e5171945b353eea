// Wall-crossing check (SPEC §1 "Walls"; house rule 5): a fluid particle is behind a
// wall, on its solid side, when the normal of the nearest wall particle within 2h
// points away from it. The gather pass makes this check as it walks the walls
// (FluidRates::finish); WallSide makes it alone, for diagnostics of a state that no
// gather has seen.
#pragma once

#include <cstdint>

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"

namespace riada::interactions {

// `nearest`: the nearest wall particle within 2h of the fluid particle, or wall.n for
// none; r_an: from it to the fluid particle (across a periodic axis, from its image)
template <int Dim>
RIADA_HD bool behind_wall(const Vec<Dim>& r_an, const particles::BoundaryView<Dim>& wall, Index nearest) {
  return nearest < wall.n && dot(r_an, wall.nrm(nearest)) < Real(0);
}

template <int Dim, class Walk = neighbors::DirectWalk>
struct WallSide {
  neighbors::CellGrid<Dim> grid;
  const Index* wall_cell_start;
  particles::BoundaryView<Dim> wall;
  particles::FluidView<Dim> fluid;
  Real supp2;  // (2h)^2

  RIADA_HD std::uint8_t operator()(Index a) const {
    const Vec<Dim> ra = fluid.r(a);
    int c[Dim] = {};
    grid.coords(ra, c);
    Real best = supp2;
    Index nearest = wall.n;
    Vec<Dim> r_an = Vec<Dim>::zero();
    neighbors::for_each_wall_within<Walk>(grid, wall_cell_start, wall, ra, c, supp2,
                                          [&](Index b, const Vec<Dim>& rab, Real r2) {
                                            if (r2 < best) {
                                              best = r2;
                                              nearest = b;
                                              r_an = rab;
                                            }
                                          });
    return behind_wall<Dim>(r_an, wall, nearest) ? 1 : 0;
  }
};

}  // namespace riada::interactions
