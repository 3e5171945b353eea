// Diagnostics of the current state (the one a run writes): energies, density
// statistics, wall crossings, vorticity, U_corr's injected energy and the loads of
// the fluid on the walls. They are measured from the state and light passes over it
// (the wall-side check, the wall loads), never from a fresh gather of all pairs; the
// solver caches them until the state changes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "riada/config.hpp"
#include "riada/interactions/wall_loads.hpp"
#include "riada/solver/fluid_store.hpp"
#include "riada/solver/params.hpp"

namespace riada::solver {

struct Sums {
  double a = 0.0, b = 0.0;
};

// the scalars of the time stepping
struct Clock {
  double t = 0.0, dt = 0.0, cs = 0.0, max_v = 0.0, mass = 0.0;
  double delta_e = 0.0;  // U_corr: kinetic energy injected since t = 0 (J)
  // U_corr dissipation, bounded: E0, the fluid's E_kin + E_pot when the first corrected
  // step began (NaN until then; kept in checkpoints), and the energy the bound kept back
  double e_bound = std::numeric_limits<double>::quiet_NaN();
  double e_withheld = 0.0;
  // U_corr dissipation (any coef): the heat the artificial viscosity has made since t = 0,
  // the sum over steps of dt sum_a m q_a (J): the energy budget's viscous loss (ucorr.md)
  double e_viscous = 0.0;
  // U_corr loss (any coef): the fluid's numerical loss since t = 0, the sum over steps of the
  // fall of E_kin + E_pot + E_wall over each step (J, signed; not E_elastic: ucorr.md)
  double e_lost = 0.0;
  // periodic axes: the potential energy the wraps took out of sum -m g.r (a particle moved
  // a period along g is where it would have been, one period on), so that E_pot stays
  // continuous; sum over crossings of m s g.period[d] (J, kept in checkpoints)
  double e_periodic = 0.0;
  std::int64_t steps = 0;
};

// The wall-side check of every active particle (interactions/wall_side.hpp): behind[]
// and the particles that ever crossed. Inactive particles: never behind.
template <int Dim, class B, class WallSide>
void check_wall_side(const WallSide& ws, FluidStore<Dim, B>& fl) {
  std::uint8_t* behind = fl.behind.data();
  std::uint8_t* ever = fl.crossed_ever.data();
  const Index na = fl.n_active;
  B::parallel_for(fl.n, RIADA_LAMBDA(std::int64_t i) {
    behind[i] = i < na ? ws(static_cast<Index>(i)) : 0;
    if (behind[i]) ever[i] = 1;
  });
}

// {E_kin, E_pot} of the active fluid particles (J; E_pot = -m g . x)
template <int Dim, class B>
Sums mechanical_energy(FluidStore<Dim, B>& fl, double m, const double* gravity) {
  const Real *pos = fl.pos.data(), *vel = fl.vel.data();
  const Index n = fl.cap;  // the stride
  const double g[3] = {gravity[0], gravity[1], gravity[2]};
  return B::reduce(
      fl.n_active, Sums{},
      RIADA_LAMBDA(std::int64_t i) {
        double v2 = 0.0, gr = 0.0;
        for (int k = 0; k < Dim; ++k) {
          v2 += double(vel[k * n + i]) * vel[k * n + i];
          gr += g[k] * pos[k * n + i];
        }
        return Sums{0.5 * m * v2, -m * gr};
      },
      RIADA_LAMBDA(Sums a, Sums b) { return Sums{a.a + b.a, a.b + b.b}; });
}

// sum_a m e(rho_a), the elastic energy the Tait EOS holds at eos's cs (J; physics/eos.hpp)
template <int Dim, class B>
double elastic_energy(FluidStore<Dim, B>& fl, double m, const physics::TaitEOS& eos) {
  const Real* rho = fl.rho.data();
  return B::reduce(
      fl.n_active, 0.0, RIADA_LAMBDA(std::int64_t i) { return m * eos.energy(double(rho[i])); },
      RIADA_LAMBDA(double a, double b) { return a + b; });
}

// sum_a m sum_b Phi(r_ab), the energy the Lennard-Jones walls hold (J; interactions/wall_loads.hpp)
template <class B, class Ctx>
double wall_energy(const Ctx& ctx, Index n_active) {
  const auto wl = ctx.wall_loads();
  return B::reduce(
      n_active, 0.0, RIADA_LAMBDA(std::int64_t a) { return wl.energy(static_cast<Index>(a)); },
      RIADA_LAMBDA(double a, double b) { return a + b; });
}

// ctx: solver/context.hpp of the current state with its stage fields (p/rho^2, p_w)
template <int Dim, class B, class Ctx>
void measure(Diagnostics& d, const Ctx& ctx, FluidStore<Dim, B>& fl, Index n_boundary, bool dummy_walls,
             const Clock& clk, const double* gravity) {
  check_wall_side(ctx.wall_side(), fl);
  const Real* rho = fl.rho.data();
  const Index n = fl.n, na = fl.n_active;
  const Sums e = mechanical_energy(fl, clk.mass, gravity);
  const Sums r = B::reduce(
      na, Sums{}, RIADA_LAMBDA(std::int64_t i) { return Sums{double(rho[i]), double(rho[i]) * rho[i]}; },
      RIADA_LAMBDA(Sums a, Sums b) { return Sums{a.a + b.a, a.b + b.b}; });
  d.e_elastic = elastic_energy(fl, clk.mass, ctx.eos);  // at this step's cs
  d.e_wall = wall_energy<B>(ctx, na);
  d.t = clk.t;
  d.dt = clk.dt;
  d.cs = clk.cs;
  d.steps = clk.steps;
  d.e_kin = e.a;
  d.e_pot = e.b + clk.e_periodic;
  d.max_v = clk.max_v;
  d.n_fluid = n;
  d.n_boundary = n_boundary;
  d.n_out = n - na;
  const double nact = na > 0 ? double(na) : 1.0;
  d.rho_mean = r.a / nact;
  d.rho_std = std::sqrt(std::max(0.0, r.b / nact - d.rho_mean * d.rho_mean));
  const std::uint8_t *behind = fl.behind.data(), *ever = fl.crossed_ever.data();
  d.n_behind_wall = B::reduce(
      na, Index(0), RIADA_LAMBDA(std::int64_t i) { return Index(behind[i]); }, RIADA_LAMBDA(Index x, Index y) { return x + y; });
  d.n_crossed_ever = static_cast<Index>(fl.crossed_removed) + B::reduce(
      n, Index(0), RIADA_LAMBDA(std::int64_t i) { return Index(ever[i]); }, RIADA_LAMBDA(Index x, Index y) { return x + y; });
  d.e_injected = clk.delta_e;
  d.e_withheld = clk.e_withheld;
  d.e_viscous = clk.e_viscous;
  d.e_lost = clk.e_lost;
  d.vort_mean = d.vort_max = 0.0;
  if (!fl.vort.empty()) {
    const Real* w = fl.vort.data();
    const Sums v = B::reduce(
        na, Sums{}, RIADA_LAMBDA(std::int64_t i) { return Sums{double(w[i]), double(w[i])}; },
        RIADA_LAMBDA(Sums a, Sums b) { return Sums{a.a + b.a, a.b > b.b ? a.b : b.b}; });
    d.vort_mean = v.a / nact;
    d.vort_max = v.b;
  }
  using Loads = interactions::WallLoadSums<Dim>;
  const auto wl = ctx.wall_loads();
  const Loads loads = B::reduce(
      na, Loads{}, RIADA_LAMBDA(std::int64_t a) { return wl(static_cast<Index>(a)); },
      RIADA_LAMBDA(const Loads& x, const Loads& y) { return x + y; });
  for (int k = 0; k < 6; ++k) d.wall_load[k] = k < 2 * Dim ? loads.f[k] : 0.0;
  if (dummy_walls) {
    const auto dl = ctx.dummy_wall_loads();
    const Loads dload = B::reduce(
        na, Loads{}, RIADA_LAMBDA(std::int64_t a) { return dl(static_cast<Index>(a)); },
        RIADA_LAMBDA(const Loads& x, const Loads& y) { return x + y; });
    for (int k = 0; k < 2 * Dim; ++k) d.wall_load[k] += dload.f[k];
  }
}

}  // namespace riada::solver
