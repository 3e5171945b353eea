// Pressure probe: the SPH (Shepard-normalised) interpolation of the fluid pressure at
// a point x (docs/theory/analysis.md):
//   p(x) = sum_b p_b V_b W(x - r_b) / S(x),   S(x) = sum_b V_b W(x - r_b),  V_b = m / rho_b
// S is returned too: it is ~1 inside the fluid, ~0.5 on a wall face and 0 where the
// probe is dry; the caller decides below which S the probe reads 0.
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/eos.hpp"

namespace riada::interactions {

template <int Dim, class Kernel>
struct PressureProbe {
  Kernel kernel;
  physics::TaitEOS eos;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;
  particles::FluidView<Dim> fluid;
  Real mass;

  // writes p(x) (0 where S = 0) and S
  RIADA_HD void operator()(const Vec<Dim>& x, double& p, double& S) const {
    p = 0.0;
    S = 0.0;
    int c[Dim] = {};
    if (!grid.coords(x, c)) return;
    const Real supp2 = kernel.support() * kernel.support();
    double num = 0.0;
    neighbors::for_each_image(grid, x, c, [&](const Vec<Dim>& q, const int* cq) {  // q: x or its image
      neighbors::for_each_neighbor_run(grid, cell_start, cq, [&](Index b0, Index b1) {
        for (Index b = b0; b < b1; ++b) {
          const Real r2 = norm2(q - fluid.r(b));
          if (r2 >= supp2) continue;
          const Real rho_b = fluid.rho[b];
          const double vw = double(mass / rho_b) * kernel.w(sqrt(r2));
          num += vw * eos.pressure(rho_b);
          S += vw;
        }
      });
    });
    if (S > 0.0) p = num / S;
  }
};

}  // namespace riada::interactions
