// Walls near a fluid particle (SPEC §1 "Neighbour search"; docs/theory/performance.md).
// Wall particles never move: they are sorted by cell once, and a fluid particle visits
// the wall particles of the 3^Dim cells around its own, as contiguous runs (x-adjacent
// cells are adjacent keys), keeping those within `reach`. On the CPU the distance test
// is the vector filter of backend/hit_filter.hpp, so the cells' extra candidates cost
// little and no per-cell wall list is stored (it took ~100 bytes per fluid particle).
// Visits in increasing wall index within each run, so sums are deterministic.
#pragma once

#include "riada/backend/hit_filter.hpp"
#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"

namespace riada::neighbors {

// f(b, r_ab, r2) for every wall particle b with r2 = |r - r_b|^2 < reach2; c = cell of r.
template <int Dim, class F>
RIADA_HD void for_each_wall_within(const CellGrid<Dim>& g, const Index* wall_cell_start,
                                   const particles::BoundaryView<Dim>& wall, const Vec<Dim>& r, const int* c,
                                   Real reach2, F&& f) {
  for_each_neighbor_run(g, wall_cell_start, c, [&](Index b0, Index b1) {
#if defined(__CUDACC__)
    for (Index b = b0; b < b1; ++b) {
      const Vec<Dim> rab = r - wall.r(b);
      const Real r2 = norm2(rab);
      if (r2 < reach2) f(b, rab, r2);
    }
#else
    constexpr int kChunk = 64;
    Index hit[kChunk + 16];
    for (Index s0 = b0; s0 < b1; s0 += kChunk) {
      const int len = static_cast<int>(b1 - s0 < Index(kChunk) ? b1 - s0 : Index(kChunk));
      const int nh = backend::filter_hits<Dim>(wall.pos, wall.n, s0, len, r.c, reach2, ~Index(0), hit, 0);
      for (int k = 0; k < nh; ++k) {
        const Index b = hit[k];
        const Vec<Dim> rab = r - wall.r(b);
        f(b, rab, norm2(rab));
      }
    }
#endif
  });
}

}  // namespace riada::neighbors
