// Part of the solver's definitions (instantiated by cpp/src/solver.cpp, and for the
// device by cpp/src/cuda/solver_cuda.cu): the pieces of one RK stage and of the end of a step: the stage fields,
// the gather pass, the stage update, shifting, U_corr, the density filter, the state scan.
#pragma once

#include <cmath>

#include "riada/integrators/time_step.hpp"
#include "riada/integrators/tvd_rk3_shu_osher1988.hpp"
#include "riada/physics/eos.hpp"
#include "riada/physics/momentum.hpp"
#include "riada/physics/thermo_correction.hpp"
#include "riada/solver.hpp"

namespace riada {

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::compute_stage_fields() {
  const Ctx ctx = context();
  const physics::TaitEOS eos = ctx.eos;
  const Real* rho = fl_.rho.data();
  Real* out = fl_.prho2.data();
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) { out[i] = physics::p_over_rho2(eos.pressure(rho[i]), rho[i]); });
  if (bd_.nd > 0 && p_.boundary == Boundary::mdbc_english2022) {  // rho_w, p_w at the ghost nodes
    const auto dw = ctx.mdbc_density();
    B::parallel_for(bd_.nd, RIADA_LAMBDA(std::int64_t w) { dw(static_cast<Index>(w)); });
  } else if (bd_.nd > 0) {  // dummy walls: p_w from the fluid of this stage (the cell lists are fresh)
    const auto dw = ctx.dummy_pressure();
    B::parallel_for(bd_.nd, RIADA_LAMBDA(std::int64_t w) { dw(static_cast<Index>(w)); });
  }
  if (bd_.nd > 0 && p_.nu > 0) {  // the laminar viscosity's no-slip dummy velocities
    if (bd_.dvel.empty()) bd_.dvel.assign(static_cast<std::size_t>(Dim) * bd_.nd, Real(0));
    auto dv = ctx.dummy_velocity(p_.boundary == Boundary::mdbc_english2022);
    dv.vel_out = bd_.dvel.data();
    B::parallel_for(bd_.nd, RIADA_LAMBDA(std::int64_t w) { dv(static_cast<Index>(w)); });
  }
  alpha_max_ = p_.alpha;
  if (p_.viscosity == Viscosity::alpha_vor) {
    // alpha of this stage from the vorticity of the previous gather (one stage behind:
    // the pair alpha needs alpha_b of every neighbour before the pass starts)
    const physics::AlphaVorLopez2010 law = alpha_vor();
    const Real* w = fl_.vort.data();
    Real* al = fl_.alpha.data();
    alpha_max_ = B::reduce(
        fl_.n_active, 0.0,
        RIADA_LAMBDA(std::int64_t i) {
          al[i] = law.alpha(w[i]);
          return double(al[i]);
        },
        RIADA_LAMBDA(double x, double y) { return x > y ? x : y; });
  }
}

