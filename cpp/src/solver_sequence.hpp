// Part of the solver's definitions (cpp/src/solver.cpp and, for the device,
// cpp/src/cuda/solver_cuda.cu instantiate them): construction, parameters and the
// sequencing of a step (SPEC §1). Backend calls only; the formulas live in physics/,
// the pair sums in interactions/, the storage in solver/.
#pragma once

#include "riada/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "riada/integrators/time_step.hpp"
#include "riada/integrators/tvd_rk3_shu_osher1988.hpp"
#include "riada/physics/eos.hpp"
#include "riada/physics/laminar.hpp"
#include "riada/physics/thermo_correction.hpp"
#include "require.hpp"

namespace riada {


template <int Dim, class Kernel, backend::Backend B>
Solver<Dim, Kernel, B>::Solver(const SolverParams& p, std::vector<Real> fluid_pos, std::vector<Real> fluid_vel,
                               std::vector<Real> fluid_rho, std::vector<Real> wall_pos,
                               std::vector<Real> wall_normal)
    : p_(p) {
  // Ranges are the schema's (python/riada/params.py); the engine checks only what its
  // own memory depends on: a cell grid of positive size over a non-empty box.
  require(p.dp > 0 && p.h() > 0 && p.cell_factor >= 1.0, "dp, h_factor and cell_factor must give cells >= 2h > 0");
  for (int d = 0; d < Dim; ++d)
    require(p.domain_hi[d] > p.domain_lo[d], "domain_hi must exceed domain_lo on every axis");
  require(fluid_pos.size() % Dim == 0, "fluid positions: size is not a multiple of dim");
  const Index n = static_cast<Index>(fluid_pos.size() / Dim);
  require(n > 0, "no fluid particles");
  require(fluid_vel.size() == fluid_pos.size(), "fluid velocities: size differs from positions");
  require(fluid_rho.empty() || fluid_rho.size() == n, "fluid densities: one per particle");
  require(wall_pos.size() % Dim == 0, "wall positions: size is not a multiple of dim");
  require(wall_normal.size() == wall_pos.size(), "wall normals: one per wall particle");

  grid_ = neighbors::CellGrid<Dim>::make(p.domain_lo, p.domain_hi, 2.0 * p.h() * p.cell_factor);
  require(p.periodic >= 0 && p.periodic < (1 << Dim), "periodic: a bit per axis of the run, no more");
  grid_.periodic = static_cast<unsigned>(p.periodic);
  for (int d = 0; d < Dim; ++d) {
    if (!((p.periodic >> d) & 1)) continue;
    // two cells per period: a neighbour is then within reach of a particle or of one of
    // its images, never both (neighbors/cell_grid.hpp)
    require(p.domain_hi[d] - p.domain_lo[d] >= 2.0 * grid_.cell,
            "a periodic axis must span at least two cells (4h) of the domain box");
    for (int e = 0; e < Dim; ++e)
      grid_.period[d][e] = static_cast<Real>(e == d ? p.domain_hi[d] - p.domain_lo[d] : p.periodic_shift[d][e]);
  }
  clk_.mass = p.rho0 * std::pow(p.dp, Dim);
  fl_.init(std::move(fluid_pos), std::move(fluid_vel), std::move(fluid_rho), p.rho0, grid_.ncells);
  ensure_buffers();
  // walls: sorted by cell once; every one must lie in the box
  bd_.set_walls(grid_, std::move(wall_pos), std::move(wall_normal));

  sort_fluid();
  if (fl_.n_active != fl_.n) {
    const Index i = fl_.n_active;
    const Vec<Dim> r = fl_.host_r(fl_.pos, i);
    std::ostringstream s;
    s << (n - fl_.n_active) << " fluid particles lie outside the domain box, e.g. particle "
      << B::load(fl_.id.data(), i) << " at (";
    for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << r[d];
    s << ")";
    throw std::invalid_argument(s.str());
  }
  scan_state();
  require(nonfinite_ == 0, "fluid velocities or densities are not finite");
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_params(const SolverParams& p) {
  require(p.dp == p_.dp && p.h_factor == p_.h_factor && p.rho0 == p_.rho0 && p.gamma == p_.gamma,
          "set_params: dp, h_factor, rho0 and gamma are fixed for the life of a solver");
  require(p.cell_factor == p_.cell_factor, "set_params: cell_factor is fixed for the life of a solver");
  require(p.boundary == p_.boundary, "set_params: the wall model (boundary) is fixed for the life of a solver");
  for (int d = 0; d < 3; ++d)
    require(p.domain_lo[d] == p_.domain_lo[d] && p.domain_hi[d] == p_.domain_hi[d],
            "set_params: the domain box is fixed for the life of a solver");
  p_ = p;
  ensure_buffers();
  scan_state();
  ++version_;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_dummy_walls(std::vector<Real> pos, std::vector<Real> normal,
                                             std::vector<Real> ghost) {
  require(dummy_walls(), "set_dummy_walls: the wall model (boundary) has no dummy particles");
  require(pos.size() % Dim == 0, "dummy wall positions: size is not a multiple of dim");
  require(normal.size() == pos.size(), "dummy wall normals: one per dummy particle");
  if (p_.boundary == Boundary::mdbc_english2022)
    require(ghost.size() == pos.size(), "mdbc_english2022: one ghost node per dummy particle");
  else
    require(ghost.empty(), "ghost nodes go with boundary = mdbc_english2022 only");
  require(probes_.size() == 0, "set_dummy_walls: call it before set_probes");
  bd_.set_dummies(grid_, std::move(pos), std::move(normal), p_.rho0, std::move(ghost));
  ++version_;
}

template <int Dim, class Kernel, backend::Backend B>
double Solver<Dim, Kernel, B>::wall_reach() const {
  // Lennard-Jones acts within r0; shifting needs the nearest wall normal within 2h
  return p_.shifting_A > 0 ? std::max(p_.lj_r0, 2.0 * p_.h()) : p_.lj_r0;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::ensure_buffers() {
  // du/dt: the compression work (paper, energy kinds) or the viscous heat (dissipation); the loss kind needs none
  fl_.ensure(p_.compute_dudt || (p_.correction_kind != CorrectionKind::none && p_.correction_kind != CorrectionKind::loss),
             p_.viscosity == Viscosity::alpha_vor,
             p_.shifting_A > 0, p_.xsph_continuity, p_.kernel_correction);
}

template <int Dim, class Kernel, backend::Backend B>
double Solver<Dim, Kernel, B>::stable_dt(double dt_cap) {
  const Real* a = fl_.dvdt.data();
  const Index n = fl_.cap;  // the stride
  const double max_a2 = B::reduce(
      fl_.n_active, 0.0,
      RIADA_LAMBDA(std::int64_t i) {
        double s = 0.0;
        for (int d = 0; d < Dim; ++d) s += double(a[d * n + i]) * a[d * n + i];
        return s;
      },
      RIADA_LAMBDA(double x, double y) { return x > y ? x : y; });
  double max_s = 0.0;
  if (p_.C_lj > 0 || p_.C_ac > 0) {
    const Real* w2 = fl_.omega2.data();
    max_s = B::reduce(
        fl_.n_active, 0.0, RIADA_LAMBDA(std::int64_t i) { return double(w2[i]); },
        RIADA_LAMBDA(double x, double y) { return x > y ? x : y; });
  }
  double dt = integrators::time_step(p_.h(), clk_.cs, alpha_max_, std::sqrt(max_a2), p_.C_cv, p_.C_f, max_s);
  if (p_.nu > 0) dt = std::min(dt, physics::kLaminarDtCoef * p_.h() * p_.h() / p_.nu);  // physics/laminar.hpp
  if (!(dt >= p_.dt_min)) {
    std::ostringstream s;
    s << "time step collapsed to " << dt << " s (floor dt_min = " << p_.dt_min << " s) at t = " << clk_.t
      << " s: max |dv/dt| = " << std::sqrt(max_a2) << " m/s^2, cs = " << clk_.cs << " m/s";
    diag_.message = s.str();
    return 0.0;
  }
  return dt > dt_cap ? dt_cap : dt;
}

template <int Dim, class Kernel, backend::Backend B>
Status Solver<Dim, Kernel, B>::step_once(double dt_cap) {
  const bool presorted = presorted_ == version_;  // open_transfer sorted it and nothing touched it since
  ++version_;
  // u^n, sorted; cs from u^n (scan_state at the end of the previous step)
  if (!presorted) sort_fluid();
  if (probes_.due(clk_.t)) probes_.record(clk_.t, probes_.values(context()));  // just sorted
  if (physics::whole_flow(p_.correction_kind) && p_.correction_bounded && std::isnan(clk_.e_bound)) {
    const solver::Sums e = mechanical_energy();  // E0: the first corrected step's start
    clk_.e_bound = e.a + e.b;
  }
  const bool loss = p_.correction_kind == CorrectionKind::loss;
  double e_start = 0.0;  // E_kin + E_pot + E_wall
  if (loss) {
    const solver::Sums e = mechanical_energy();
    e_start = e.a + e.b + wall_energy();
  }
  const solver::Clock before = clk_;
  fl_.save_base();
  double dt = 0.0;
  for (int stage = 0; stage < integrators::kTvdRk3Stages; ++stage) {
    if (stage > 0) sort_fluid();
    if (!ob_.empty()) impose_open(stage == 0 ? clk_.t : stage == 1 ? clk_.t + dt : clk_.t + 0.5 * dt);  // the stage's time
    compute_stage_fields();
    const bool shift = p_.shifting_A > 0 && stage == integrators::kTvdRk3Stages - 1;
    gather_rates(stage == 0, shift, p_.viscosity == Viscosity::alpha_vor);
    if (stage == 0 && (dt = stable_dt(dt_cap)) == 0.0) return Status::dt_collapse;
    update_stage(stage, dt);
    if (shift) apply_shift(dt);
  }
  if (p_.correction_kind != CorrectionKind::none) apply_correction(dt, e_start);
  density_filter();
  const double cs_before = clk_.cs;
  scan_state();
  if (nonfinite_ == 0 && p_.cs_keep_pressure && clk_.cs != cs_before) keep_pressure(cs_before);
  if (nonfinite_ > 0) return restore_last_good(dt, before);
  clk_.t += dt;
  if (!ob_.empty()) open_transfer();  // after the last check: the particle set changes
  clk_.dt = dt;
  ++clk_.steps;
  return Status::ok;
}

template <int Dim, class Kernel, backend::Backend B>
Status Solver<Dim, Kernel, B>::restore_last_good(double dt, const solver::Clock& before) {
  // keep the last good state: u^n is still in the base buffers
  // where: the bad particle of lowest id, at its last good position (u^n, same order)
  const Index n = fl_.n, st = fl_.cap;
  const Real *pos = fl_.pos.data(), *vel = fl_.vel.data(), *rho = fl_.rho.data();
  const Index* id = fl_.id.data();
  const Index worst = B::reduce(
      n, n,
      RIADA_LAMBDA(std::int64_t i) {
        bool bad = !std::isfinite(rho[i]) || rho[i] <= Real(0);
        for (int d = 0; d < Dim; ++d) bad = bad || !std::isfinite(pos[d * st + i]) || !std::isfinite(vel[d * st + i]);
        return bad ? static_cast<Index>(i) : n;
      },
      RIADA_LAMBDA(Index x, Index y) { return x == n ? y : y == n ? x : (id[y] < id[x] ? y : x); });
  std::ostringstream s;
  s << nonfinite_ << " fluid particles got a non-finite or non-positive velocity/density in the step from t = "
    << clk_.t << " s (dt = " << dt << " s, cs = " << clk_.cs << " m/s); state restored to t = " << clk_.t << " s";
  if (worst < n) {
    const Vec<Dim> r = fl_.host_r(fl_.pos0, worst);
    s << "; first: particle " << B::load(fl_.id.data(), worst) << ", last good position (";
    for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << r[d];
    s << ") m";
  }
  diag_.message = s.str();
  fl_.restore_base();  // pos0 was wrapped with pos: e_periodic keeps what the step's wraps booked
  clk_.delta_e = before.delta_e;
  clk_.e_withheld = before.e_withheld;
  clk_.e_viscous = before.e_viscous;
  clk_.e_lost = before.e_lost;
  scan_state();
  return Status::non_finite;
}

template <int Dim, class Kernel, backend::Backend B>
Status Solver<Dim, Kernel, B>::step(std::int64_t n) {
  diag_.status = Status::ok;
  for (std::int64_t k = 0; k < n; ++k) {
    const Status s = step_once(1.0e30);
    if (s != Status::ok) return diag_.status = s;
  }
  return Status::ok;
}

template <int Dim, class Kernel, backend::Backend B>
Status Solver<Dim, Kernel, B>::advance(double t_end, std::int64_t max_steps) {
  diag_.status = Status::ok;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    const double left = t_end - clk_.t;
    if (left <= 1e-12 * (1.0 + std::abs(t_end))) break;
    const Status s = step_once(left);
    if (s != Status::ok) return diag_.status = s;
  }
  if (std::abs(t_end - clk_.t) <= 1e-12 * (1.0 + std::abs(t_end))) clk_.t = t_end, ++version_;  // land exactly
  return Status::ok;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::sync() {
  ++version_;
  sort_fluid();
  scan_state();
}

}  // namespace riada
