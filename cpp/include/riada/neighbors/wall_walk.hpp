// Fixed particles near a fluid particle (SPEC §1 "Neighbour search"; docs/theory/performance.md).
// Wall and dummy particles never move: they are sorted by cell once, and a fluid
// particle visits those of the 3^Dim cells around its own, as contiguous runs
// (x-adjacent cells are adjacent keys), keeping those within `reach`. How a run is
// scanned is the backend's `Walk`: DirectWalk here (device code), or the CPU vector
// filter (backend/cpu/gather.hpp, FilteredWalk), so the cells' extra candidates cost
// little and no per-cell wall list is stored (it took ~100 bytes per fluid particle).
// Either visits in increasing index within each run, so sums are deterministic.
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"

namespace riada::neighbors {

// A run [b0, b1) of sorted particles (positions pos, stride n): f(b, r_ab, r2) for each
// b with r2 = |r - r_b|^2 < reach2, in increasing b.
struct DirectWalk {
  template <int Dim, class F>
  RIADA_HD static void visit(const Real* pos, Index n, Index b0, Index b1, const Vec<Dim>& r, Real reach2, F&& f) {
    for (Index b = b0; b < b1; ++b) {
      const Vec<Dim> rab = r - particles::load<Dim>(pos, n, b);
      const Real r2 = norm2(rab);
      if (r2 < reach2) f(b, rab, r2);
    }
  }
};

// f(b, r_ab, r2) for every particle b of `wall` (sorted by cell, runs in
// wall_cell_start) with r2 = |r_ab|^2 < reach2; c = cell of r. Across a periodic axis
// r_ab is taken from r's image (neighbors/cell_grid.hpp, for_each_image).
template <class Walk, int Dim, class F>
RIADA_HD void for_each_wall_within(const CellGrid<Dim>& g, const Index* wall_cell_start,
                                   const particles::BoundaryView<Dim>& wall, const Vec<Dim>& r, const int* c,
                                   Real reach2, F&& f) {
  for_each_image(g, r, c, [&](const Vec<Dim>& q, const int* cq) {
    for_each_neighbor_run(g, wall_cell_start, cq, [&](Index b0, Index b1) {
      Walk::template visit<Dim>(wall.pos, wall.n, b0, b1, q, reach2, f);
    });
  });
}

}  // namespace riada::neighbors