template <int Dim, class Kernel, backend::Backend B>
physics::AlphaVorLopez2010 Solver<Dim, Kernel, B>::alpha_vor() const {
  return physics::AlphaVorLopez2010::make(p_.dp, p_.alpha_vor_c_min, p_.alpha_vor_c_max, p_.alpha_vor_exponent, p_.alpha_vor_alpha_low,
                                          p_.alpha_vor_slope);
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::gather_rates(bool wall_check, bool shift, bool vort) {
  const Ctx ctx = context();
  interactions::FluidRates<Dim, Kernel, typename B::Walk> f;
  const Real h = Real(p_.h());
  f.kernel = ctx.kernel;
  f.visc = physics::Monaghan1994::make(h, Real(p_.beta), Real(p_.eta2_factor));
  f.xsph = physics::XSPH{Real(p_.xsph_eps), p_.xsph_bounded};
  f.delta = physics::DeltaSPHMolteni2009::make(Real(p_.delta), h, Real(clk_.cs));
  f.use_delta = p_.density_filter == DensityFilter::delta_sph_molteni2009 ||
                p_.density_filter == DensityFilter::delta_sph_fourtakas2019;
  // hydrostatic part left out (density.hpp); along a periodic axis the density is periodic
  // and the body force's share there is no hydrostatic gradient (shear balances it)
  if (p_.density_filter == DensityFilter::delta_sph_fourtakas2019)
    for (int d = 0; d < Dim; ++d)
      f.delta.g_over_cs2[d] = (grid_.periodic >> d) & 1u ? Real(0) : Real(p_.rho0 * p_.gravity[d] / (clk_.cs * clk_.cs));
  f.lj = ctx.lj;
  f.grid = grid_;
  f.cell_start = ctx.cell_start;
  f.wall_cell_start = ctx.wall_cell_start;
  f.wall_reach2 = Real(wall_reach() * wall_reach());
  f.fluid = fl_.view(true);
  const bool alpha_vor = p_.viscosity == Viscosity::alpha_vor;
  if (!alpha_vor) f.fluid.alpha = nullptr;  // buffers kept from an earlier alpha_vor setting are stale
  if (p_.xsph_continuity) f.fluid.xc = fl_.xsc.data();
  if (p_.kernel_correction) f.fluid.B = fl_.kgc.data();
  f.wall = ctx.wall;
  f.dummy = ctx.dummy;
  f.dummy_cell_start = ctx.dummy_cell_start;
  f.dummy_p = ctx.dummy_p;
  f.dummy_rho = ctx.dummy_rho;
  const Index n = fl_.cap;  // the stride
  f.out = particles::RatesView<Dim>{fl_.drdt.data(), fl_.dvdt.data(), fl_.drho.data(), fl_.or_null(fl_.dudt),
                                    wall_check && (p_.C_lj > 0 || p_.C_ac > 0) ? fl_.omega2.data() : nullptr,
                                    shift ? fl_.gradc.data() : nullptr,
                                    vort && alpha_vor ? fl_.or_null(fl_.vort) : nullptr, n,
                                    p_.kernel_correction ? fl_.kgcL.data() : nullptr};
  f.gravity = ctx.gravity;
  f.mass = ctx.mass;
  f.cs = Real(clk_.cs);
  f.alpha = Real(p_.alpha);
  f.damping = Real(p_.damping);
  f.tensile = physics::ArtificialPressureMonaghan2000{Real(p_.tensile_eps), Real(1) / f.kernel.w(Real(p_.dp))};
  f.shifting = shifting();
  f.shifting.inv_w_dp = f.tensile.inv_w_dp;
  f.inv_C_lj2 = p_.C_lj > 0 ? Real(1.0 / (p_.C_lj * p_.C_lj)) : Real(0);
  f.inv_C_ac2 = p_.C_ac > 0 ? Real(1.0 / (p_.C_ac * p_.C_ac)) : Real(0);
  f.behind = wall_check ? fl_.behind.data() : nullptr;
  f.dudt_heat = p_.correction_kind == CorrectionKind::dissipation;
  f.laminar = physics::LaminarMorris1997::make(Real(p_.nu), h, Real(p_.eta2_factor));
  // the extras' dummy pair reads a velocity per dummy (the laminar term's; zeros while
  // no laminar viscosity is on, when its factor is 0)
  if (f.features().extras && bd_.nd > 0 && bd_.dvel.empty()) bd_.dvel.assign(static_cast<std::size_t>(Dim) * bd_.nd, Real(0));
  f.dummy_vel = bd_.dvel.empty() ? nullptr : bd_.dvel.data();
  ++gather_passes_[walk_ == backend::GatherWalk::direct ? 0 : 1];
  B::gather_rates(f, fl_.n_active, walk_);
  // behind-wall flags of this state -> ids that ever crossed; inactive (out-of-box)
  // particles are frozen: zero rates; xsph_continuity: XSPH's correction dr/dt - v of
  // this gather, for the next one's continuity (read by every neighbour during the pass,
  // so written only after it)
  const Index na = fl_.n_active;
  Real *drdt = fl_.drdt.data(), *dvdt = fl_.dvdt.data(), *drho = fl_.drho.data();
  Real *dudt = fl_.or_null(fl_.dudt), *w = vort && alpha_vor ? fl_.or_null(fl_.vort) : nullptr;
  Real* xc = p_.xsph_continuity ? fl_.xsc.data() : nullptr;
  // kernel_correction: B = L^-1 of this gather, for the next one (the identity for frozen particles)
  Real* kgc = p_.kernel_correction ? fl_.kgc.data() : nullptr;
  const Real* kgcL = p_.kernel_correction ? fl_.kgcL.data() : nullptr;
  const Real kgc_lo = Real(p_.kernel_correction_lo), kgc_hi = Real(p_.kernel_correction_hi);
  const Real* vel = fl_.vel.data();
  std::uint8_t *behind = fl_.behind.data(), *ever = fl_.crossed_ever.data();
  B::parallel_for(fl_.n, RIADA_LAMBDA(std::int64_t i) {
    if (i < na) {
      if (wall_check && behind[i]) ever[i] = 1;
      if (xc)
        for (int d = 0; d < Dim; ++d) xc[d * n + i] = drdt[d * n + i] - vel[d * n + i];
      if (kgc) {
        using KGC = physics::KernelCorrection<Dim>;
        Real L[KGC::ncomp], Bi[KGC::ncomp];
        for (int k = 0; k < KGC::ncomp; ++k) L[k] = kgcL[k * n + i];
        KGC::inverse(L, Bi, kgc_lo, kgc_hi);
        for (int k = 0; k < KGC::ncomp; ++k) kgc[k * n + i] = Bi[k];
      }
      return;
    }
    for (int d = 0; d < Dim; ++d) drdt[d * n + i] = dvdt[d * n + i] = Real(0);
    if (xc)
      for (int d = 0; d < Dim; ++d) xc[d * n + i] = Real(0);
    if (kgc)
      for (int k = 0; k < physics::KernelCorrection<Dim>::ncomp; ++k) kgc[k * n + i] = k < Dim ? Real(1) : Real(0);
    drho[i] = Real(0);
    if (dudt) dudt[i] = Real(0);
    if (w) w[i] = Real(0);
    behind[i] = 0;
  });
  if (!fl_.zone.empty()) {  // open boundaries: a buffer particle moves with its imposed or extrapolated velocity
    const std::uint8_t* zone = fl_.zone.data();
    B::parallel_for(na, RIADA_LAMBDA(std::int64_t i) {
      if (!zone[i]) return;
      for (int d = 0; d < Dim; ++d) {
        drdt[d * n + i] = vel[d * n + i], dvdt[d * n + i] = Real(0);
        if (xc) xc[d * n + i] = Real(0);
      }
      drho[i] = Real(0);
      if (dudt) dudt[i] = Real(0);
    });
  }
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::update_stage(int stage, double dt) {
  const integrators::TvdRk3Stage s = integrators::TvdRk3Stage::of(stage);
  const Real h = Real(dt);
  const Index n = fl_.cap;  // the stride
  Real *pos = fl_.pos.data(), *vel = fl_.vel.data(), *rho = fl_.rho.data();
  const Real *pos0 = fl_.pos0.data(), *vel0 = fl_.vel0.data(), *rho0 = fl_.rho0.data();
  const Real *drdt = fl_.drdt.data(), *dvdt = fl_.dvdt.data(), *drho = fl_.drho.data();
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) {
    for (int d = 0; d < Dim; ++d) {
      const std::int64_t k = d * n + i;
      pos[k] = s.update(pos0[k], pos[k], drdt[k], h);
      vel[k] = s.update(vel0[k], vel[k], dvdt[k], h);
    }
    rho[i] = s.update(rho0[i], rho[i], drho[i], h);
  });
}

