// Uniform Cartesian cell grid over the domain box (SPEC §1 "Neighbour search").
// Cell size >= 2h; the cell key is linear with x fastest, so the three cells
// (i-1..i+1, j, k) of a stencil row hold one contiguous run of sorted particles.
// A particle outside the box (or with a non-finite position) gets the key
// `ncells`: it is sorted behind all others, takes no part in interactions, and
// is counted as "out of the box" — never clamped, never dropped.
#pragma once

#include "riada/config.hpp"

namespace riada::neighbors {

template <int Dim>
struct CellGrid {
  Real lo[Dim], hi[Dim];  // the domain box [lo, hi); the cells cover it (and a little more)
  Real inv_cell;
  Real cell;
  int n[Dim];
  Index ncells;

  // Cells of size `cell` (>= 2h) from lo, enough of them to cover [lo, hi).
  static CellGrid make(const double* lo_, const double* hi_, double cell_) {
    CellGrid g;
    g.cell = static_cast<Real>(cell_);
    g.inv_cell = static_cast<Real>(1.0 / cell_);
    g.ncells = 1;
    for (int d = 0; d < Dim; ++d) {
      g.lo[d] = static_cast<Real>(lo_[d]);
      g.hi[d] = static_cast<Real>(hi_[d]);
      const double L = hi_[d] - lo_[d];
      int nd = static_cast<int>(std::ceil(L / cell_));
      g.n[d] = nd < 1 ? 1 : nd;
      g.ncells *= static_cast<Index>(g.n[d]);
    }
    return g;
  }

  // Cell coordinates of a point; false when outside the box [lo, hi) (or NaN).
  RIADA_HD bool coords(const Vec<Dim>& r, int* c) const {
    for (int d = 0; d < Dim; ++d) {
      if (!(r[d] >= lo[d] && r[d] < hi[d])) return false;
      const Real s = (r[d] - lo[d]) * inv_cell;
      if (!(s >= Real(0) && s < Real(n[d]))) return false;
      c[d] = static_cast<int>(s);
      if (c[d] >= n[d]) c[d] = n[d] - 1;  // rounding at the upper face
    }
    return true;
  }
  RIADA_HD Index linear(const int* c) const {
    Index k = static_cast<Index>(c[Dim - 1]);
    for (int d = Dim - 2; d >= 0; --d) k = k * static_cast<Index>(n[d]) + static_cast<Index>(c[d]);
    return k;
  }
  RIADA_HD Index key(const Vec<Dim>& r) const {
    int c[Dim];
    return coords(r, c) ? linear(c) : ncells;
  }
};

// Visit the contiguous runs [begin, end) of sorted particles in the 3^Dim cells
// around cell c: one run per stencil row (x-neighbours are adjacent keys).
// cell_start has ncells + 1 entries (+1 for the out-of-box bin, never visited).
template <int Dim, class F>
RIADA_HD void for_each_neighbor_run(const CellGrid<Dim>& g, const Index* cell_start, const int* c, F&& f) {
  const int x0 = c[0] > 0 ? c[0] - 1 : 0;
  const int x1 = c[0] + 1 < g.n[0] ? c[0] + 1 : g.n[0] - 1;
  if constexpr (Dim == 2) {
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = c[1] + dy;
      if (y < 0 || y >= g.n[1]) continue;
      const Index row = static_cast<Index>(y) * static_cast<Index>(g.n[0]);
      f(cell_start[row + x0], cell_start[row + x1 + 1]);
    }
  } else {
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= g.n[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= g.n[1]) continue;
        const Index row = (static_cast<Index>(z) * static_cast<Index>(g.n[1]) + static_cast<Index>(y)) *
                          static_cast<Index>(g.n[0]);
        f(cell_start[row + x0], cell_start[row + x1 + 1]);
      }
    }
  }
}

}  // namespace riada::neighbors
