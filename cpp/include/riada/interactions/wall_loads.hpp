// Loads of the fluid on the walls, and the energy their springs hold, for diagnostics
// (docs/theory/analysis.md): the
// Lennard-Jones forces of paper eq. 6 summed per wall orientation. A wall particle
// belongs to bin 2d (its normal points mostly along +e_d: a wall at the low-d side of
// the fluid, e.g. the upstream end wall or the floor) or 2d + 1 (mostly along -e_d: the
// high-d side, e.g. the downstream end wall). The load of bin 2d(+1) is the force the
// fluid presses onto those walls along -e_d (+e_d), in newtons: positive = pushes the
// wall outwards. At rest the floor's load equals the fluid's weight.
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/momentum.hpp"
#include "riada/physics/walls.hpp"

namespace riada::interactions {

template <int Dim>
struct WallLoadSums {
  double f[2 * Dim] = {};
  RIADA_HD WallLoadSums operator+(const WallLoadSums& o) const {
    WallLoadSums s;
    for (int k = 0; k < 2 * Dim; ++k) s.f[k] = f[k] + o.f[k];
    return s;
  }
};

template <int Dim>
RIADA_HD int wall_bin(const Vec<Dim>& n) {
  int best = 0;
  for (int d = 1; d < Dim; ++d)
    if ((n[d] < 0 ? -n[d] : n[d]) > (n[best] < 0 ? -n[best] : n[best])) best = d;
  return 2 * best + (n[best] < Real(0) ? 1 : 0);
}

// A force k r_ab on the wall particle b (r_ab = r_a - r_b), added to b's bin as the
// component along -e_d (bin 2d) or +e_d (bin 2d + 1): positive = pushes the wall outwards.
template <int Dim>
RIADA_HD void add_load(WallLoadSums<Dim>& s, const Vec<Dim>& n_b, const Vec<Dim>& rab, double k) {
  const int bin = wall_bin<Dim>(n_b);
  const int d = bin / 2;
  s.f[bin] += (bin & 1) ? k * double(rab[d]) : -k * double(rab[d]);
}

template <int Dim, class Walk = neighbors::DirectWalk>
struct WallLoads {
  physics::LennardJones lj;
  neighbors::CellGrid<Dim> grid;
  const Index* wall_cell_start;  // walls sorted by cell (neighbors/wall_walk.hpp)
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> wall;
  Real mass;

  RIADA_HD WallLoadSums<Dim> operator()(Index a) const {
    WallLoadSums<Dim> s;
    const Vec<Dim> ra = fluid.r(a);
    int c[Dim] = {};
    grid.coords(ra, c);
    neighbors::for_each_wall_within<Walk>(grid, wall_cell_start, wall, ra, c, lj.r02,
                                    [&](Index b, const Vec<Dim>& rab, Real r2) {
                                      const Real k = lj.factor(r2);
                                      if (k == Real(0)) return;
                                      add_load<Dim>(s, wall.nrm(b), rab, -double(mass * k));  // on the wall: -m k r_ab
                                    });
    return s;
  }
  // The energy the same springs hold for particle a, m sum_b Phi(r_ab) (J; Phi: physics/walls.hpp):
  // a particle pressed into the wall stores it and gets it back when it leaves, so E_kin + E_pot
  // alone swings by it at every impact (the energy budget's wall term, U_corr's loss kind: ucorr.md)
  RIADA_HD double energy(Index a) const {
    double e = 0.0;
    const Vec<Dim> ra = fluid.r(a);
    int c[Dim] = {};
    grid.coords(ra, c);
    neighbors::for_each_wall_within<Walk>(grid, wall_cell_start, wall, ra, c, lj.r02,
                                    [&](Index, const Vec<Dim>&, Real r2) { e += lj.potential(r2); });
    return double(mass) * e;
  }
};

// The same loads from dummy walls (interactions/dummy_pressure.hpp): the pressure part
// of the pair force the fluid particle a feels from each dummy w within 2h, reversed,
//   F_w = m^2 (P_a + P_w) F(r_aw) r_aw   (grad_a W_aw = F r_aw, P = p / rho^2),
// binned by the dummy's normal. At rest the floor's load is again the fluid's weight.
template <int Dim, class Kernel, class Walk = neighbors::DirectWalk>
struct DummyWallLoads {
  Kernel kernel;
  neighbors::CellGrid<Dim> grid;
  const Index* dummy_cell_start;
  particles::FluidView<Dim> fluid;  // prho2 of this state
  particles::BoundaryView<Dim> dummy;
  const Real* dummy_p;
  const Real* dummy_rho;
  Real mass;

  RIADA_HD WallLoadSums<Dim> operator()(Index a) const {
    WallLoadSums<Dim> s;
    const Vec<Dim> ra = fluid.r(a);
    int c[Dim] = {};
    grid.coords(ra, c);
    const Real supp2 = kernel.support() * kernel.support();
    const Real P_a = fluid.prho2[a];
    neighbors::for_each_wall_within<Walk>(grid, dummy_cell_start, dummy, ra, c, supp2,
                                    [&](Index w, const Vec<Dim>& rab, Real r2) {
                                      const Real rho_w = dummy_rho[w];
                                      // the pair's pressure force on a, reversed: on the wall
                                      const Real P_w = physics::p_over_rho2(dummy_p[w], rho_w);
                                      const double kf = double(mass) * double(-physics::momentum_pair(
                                                                           mass * kernel.f(sqrt(r2)), P_a, P_w,
                                                                           Real(0), Real(0)));
                                      add_load<Dim>(s, dummy.nrm(w), rab, kf);
                                    });
    return s;
  }
};

}  // namespace riada::interactions