template <int Dim, class Kernel, backend::Backend B>
physics::ShiftingLind2012 Solver<Dim, Kernel, B>::shifting() const {
  return physics::ShiftingLind2012{Real(p_.shifting_A),  Real(p_.shifting_R),          Real(0),
                                   Real(p_.shifting_fs), Real(p_.shifting_isolated), Real(p_.shifting_max * p_.dp)};
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::apply_shift(double dt) {
  // after the last RK stage: grad C and div r are those of that stage's gather
  const physics::ShiftingLind2012 sh = shifting();
  const Real h = Real(p_.h()), step = Real(dt);
  const Index n = fl_.cap;  // the stride
  Real* pos = fl_.pos.data();
  const Real *vel = fl_.vel.data(), *gc = fl_.gradc.data();
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) {
    const Vec<Dim> g = particles::load<Dim>(gc, n, static_cast<Index>(i));
    const Real speed = sqrt(norm2(particles::load<Dim>(vel, n, static_cast<Index>(i))));
    const Real s = sh.factor(sqrt(norm2(g)), h, speed, step);
    for (int d = 0; d < Dim; ++d) pos[d * n + i] += s * g[d];
  });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::apply_correction(double dt, double e_start) {
  // after the RK3 update, with du/dt of the last stage's gather (same particle order)
  const physics::ThermoCorrection tc{p_.correction_kind, Real(p_.correction_coef), Real(p_.correction_v_floor)};
  const Real step = Real(dt);
  const Index n = fl_.cap;  // the stride
  const double m = clk_.mass;
  Real* vel = fl_.vel.data();
  const Real *rho = fl_.rho.data(), *dudt = fl_.dudt.data();
  if (p_.correction_kind == CorrectionKind::dissipation) {
    // the fraction C_D of the heat the viscosity made this step, Delta E = C_D dt sum m q_a,
    // handed to the whole flow: every velocity scaled by s = sqrt(1 + Delta E / E_kin), so
    // the motion that carries the energy (the sloshing) gets it, not the particles that
    // dissipate it (handed back there, it feeds the noise that dissipates it: ucorr.md)
    const double heat = m * B::reduce(
        fl_.n_active, 0.0, RIADA_LAMBDA(std::int64_t i) { return double(dudt[i]); },
        RIADA_LAMBDA(double x, double y) { return x + y; });
    clk_.e_viscous += dt * heat;
    hand_to_flow(p_.correction_coef * dt * heat, mechanical_energy());
    return;
  }
  if (p_.correction_kind == CorrectionKind::loss) {
    // E_kin + E_pot + E_wall: the walls' springs included, so a particle pressed into a wall
    // is no loss. Not E_elastic: its size is set by cs, which jumps with max|v| between steps
    // (the paper's cs = 10 max|v|: 25 -> 110 m/s and back within 0.01 s), and at such a cs a
    // few compressed particles hold hundreds of joules that no work put there (ucorr.md).
    // The fraction C_L of all the fluid has lost so far, less what was handed back or kept
    // back before: a step that gained energy (the integrator can add some) is paid off by the
    // next losses first, and the bound's withheld energy is not owed again later
    const solver::Sums e = mechanical_energy();
    const double e_end = e.a + e.b + wall_energy();
    clk_.e_lost += e_start - e_end;
    hand_to_flow(p_.correction_coef * clk_.e_lost - (clk_.delta_e + clk_.e_withheld), e);
    return;
  }
  clk_.delta_e += B::reduce(
      fl_.n_active, 0.0,
      RIADA_LAMBDA(std::int64_t i) {
        Vec<Dim> v = particles::load<Dim>(vel, n, static_cast<Index>(i));
        const Real v2 = norm2(v);
        const Real f = tc.factor(sqrt(v2), dudt[i], step, rho[i]);
        if (f == Real(1)) return 0.0;
        v *= f;
        particles::store<Dim>(vel, n, static_cast<Index>(i), v);
        return 0.5 * m * (double(norm2(v)) - double(v2));
      },
      RIADA_LAMBDA(double x, double y) { return x + y; });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::hand_to_flow(double dE, solver::Sums e) {
  // dE to the whole flow: every velocity scaled by s = sqrt(1 + dE / E_kin), so the motion that
  // carries the energy (the sloshing) gets it, not the particles that dissipate it (handed back
  // there, it feeds the noise that dissipates it: ucorr.md). e = {E_kin, E_pot} now
  const double ek = e.a;
  if (!(dE > 0.0) || !(ek > 0.0)) return;
  if (p_.correction_bounded) {  // never above E0: a closed tank gives the fluid no energy
    const double room = physics::energy_room(e.a + e.b, clk_.e_bound);
    if (dE > room) clk_.e_withheld += dE - room, dE = room;
    if (!(dE > 0.0)) return;
  }
  const Real f = Real(std::sqrt(1.0 + dE / ek));
  const Index n = fl_.cap;  // the stride
  Real* vel = fl_.vel.data();
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) {
    Vec<Dim> v = particles::load<Dim>(vel, n, static_cast<Index>(i));
    particles::store<Dim>(vel, n, static_cast<Index>(i), v * f);
  });
  clk_.delta_e += dE;
}

