// Uniform Cartesian cell grid over the domain box (SPEC §1 "Neighbour search").
// Cell size >= 2h; the cell key is linear with x fastest, so the three cells
// (i-1..i+1, j, k) of a stencil row hold one contiguous run of sorted particles.
// A particle outside the box (or with a non-finite position) gets the key
// `ncells`: it is sorted behind all others, takes no part in interactions, and
// is counted as "out of the box" — never clamped, never dropped.
// Periodic axes (docs/theory/periodic.md): the box is one period along them; a particle
// within a cell of one end also sees the particles near the other end, through its
// image shifted by one period (for_each_image). Nothing is copied.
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
  unsigned periodic = 0;      // bit d set: axis d wraps
  Real period[Dim][Dim] = {};  // period[d]: what an image across axis d adds (its d component: hi - lo)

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
  // Cell coordinates of an image point, which may lie up to one cell outside the box
  // (the stencil clamps); false when farther out.
  RIADA_HD bool coords_near(const Vec<Dim>& r, int* c) const {
    for (int d = 0; d < Dim; ++d) {
      const Real s = (r[d] - lo[d]) * inv_cell;
      if (!(s >= Real(-1) && s < Real(n[d] + 1))) return false;
      c[d] = s < Real(0) ? -1 : static_cast<int>(s);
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

// f(q, cq) for each periodic image q of the point r that lies within one cell of the
// box (cq its cell, up to one outside the grid): r shifted by one period across each
// periodic axis near whose end it lies, and across pairs and triples of them (corners).
// A walk that does its neighbour runs from q sees the particles near the far end as if
// they lay next to the near end. Nothing without periodic axes, or away from their ends.
// Sums stay exact as long as a period spans at least two cells (the solver requires it):
// a neighbour is then within reach of r or of one image, never of both.
template <int Dim, class F>
RIADA_HD void for_each_periodic_image(const CellGrid<Dim>& g, const Vec<Dim>& r, F&& f) {
  if (!g.periodic) return;
  int side[Dim];
  bool any = false;
  for (int d = 0; d < Dim; ++d) {
    side[d] = 0;
    if (!((g.periodic >> d) & 1u)) continue;
    if (r[d] - g.lo[d] < g.cell) side[d] = 1;        // near lo: the image one period up
    else if (g.hi[d] - r[d] < g.cell) side[d] = -1;  // near hi: one period down
    any = any || side[d] != 0;
  }
  if (!any) return;
  for (unsigned mask = 1; mask < (1u << Dim); ++mask) {
    Vec<Dim> q = r;
    bool used = true;
    for (int d = 0; d < Dim && used; ++d) {
      if (!((mask >> d) & 1u)) continue;
      used = side[d] != 0;
      for (int e = 0; e < Dim && used; ++e) q[e] += Real(side[d]) * g.period[d][e];
    }
    int cq[Dim];
    if (used && g.coords_near(q, cq)) f(q, static_cast<const int*>(cq));
  }
}

// f(r, c) for the point itself (c its cell), then for its periodic images.
template <int Dim, class F>
RIADA_HD void for_each_image(const CellGrid<Dim>& g, const Vec<Dim>& r, const int* c, F&& f) {
  f(r, c);
  for_each_periodic_image(g, r, f);
}

// Bring a point that has left the box across a periodic axis back by one period (a
// particle moves far less than a period in a step); moved[d] = +1 when it was moved one
// period up along axis d, -1 down, 0 not. Rounding that leaves it a hair outside the
// period puts it on lo. Points off non-periodic axes, or not finite, stay put.
template <int Dim>
RIADA_HD Vec<Dim> wrap(const CellGrid<Dim>& g, Vec<Dim> r, int* moved) {
  for (int d = 0; d < Dim; ++d) {
    moved[d] = 0;
    if (!((g.periodic >> d) & 1u)) continue;
    const int s = r[d] < g.lo[d] ? 1 : (r[d] >= g.hi[d] ? -1 : 0);
    if (s == 0) continue;
    for (int e = 0; e < Dim; ++e) r[e] += Real(s) * g.period[d][e];
    if (!(r[d] >= g.lo[d] && r[d] < g.hi[d])) r[d] = g.lo[d];
    moved[d] = s;
  }
  return r;
}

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
