// Open boundaries: inflow and outflow through buffer layers (Tafuni, Domínguez, Vacondio &
// Crespo 2018, CMAME 342: 604-624; SPEC §5; docs/theory/open_boundaries.md). Each open
// boundary is a plane through `at` with the unit normal `n` pointing into the domain, and
// a buffer of depth `depth` behind it, within the box [lo, hi]. Buffer particles are fluid
// particles of the store tagged with their boundary (zone k + 1); they are neighbours of
// the fluid like any other, but their own velocity and density are set here, each stage:
//   imposed      v = U(t) n (inlet), rho from the hydrostatic pressure below `level`;
//   extrapolated from the fluid around the buffer particle's mirror image across the plane,
//                the ghost node x_g = x - 2 ((x - at) . n) n, by the first-order corrected
//                interpolation of mDBC (interactions/corrected_fit.hpp), continued to x:
//                f(x) = f_g + grad f_g . (x - x_g), held within the range of the fluid
//                values the fit used (a limiter: continued over up to 2 depth, a noisy
//                gradient would otherwise overshoot, and the buffer's overshoot feeds the
//                fluid's next fit); the Shepard value f_g where the fit is singular; left
//                as it was where the ghost has no fluid around it.
// They move with that velocity (no forces). At the end of each step (Solver::open_transfer)
// an inlet buffer particle that has crossed the plane becomes fluid and a new one is made
// `depth` behind it; fluid that crosses an outlet's plane becomes that outlet's buffer; a
// buffer particle beyond the far side of its buffer leaves the run.
#pragma once

#include <cstdint>

#include "riada/config.hpp"
#include "riada/interactions/corrected_fit.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/eos.hpp"

namespace riada::interactions {

inline constexpr int kMaxOpenBoundaries = 8;

// One open boundary as the step sees it (plain data: captured by value on a device).
template <int Dim>
struct OpenZone {
  Vec<Dim> at, n;  // a point of the plane; the unit normal into the domain
  Vec<Dim> lo, hi;  // the box the boundary's buffer lies in
  Real depth;       // buffer depth behind the plane (m)
  Real back;        // inlet: how far behind the plane fluid may drift before it counts as flowing back (dp/2)
  int inlet;        // 1: inlet (buffer particles cross into the fluid), 0: outlet
  int imposed_velocity;  // 1: v = U n; 0: extrapolated
  int imposed_density;   // 1: hydrostatic below `level`; 0: extrapolated
  Real U;           // normal speed into the domain at this stage's time (m/s)
  Real level;       // free-surface height of the hydrostatic density (last axis, m)

  RIADA_HD Real s(const Vec<Dim>& x) const { return dot(x - at, n); }  // signed distance, > 0 inside
  RIADA_HD bool in_box(const Vec<Dim>& x) const {
    for (int d = 0; d < Dim; ++d)
      if (!(x[d] >= lo[d] && x[d] <= hi[d])) return false;
    return true;
  }
};

template <int Dim>
struct OpenZones {
  int count = 0;
  OpenZone<Dim> z[kMaxOpenBoundaries];
};

// velocity and density of every buffer particle, from its boundary's law (one writer per
// buffer particle; it reads only fluid particles, zone 0)
template <int Dim, class Kernel, class Walk = neighbors::DirectWalk>
struct OpenBoundaryState {
  static constexpr Real det_min = Real(1e-3);  // as mDBC
  Kernel kernel;
  physics::TaitEOS eos;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;
  particles::FluidView<Dim> fluid;
  Real* vel;   // the same arrays as fluid.vel / fluid.rho, written for buffer particles only
  Real* rho;
  const std::uint8_t* zone;
  OpenZones<Dim> zones;
  Real mass, g;  // g = |gravity|

  RIADA_HD void operator()(Index i) const {
    const int k = zone[i];
    if (k == 0) return;
    const OpenZone<Dim>& Z = zones.z[k - 1];
    const Vec<Dim> x = fluid.r(i);
    Vec<Dim> v = fluid.v(i);
    Real r = fluid.rho[i];
    if (!Z.imposed_velocity || !Z.imposed_density) {
      const Vec<Dim> xg = x - Z.n * (Real(2) * Z.s(x));
      CorrectedFit<Dim, Dim + 1> fit;  // rho, then the velocity components
      Real lo[Dim + 1], hi[Dim + 1];      // the range of the values fitted: the limiter's bounds
      for (int q = 0; q <= Dim; ++q) lo[q] = Real(1e30), hi[q] = Real(-1e30);
      int c[Dim] = {};
      if (grid.coords(xg, c)) {
        const particles::BoundaryView<Dim> near{fluid.pos, nullptr, fluid.n};
        const Real supp2 = kernel.support() * kernel.support();
        neighbors::for_each_wall_within<Walk>(grid, cell_start, near, xg, c, supp2, [&](Index f, const Vec<Dim>& rgf, Real r2) {
          if (zone[f] != 0) return;  // the fluid only
          const Real rr = sqrt(r2);
          const Real V = mass / fluid.rho[f];
          Real Vf[Dim + 1];
          Vf[0] = mass;
          const Vec<Dim> vf = fluid.v(f);
          for (int d = 0; d < Dim; ++d) Vf[1 + d] = V * vf[d];
          fit.add(V, kernel.w(rr), kernel.f(rr), rgf, Vf);
          for (int q = 0; q <= Dim; ++q) {
            const Real fq = q == 0 ? fluid.rho[f] : vf[q - 1];
            lo[q] = fq < lo[q] ? fq : lo[q];
            hi[q] = fq > hi[q] ? fq : hi[q];
          }
        });
      }
      if (!fit.dry()) {
        auto value = [&](int q) {
          Real y[Dim + 1] = {};
          if (!(abs_of(fit.solve(q, y)) >= det_min)) return fit.shepard(q);
          Real out = y[0];
          for (int d = 0; d < Dim; ++d) out += (x[d] - xg[d]) * y[1 + d];
          return out < lo[q] ? lo[q] : (out > hi[q] ? hi[q] : out);
        };
        if (!Z.imposed_density) r = value(0);
        if (!Z.imposed_velocity)
          for (int d = 0; d < Dim; ++d) v[d] = value(1 + d);
      }
    }
    if (Z.imposed_velocity) v = Z.n * Z.U;
    if (Z.imposed_density) {
      const Real depth = Z.level - x[Dim - 1];
      r = depth > Real(0) ? eos.density(eos.rho0 * g * depth) : eos.rho0;
    }
    if (!(r > Real(0.5) * eos.rho0)) r = Real(0.5) * eos.rho0;  // a buffer never pulls the fluid apart
    particles::store<Dim>(vel, fluid.n, i, v);
    rho[i] = r;
  }
};

}  // namespace riada::interactions