template <int Dim, class Kernel, backend::Backend B>
solver::Sums Solver<Dim, Kernel, B>::mechanical_energy() {
  solver::Sums e = solver::mechanical_energy(fl_, clk_.mass, p_.gravity);
  e.b += clk_.e_periodic;  // E_pot continuous across periodic wraps
  return e;
}

template <int Dim, class Kernel, backend::Backend B>
double Solver<Dim, Kernel, B>::wall_energy() {
  return solver::wall_energy<B>(context(), fl_.n_active);
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::keep_pressure(double cs_before) {
  const physics::TaitEOS from = physics::TaitEOS::make(Real(p_.rho0), Real(cs_before), Real(p_.gamma));
  const physics::TaitEOS to = physics::TaitEOS::make(Real(p_.rho0), Real(clk_.cs), Real(p_.gamma));
  Real* rho = fl_.rho.data();
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) { rho[i] = to.density_keeping_pressure(rho[i], from); });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::density_filter() {
  if (p_.density_filter != DensityFilter::sigma_clip || fl_.n_active < 2) return;
  const Real* rho = fl_.rho.data();
  const double n = fl_.n_active;
  const double mean =
      B::reduce(fl_.n_active, 0.0, RIADA_LAMBDA(std::int64_t i) { return double(rho[i]); }, RIADA_LAMBDA(double a, double b) { return a + b; }) /
      n;
  const double var = B::reduce(
                         fl_.n_active, 0.0,
                         RIADA_LAMBDA(std::int64_t i) {
                           const double d = rho[i] - mean;
                           return d * d;
                         },
                         RIADA_LAMBDA(double a, double b) { return a + b; }) /
                     n;
  const physics::SigmaClip clip = physics::SigmaClip::make(mean, std::sqrt(var), p_.sigma_k);
  Real* r = fl_.rho.data();
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) { r[i] = clip.apply(r[i]); });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::scan_state() {
  // max |v| over the active particles (they set cs); non-finite values anywhere:
  // a particle whose position went NaN is sorted out of the box, and must still count.
  const Real *pos = fl_.pos.data(), *vel = fl_.vel.data(), *rho = fl_.rho.data();
  const Index n = fl_.cap, na = fl_.n_active;  // n: the stride
  const solver::Sums s = B::reduce(
      fl_.n, solver::Sums{},
      RIADA_LAMBDA(std::int64_t i) {
        double v2 = 0.0, r2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          v2 += double(vel[d * n + i]) * vel[d * n + i];
          r2 += double(pos[d * n + i]) * pos[d * n + i];
        }
        const bool bad = !std::isfinite(v2) || !std::isfinite(r2) || !std::isfinite(rho[i]) || rho[i] <= Real(0);
        return solver::Sums{(bad || i >= na) ? 0.0 : v2, bad ? 1.0 : 0.0};
      },
      RIADA_LAMBDA(solver::Sums a, solver::Sums b) { return solver::Sums{a.a > b.a ? a.a : b.a, a.b + b.b}; });
  clk_.max_v = std::sqrt(s.a);
  nonfinite_ = static_cast<std::int64_t>(s.b);
  clk_.cs = integrators::sound_speed(clk_.max_v, p_.cs_factor, p_.cs_min);
}

}  // namespace riada
