// Stage sequencing of the WCSPH step (SPEC §1). Backend calls only; the formulas
// live in physics/, the pair sums in interactions/, the storage in solver/.
#include "riada/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "riada/backend/serial.hpp"
#include "riada/integrators/time_step.hpp"
#include "riada/integrators/tvd_rk3_shu_osher1988.hpp"
#include "riada/physics/eos.hpp"
#include "riada/physics/thermo_correction.hpp"
#include "riada/variants.hpp"

namespace riada {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

// the paper's two models (constructor and set_params)
void require_models(const SolverParams& p) {
  require(p.correction_coef >= 0 && p.correction_v_floor >= 0, "correction_coef and correction_v_floor must be >= 0");
  require(p.vor_c_max >= p.vor_c_min && p.vor_c_min >= 0 && p.vor_alpha_low >= 0 && p.vor_slope >= 0,
          "alpha_vor: need 0 <= c_min <= c_max, alpha_low >= 0 and slope >= 0");
}

}  // namespace

template <int Dim, class Kernel, backend::Backend B>
Solver<Dim, Kernel, B>::Solver(const SolverParams& p, Buf<Real> fluid_pos, Buf<Real> fluid_vel, Buf<Real> fluid_rho,
                               Buf<Real> wall_pos, Buf<Real> wall_normal)
    : p_(p) {
  require(p.dp > 0 && p.h > 0, "dp and h must be positive");
  require(p.rho0 > 0 && p.gamma >= 1, "rho0 must be positive and gamma >= 1");
  require(p.cs_min > 0, "cs_min must be positive");
  require(p.C_cv > 0 && p.C_f > 0, "C_cv and C_f must be positive");
  require(p.lj_r0 > 0 && p.lj_r0 <= 2 * p.h, "lj_r0 must lie in (0, 2h]");
  require(p.cell_factor >= 1.0, "cell_factor must be >= 1 (cells no smaller than 2h)");
  require_models(p);
  for (int d = 0; d < Dim; ++d)
    require(p.domain_hi[d] > p.domain_lo[d], "domain_hi must exceed domain_lo on every axis");
  require(fluid_pos.size() % Dim == 0, "fluid positions: size is not a multiple of dim");
  const Index n = static_cast<Index>(fluid_pos.size() / Dim);
  require(n > 0, "no fluid particles");
  require(fluid_vel.size() == fluid_pos.size(), "fluid velocities: size differs from positions");
  require(fluid_rho.empty() || fluid_rho.size() == n, "fluid densities: one per particle");
  require(wall_pos.size() % Dim == 0, "wall positions: size is not a multiple of dim");
  require(wall_normal.size() == wall_pos.size(), "wall normals: one per wall particle");

  grid_ = neighbors::CellGrid<Dim>::make(p.domain_lo, p.domain_hi, 2.0 * p.h * p.cell_factor);
  clk_.mass = p.rho0 * std::pow(p.dp, Dim);
  fl_.init(std::move(fluid_pos), std::move(fluid_vel), std::move(fluid_rho), p.rho0, grid_.ncells);
  ensure_buffers();
  // walls: sorted by cell once; every one must lie in the box
  bd_.set_walls(grid_, std::move(wall_pos), std::move(wall_normal));

  sort_fluid();
  if (fl_.n_active != fl_.n) {
    const Index i = fl_.n_active;
    const Vec<Dim> r = particles::load<Dim>(fl_.pos.data(), n, i);
    std::ostringstream s;
    s << (n - fl_.n_active) << " fluid particles lie outside the domain box, e.g. particle " << fl_.id[i] << " at (";
    for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << r[d];
    s << ")";
    throw std::invalid_argument(s.str());
  }
  scan_state();
  require(nonfinite_ == 0, "fluid velocities or densities are not finite");
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_params(const SolverParams& p) {
  require(p.dp == p_.dp && p.h == p_.h && p.rho0 == p_.rho0 && p.gamma == p_.gamma,
          "set_params: dp, h, rho0 and gamma are fixed for the life of a solver");
  require(p.cell_factor == p_.cell_factor, "set_params: cell_factor is fixed for the life of a solver");
  require(p.boundary == p_.boundary, "set_params: the wall model (boundary) is fixed for the life of a solver");
  require_models(p);
  for (int d = 0; d < 3; ++d)
    require(p.domain_lo[d] == p_.domain_lo[d] && p.domain_hi[d] == p_.domain_hi[d],
            "set_params: the domain box is fixed for the life of a solver");
  require(p.cs_min > 0 && p.C_cv > 0 && p.C_f > 0, "cs_min, C_cv and C_f must be positive");
  require(p.C_lj >= 0 && p.C_ac >= 0, "C_lj and C_ac must be >= 0");
  require(p.damping >= 0, "damping must be >= 0");
  require(p.shifting_A >= 0 && p.shifting_R >= 0 && p.shifting_max >= 0, "shifting_A, shifting_R and shifting_max must be >= 0");
  require(p.lj_r0 > 0 && p.lj_r0 <= 2 * p.h, "lj_r0 must lie in (0, 2h]");
  p_ = p;
  ensure_buffers();
  scan_state();
  ++version_;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_dummy_walls(Buf<Real> pos, Buf<Real> normal) {
  require(dummy_walls(), "set_dummy_walls: the wall model (boundary) is not dummy_adami2012");
  require(pos.size() % Dim == 0, "dummy wall positions: size is not a multiple of dim");
  require(normal.size() == pos.size(), "dummy wall normals: one per dummy particle");
  require(probes_.size() == 0, "set_dummy_walls: call it before set_probes");
  bd_.set_dummies(grid_, std::move(pos), std::move(normal), p_.rho0);
  ++version_;
}

template <int Dim, class Kernel, backend::Backend B>
double Solver<Dim, Kernel, B>::wall_reach() const {
  // Lennard-Jones acts within r0; shifting needs the nearest wall normal within 2h
  return p_.shifting_A > 0 ? std::max(p_.lj_r0, 2.0 * p_.h) : p_.lj_r0;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::ensure_buffers() {
  fl_.ensure(p_.compute_dudt || p_.correction != CorrectionKind::none, p_.viscosity == Viscosity::alpha_vor,
             p_.shifting_A > 0);
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::compute_stage_fields() {
  const Ctx ctx = context();
  const physics::TaitEOS eos = ctx.eos;
  const Real* rho = fl_.rho.data();
  Real* out = fl_.prho2.data();
  B::parallel_for(fl_.n_active, [=](std::int64_t i) { out[i] = eos.pressure(rho[i]) / (rho[i] * rho[i]); });
  if (bd_.nd > 0) {  // dummy walls: p_w from the fluid of this stage (the cell lists are fresh)
    const auto dw = ctx.dummy_pressure();
    B::parallel_for(bd_.nd, [=](std::int64_t w) { dw(static_cast<Index>(w)); });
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
        [=](std::int64_t i) {
          al[i] = law.alpha(w[i]);
          return double(al[i]);
        },
        [](double x, double y) { return x > y ? x : y; });
  }
}

template <int Dim, class Kernel, backend::Backend B>
physics::AlphaVorLopez2010 Solver<Dim, Kernel, B>::alpha_vor() const {
  return physics::AlphaVorLopez2010::make(p_.dp, p_.vor_c_min, p_.vor_c_max, p_.vor_exponent, p_.vor_alpha_low,
                                          p_.vor_slope);
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::gather_rates(bool wall_check, bool shift, bool vort) {
  const Ctx ctx = context();
  interactions::FluidRates<Dim, Kernel, typename B::Walk> f;
  const Real h = Real(p_.h);
  f.kernel = ctx.kernel;
  f.visc = physics::Monaghan1994::make(h, Real(p_.beta), Real(p_.eta2_factor));
  f.xsph = physics::XSPH{Real(p_.xsph_eps), p_.xsph_bounded};
  f.delta = physics::DeltaSPHMolteni2009::make(Real(p_.delta), h, Real(clk_.cs));
  f.use_delta = p_.density_filter == DensityFilter::delta_sph_molteni2009 ||
                p_.density_filter == DensityFilter::delta_sph_fourtakas2019;
  if (p_.density_filter == DensityFilter::delta_sph_fourtakas2019)  // hydrostatic part left out (density.hpp)
    for (int d = 0; d < Dim; ++d) f.delta.g_over_cs2[d] = Real(p_.rho0 * p_.gravity[d] / (clk_.cs * clk_.cs));
  f.lj = ctx.lj;
  f.grid = grid_;
  f.cell_start = ctx.cell_start;
  f.wall_cell_start = ctx.wall_cell_start;
  f.wall_reach2 = Real(wall_reach() * wall_reach());
  f.fluid = fl_.view(true);
  f.wall = ctx.wall;
  f.dummy = ctx.dummy;
  f.dummy_cell_start = ctx.dummy_cell_start;
  f.dummy_p = ctx.dummy_p;
  f.dummy_rho = ctx.dummy_rho;
  const Index n = fl_.n;
  f.out = particles::RatesView<Dim>{fl_.drdt.data(), fl_.dvdt.data(), fl_.drho.data(), fl_.or_null(fl_.dudt),
                                    wall_check && (p_.C_lj > 0 || p_.C_ac > 0) ? fl_.omega2.data() : nullptr,
                                    shift ? fl_.gradc.data() : nullptr, vort ? fl_.or_null(fl_.vort) : nullptr, n};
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
  ++gather_passes_[walk_ == backend::GatherWalk::direct ? 0 : 1];
  B::gather_rates(f, fl_.n_active, walk_);
  // behind-wall flags of this state -> ids that ever crossed; inactive (out-of-box)
  // particles are frozen: zero rates
  const Index na = fl_.n_active;
  Real *drdt = fl_.drdt.data(), *dvdt = fl_.dvdt.data(), *drho = fl_.drho.data();
  Real *dudt = fl_.or_null(fl_.dudt), *w = vort ? fl_.or_null(fl_.vort) : nullptr;
  std::uint8_t *behind = fl_.behind.data(), *ever = fl_.crossed_ever.data();
  const Index* id = fl_.id.data();
  B::parallel_for(n, [=](std::int64_t i) {
    if (i < na) {
      if (wall_check && behind[i]) ever[id[i]] = 1;
      return;
    }
    for (int d = 0; d < Dim; ++d) drdt[d * n + i] = dvdt[d * n + i] = Real(0);
    drho[i] = Real(0);
    if (dudt) dudt[i] = Real(0);
    if (w) w[i] = Real(0);
    behind[i] = 0;
  });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::update_stage(int stage, double dt) {
  const integrators::TvdRk3Stage s = integrators::TvdRk3Stage::of(stage);
  const Real h = Real(dt);
  const Index n = fl_.n;
  Real *pos = fl_.pos.data(), *vel = fl_.vel.data(), *rho = fl_.rho.data();
  const Real *pos0 = fl_.pos0.data(), *vel0 = fl_.vel0.data(), *rho0 = fl_.rho0.data();
  const Real *drdt = fl_.drdt.data(), *dvdt = fl_.dvdt.data(), *drho = fl_.drho.data();
  B::parallel_for(fl_.n_active, [=](std::int64_t i) {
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
  const Real h = Real(p_.h), step = Real(dt);
  const Index n = fl_.n;
  Real* pos = fl_.pos.data();
  const Real *vel = fl_.vel.data(), *gc = fl_.gradc.data();
  B::parallel_for(fl_.n_active, [=](std::int64_t i) {
    const Vec<Dim> g = particles::load<Dim>(gc, n, static_cast<Index>(i));
    const Real speed = sqrt(norm2(particles::load<Dim>(vel, n, static_cast<Index>(i))));
    const Real s = sh.factor(sqrt(norm2(g)), h, speed, step);
    for (int d = 0; d < Dim; ++d) pos[d * n + i] += s * g[d];
  });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::apply_correction(double dt) {
  // after the RK3 update, with du/dt of the last stage's gather (same particle order)
  const physics::ThermoCorrection tc{p_.correction, Real(p_.correction_coef), Real(p_.correction_v_floor)};
  const Real step = Real(dt);
  const Index n = fl_.n;
  const double m = clk_.mass;
  Real* vel = fl_.vel.data();
  const Real *rho = fl_.rho.data(), *dudt = fl_.dudt.data();
  clk_.delta_e += B::reduce(
      fl_.n_active, 0.0,
      [=](std::int64_t i) {
        Vec<Dim> v = particles::load<Dim>(vel, n, static_cast<Index>(i));
        const Real v2 = norm2(v);
        const Real f = tc.factor(sqrt(v2), dudt[i], step, rho[i]);
        if (f == Real(1)) return 0.0;
        v *= f;
        particles::store<Dim>(vel, n, static_cast<Index>(i), v);
        return 0.5 * m * (double(norm2(v)) - double(v2));
      },
      [](double x, double y) { return x + y; });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_probes(std::vector<Real> points, double interval, double S_min, std::vector<int> kinds,
                                        std::vector<double> radius, std::vector<double> wall_spacing,
                                        std::vector<Real> normals) {
  probes_.set(std::move(points), interval, S_min, std::move(kinds), std::move(radius), std::move(wall_spacing),
              std::move(normals), dummy_walls() ? bd_.dummies() : bd_.walls(), dummy_walls(), p_.dp, clk_.t);
}

template <int Dim, class Kernel, backend::Backend B>
std::vector<double> Solver<Dim, Kernel, B>::probe_now() {
  sort_fluid();  // cell lists of this state (a stable re-sort of sorted data changes nothing)
  return probes_.values(context());
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::keep_pressure(double cs_before) {
  const physics::TaitEOS from = physics::TaitEOS::make(Real(p_.rho0), Real(cs_before), Real(p_.gamma));
  const physics::TaitEOS to = physics::TaitEOS::make(Real(p_.rho0), Real(clk_.cs), Real(p_.gamma));
  Real* rho = fl_.rho.data();
  B::parallel_for(fl_.n_active, [=](std::int64_t i) { rho[i] = to.density_keeping_pressure(rho[i], from); });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::density_filter() {
  if (p_.density_filter != DensityFilter::sigma_clip || fl_.n_active < 2) return;
  const Real* rho = fl_.rho.data();
  const double n = fl_.n_active;
  const double mean =
      B::reduce(fl_.n_active, 0.0, [=](std::int64_t i) { return double(rho[i]); }, [](double a, double b) { return a + b; }) /
      n;
  const double var = B::reduce(
                         fl_.n_active, 0.0,
                         [=](std::int64_t i) {
                           const double d = rho[i] - mean;
                           return d * d;
                         },
                         [](double a, double b) { return a + b; }) /
                     n;
  const physics::SigmaClip clip = physics::SigmaClip::make(mean, std::sqrt(var), p_.sigma_k);
  Real* r = fl_.rho.data();
  B::parallel_for(fl_.n_active, [=](std::int64_t i) { r[i] = clip.apply(r[i]); });
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::scan_state() {
  // max |v| over the active particles (they set cs); non-finite values anywhere:
  // a particle whose position went NaN is sorted out of the box, and must still count.
  const Real *pos = fl_.pos.data(), *vel = fl_.vel.data(), *rho = fl_.rho.data();
  const Index n = fl_.n, na = fl_.n_active;
  const solver::Sums s = B::reduce(
      n, solver::Sums{},
      [=](std::int64_t i) {
        double v2 = 0.0, r2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          v2 += double(vel[d * n + i]) * vel[d * n + i];
          r2 += double(pos[d * n + i]) * pos[d * n + i];
        }
        const bool bad = !std::isfinite(v2) || !std::isfinite(r2) || !std::isfinite(rho[i]) || rho[i] <= Real(0);
        return solver::Sums{(bad || i >= na) ? 0.0 : v2, bad ? 1.0 : 0.0};
      },
      [](solver::Sums a, solver::Sums b) { return solver::Sums{a.a > b.a ? a.a : b.a, a.b + b.b}; });
  clk_.max_v = std::sqrt(s.a);
  nonfinite_ = static_cast<std::int64_t>(s.b);
  clk_.cs = integrators::sound_speed(clk_.max_v, p_.cs_factor, p_.cs_min);
}

template <int Dim, class Kernel, backend::Backend B>
double Solver<Dim, Kernel, B>::stable_dt(double dt_cap) {
  const Real* a = fl_.dvdt.data();
  const Index n = fl_.n;
  const double max_a2 = B::reduce(
      fl_.n_active, 0.0,
      [=](std::int64_t i) {
        double s = 0.0;
        for (int d = 0; d < Dim; ++d) s += double(a[d * n + i]) * a[d * n + i];
        return s;
      },
      [](double x, double y) { return x > y ? x : y; });
  double max_s = 0.0;
  if (p_.C_lj > 0 || p_.C_ac > 0) {
    const Real* w2 = fl_.omega2.data();
    max_s = B::reduce(
        fl_.n_active, 0.0, [=](std::int64_t i) { return double(w2[i]); },
        [](double x, double y) { return x > y ? x : y; });
  }
  double dt = integrators::time_step(p_.h, clk_.cs, alpha_max_, std::sqrt(max_a2), p_.C_cv, p_.C_f, max_s);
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
  ++version_;
  // u^n, sorted; cs from u^n (scan_state at the end of the previous step)
  sort_fluid();
  if (probes_.due(clk_.t)) probes_.record(clk_.t, probes_.values(context()));  // just sorted
  const double delta_e_before = clk_.delta_e;
  fl_.save_base();
  double dt = 0.0;
  for (int stage = 0; stage < integrators::kTvdRk3Stages; ++stage) {
    if (stage > 0) sort_fluid();
    compute_stage_fields();
    const bool shift = p_.shifting_A > 0 && stage == integrators::kTvdRk3Stages - 1;
    gather_rates(stage == 0, shift, p_.viscosity == Viscosity::alpha_vor);
    if (stage == 0 && (dt = stable_dt(dt_cap)) == 0.0) return Status::dt_collapse;
    update_stage(stage, dt);
    if (shift) apply_shift(dt);
  }
  if (p_.correction != CorrectionKind::none) apply_correction(dt);
  density_filter();
  const double cs_before = clk_.cs;
  scan_state();
  if (nonfinite_ == 0 && p_.cs_keep_pressure && clk_.cs != cs_before) keep_pressure(cs_before);
  if (nonfinite_ > 0) return restore_last_good(dt, delta_e_before);
  clk_.t += dt;
  clk_.dt = dt;
  ++clk_.steps;
  return Status::ok;
}

template <int Dim, class Kernel, backend::Backend B>
Status Solver<Dim, Kernel, B>::restore_last_good(double dt, double delta_e_before) {
  // keep the last good state: u^n is still in the base buffers
  // where: the bad particle of lowest id, at its last good position (u^n, same order)
  const Index n = fl_.n;
  const Real *pos = fl_.pos.data(), *vel = fl_.vel.data(), *rho = fl_.rho.data();
  const Index* id = fl_.id.data();
  const Index worst = B::reduce(
      n, n,
      [=](std::int64_t i) {
        bool bad = !std::isfinite(rho[i]) || rho[i] <= Real(0);
        for (int d = 0; d < Dim; ++d) bad = bad || !std::isfinite(pos[d * n + i]) || !std::isfinite(vel[d * n + i]);
        return bad ? static_cast<Index>(i) : n;
      },
      [=](Index x, Index y) { return x == n ? y : y == n ? x : (id[y] < id[x] ? y : x); });
  std::ostringstream s;
  s << nonfinite_ << " fluid particles got a non-finite or non-positive velocity/density in the step from t = "
    << clk_.t << " s (dt = " << dt << " s, cs = " << clk_.cs << " m/s); state restored to t = " << clk_.t << " s";
  if (worst < n) {
    s << "; first: particle " << fl_.id[worst] << ", last good position (";
    for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << fl_.pos0[d * n + worst];
    s << ") m";
  }
  diag_.message = s.str();
  fl_.restore_base();
  clk_.delta_e = delta_e_before;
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

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::evaluate_rates() {
  sort_fluid();
  compute_stage_fields();
  gather_rates(true, false, true);
}

template <int Dim, class Kernel, backend::Backend B>
const Diagnostics& Solver<Dim, Kernel, B>::diagnostics() {
  if (diag_version_ == version_) return diag_;
  // the stage fields (p/rho^2, p_w) of the state being reported; no gather of all pairs
  sort_fluid();
  compute_stage_fields();
  solver::measure<Dim, B>(diag_, context(), fl_, bd_.nb, dummy_walls(), clk_, p_.gravity);
  diag_version_ = version_;
  return diag_;
}

template <int Dim, class Kernel, backend::Backend B>
std::int64_t Solver<Dim, Kernel, B>::count_pairs() {
  sort_fluid();
  const Kernel k = Kernel::make(Real(p_.h));
  const Real supp2 = k.support() * k.support();
  const Real r02 = Real(p_.lj_r0 * p_.lj_r0);
  const neighbors::CellGrid<Dim> g = grid_;
  const Index *cs = fl_.cell_start.data(), *ws = bd_.wcell_start.data();
  const Real* pos = fl_.pos.data();
  const Index n = fl_.n;
  const particles::BoundaryView<Dim> wall = bd_.walls();
  return B::reduce(
      fl_.n_active, std::int64_t(0),
      [=](std::int64_t a) {
        const Vec<Dim> ra = particles::load<Dim>(pos, n, static_cast<Index>(a));
        int c[Dim] = {};
        g.coords(ra, c);
        std::int64_t cnt = 0;
        neighbors::for_each_neighbor_run(g, cs, c, [&](Index b0, Index b1) {
          for (Index b = b0; b < b1; ++b)
            if (b != a && norm2(ra - particles::load<Dim>(pos, n, b)) < supp2) ++cnt;
        });
        neighbors::for_each_wall_within<typename B::Walk>(g, ws, wall, ra, c, r02,
                                                          [&](Index, const Vec<Dim>&, Real) { ++cnt; });
        return cnt;
      },
      [](std::int64_t x, std::int64_t y) { return x + y; });
}

template <int Dim, class Kernel, backend::Backend B>
std::vector<Real> Solver<Dim, Kernel, B>::pressure() const {
  const physics::TaitEOS eos = physics::TaitEOS::make(Real(p_.rho0), Real(clk_.cs), Real(p_.gamma));
  std::vector<Real> p(fl_.n);
  const Real* rho = fl_.rho.data();
  Real* out = p.data();
  B::parallel_for(fl_.n, [=](std::int64_t i) { out[i] = eos.pressure(rho[i]); });
  return p;
}

#define RIADA_INSTANTIATE(DIM, KERNEL, NAME)                \
  template class Solver<DIM, KERNEL, backend::OpenMP>;  \
  template class Solver<DIM, KERNEL, backend::Serial>;
RIADA_FOR_EACH_VARIANT(RIADA_INSTANTIATE)

}  // namespace riada
