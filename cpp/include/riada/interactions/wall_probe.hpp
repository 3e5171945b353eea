// Wall pressure probe: the load the fluid puts on a patch of wall, over the patch's area
// (docs/theory/analysis.md, "Wall probes"). The Lennard-Jones walls (paper eq. 6) take no
// part in the density sums, so the fluid layer next to a wall is short of neighbours and
// its own pressure reads low (validation/lobovsky_h300_first_impact/SOURCE.md); the
// force that holds that layer off the wall is what the bulk pushes it with, so on average
// the wall's reaction is the wall pressure of the momentum balance (in a dam-break run-up
// it also carries the layer's bounces on the Lennard-Jones spring, SOURCE.md):
//   p_patch = sum_{b in patch} sum_a m k(r_ab) (r_a - r_b) . n  /  (N_patch s^(dim-1))
// with f_a = k r_ab the Lennard-Jones force per unit mass, n the patch's unit normal into
// the fluid and s the wall-particle spacing (each wall particle stands for s^(dim-1)).
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/walls.hpp"

namespace riada::interactions {

template <int Dim>
struct WallPatchLoad {
  physics::LennardJones lj;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;  // fluid, sorted by cell
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> wall;
  Real mass;

  // the push of the fluid on wall particle b along -n, i.e. out of the fluid (N)
  RIADA_HD double operator()(Index b, const Vec<Dim>& n) const {
    const Vec<Dim> rb = wall.r(b);
    int c[Dim] = {};
    if (!grid.coords(rb, c)) return 0.0;
    double F = 0.0;
    neighbors::for_each_image(grid, rb, c, [&](const Vec<Dim>& q, const int* cq) {  // q: rb or its image
      neighbors::for_each_neighbor_run(grid, cell_start, cq, [&](Index a0, Index a1) {
        for (Index a = a0; a < a1; ++a) {
          const Vec<Dim> rab = fluid.r(a) - q;
          const Real k = lj.factor(norm2(rab));
          if (k != Real(0)) F += double(mass * k) * double(dot(rab, n));
        }
      });
    });
    return F;
  }
};

}  // namespace riada::interactions
