// Static wall-neighbour lists per fluid cell (DESIGN "static data built once"; issue 5).
// Walls never move, and Lennard-Jones acts only within r0 (about dp, against a cell
// of 2h = 2.6 dp), so the 3^Dim-cell stencil of the fluid search would visit about
// three times more wall particles than can ever be in range. Instead, each cell of the
// fluid grid gets, once, the list of wall particles within `reach` of the cell's box
// (reach = r0, or 2h where a wall normal within the kernel support is needed): a fluid
// particle in the cell loops over its cell's list only. The lists are CSR (start per
// cell, then wall indices), each in increasing wall index, so sums are deterministic.
#pragma once

#include <cmath>
#include <vector>

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"

namespace riada::neighbors {

struct WallLists {
  std::vector<Index> start;  // ncells + 1 entries
  std::vector<Index> walls;  // wall indices, per cell

  template <int Dim>
  static WallLists build(const CellGrid<Dim>& g, const Real* wpos, Index nb, double reach) {
    WallLists L;
    L.start.assign(static_cast<std::size_t>(g.ncells) + 1, 0);
    // the cells whose box lies within reach of wall particle w: those overlapping its reach box
    auto range = [&](Index w, int* lo, int* hi) {
      const Vec<Dim> r = particles::load<Dim>(wpos, nb, w);
      for (int d = 0; d < Dim; ++d) {
        const double a = (double(r[d]) - reach - g.lo[d]) / g.cell, b = (double(r[d]) + reach - g.lo[d]) / g.cell;
        lo[d] = std::max(0, static_cast<int>(std::floor(a)));
        hi[d] = std::min(g.n[d] - 1, static_cast<int>(std::floor(b)));
      }
    };
    auto visit = [&](Index w, auto&& f) {
      int lo[Dim], hi[Dim], c[Dim];
      range(w, lo, hi);
      for (int d = 0; d < Dim; ++d)
        if (lo[d] > hi[d]) return;
      if constexpr (Dim == 2) {
        for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
          for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) f(g.linear(c));
      } else {
        for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
          for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
            for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) f(g.linear(c));
      }
    };
    for (Index w = 0; w < nb; ++w) visit(w, [&](Index k) { ++L.start[k + 1]; });
    for (std::size_t k = 1; k < L.start.size(); ++k) L.start[k] += L.start[k - 1];
    L.walls.resize(L.start.back());
    std::vector<Index> fill(L.start.begin(), L.start.end() - 1);
    for (Index w = 0; w < nb; ++w) visit(w, [&](Index k) { L.walls[fill[k]++] = w; });
    return L;
  }

  std::size_t bytes() const { return (start.capacity() + walls.capacity()) * sizeof(Index); }
};

}  // namespace riada::neighbors
