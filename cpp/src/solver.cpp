// Stage sequencing of the WCSPH step (SPEC §1). Backend calls only; the formulas
// live in physics/, the pair sums in interactions/.
#include "riada/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "riada/backend/openmp.hpp"
#include "riada/integrators/time_step.hpp"
#include "riada/integrators/tvd_rk3_shu_osher1988.hpp"
#include "riada/interactions/dummy_pressure.hpp"
#include "riada/interactions/fluid_rates.hpp"
#include "riada/interactions/probe.hpp"
#include "riada/interactions/wall_loads.hpp"
#include "riada/interactions/wall_probe.hpp"
#include "riada/physics/alpha_vor.hpp"
#include "riada/physics/eos.hpp"
#include "riada/variants.hpp"

namespace riada {

namespace be = riada::backend;

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

// Reorder the blocks of n values of a field by perm, one block at a time through
// `tmp` (n entries). The buffers keep their size: no scratch of the largest field is
// swapped in, which used to leave scalar fields with 3n of capacity.
template <class T>
void permute(std::vector<T>& field, const std::vector<Index>& perm, Index n, T* tmp) {
  if (field.empty()) return;
  const std::size_t blocks = field.size() / n;
  for (std::size_t d = 0; d < blocks; ++d) {
    T* f = field.data() + d * n;
    be::gather(f, perm.data(), n, tmp);
    be::parallel_for(n, [&](std::int64_t i) { f[i] = tmp[i]; });
  }
}

// the paper's two models (constructor and set_params)
void require_models(const SolverParams& p) {
  require(p.correction_coef >= 0 && p.correction_v_floor >= 0, "correction_coef and correction_v_floor must be >= 0");
  require(p.vor_c_max >= p.vor_c_min && p.vor_c_min >= 0 && p.vor_alpha_low >= 0 && p.vor_slope >= 0,
          "alpha_vor: need 0 <= c_min <= c_max, alpha_low >= 0 and slope >= 0");
}

struct Sums {
  double a = 0.0, b = 0.0;
};

// Fixed particles (walls, dummies) sorted by cell once: the fluid walks the cells
// around its own (neighbors/wall_walk.hpp). pos and normal (Dim blocks of n) are
// permuted in place; cell_start gets the cell runs and nrm the quantized normals.
template <int Dim>
void sort_fixed(const neighbors::CellGrid<Dim>& grid, const char* what, std::vector<Real>& pos,
                std::vector<Real>& normal, std::vector<Index>& cell_start, std::vector<std::int8_t>& nrm) {
  const Index n = static_cast<Index>(pos.size() / Dim);
  std::vector<Index> key(n), perm(n), slot(n);
  for (Index i = 0; i < n; ++i) {
    const Vec<Dim> r = particles::load<Dim>(pos.data(), n, i);
    key[i] = grid.key(r);
    if (key[i] == grid.ncells) {
      std::ostringstream s;
      s << what << " particle " << i << " at (";
      for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << r[d];
      s << ") lies outside the domain box";
      throw std::invalid_argument(s.str());
    }
  }
  cell_start.assign(static_cast<std::size_t>(grid.ncells) + 2, 0);
  if (n > 0) {
    std::vector<Index> id(n);
    for (Index i = 0; i < n; ++i) id[i] = i;
    be::counting_sort(key.data(), n, grid.ncells + 1, cell_start.data(), perm.data(), slot.data(), id.data());
    std::vector<Real> tmp(n);
    permute(pos, perm, n, tmp.data());
    permute(normal, perm, n, tmp.data());
  }
  nrm.resize(normal.size());
  for (std::size_t k = 0; k < normal.size(); ++k) nrm[k] = particles::quantize_normal(normal[k]);
}

}  // namespace

template <int Dim, class Kernel>
Solver<Dim, Kernel>::Solver(const SolverParams& p, std::vector<Real> fluid_pos, std::vector<Real> fluid_vel,
                            std::vector<Real> fluid_rho, std::vector<Real> wall_pos,
                            std::vector<Real> wall_normal)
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
  n_ = static_cast<Index>(fluid_pos.size() / Dim);
  require(n_ > 0, "no fluid particles");
  require(fluid_vel.size() == fluid_pos.size(), "fluid velocities: size differs from positions");
  require(fluid_rho.empty() || fluid_rho.size() == n_, "fluid densities: one per particle");
  require(wall_pos.size() % Dim == 0, "wall positions: size is not a multiple of dim");
  nb_ = static_cast<Index>(wall_pos.size() / Dim);
  require(wall_normal.size() == wall_pos.size(), "wall normals: one per wall particle");

  grid_ = neighbors::CellGrid<Dim>::make(p.domain_lo, p.domain_hi, 2.0 * p.h * p.cell_factor);
  mass_ = p.rho0 * std::pow(p.dp, Dim);

  pos_ = std::move(fluid_pos);
  vel_ = std::move(fluid_vel);
  rho_ = fluid_rho.empty() ? std::vector<Real>(n_, static_cast<Real>(p.rho0)) : std::move(fluid_rho);
  id_.resize(n_);
  for (Index i = 0; i < n_; ++i) id_[i] = i;
  pos0_.resize(pos_.size());
  vel0_.resize(vel_.size());
  rho0_.resize(n_);
  drdt_.resize(pos_.size());
  dvdt_.resize(vel_.size());
  drho_.resize(n_);
  prho2_.resize(n_);
  omega2_.resize(n_);
  ensure_buffers();
  key_.resize(n_);
  perm_.resize(n_);
  slot_.resize(n_);
  cell_start_.resize(static_cast<std::size_t>(grid_.ncells) + 2);
  behind_.assign(n_, 0);
  crossed_ever_.assign(n_, 0);

  // Walls: sorted by cell once; every one must lie in the box.
  sort_fixed<Dim>(grid_, "wall", wall_pos, wall_normal, wcell_start_, wnrm_);
  wpos_ = std::move(wall_pos);

  sort_fluid();
  if (n_active_ != n_) {
    for (Index i = n_active_; i < n_; ++i) {
      const Vec<Dim> r = particles::load<Dim>(pos_.data(), n_, i);
      std::ostringstream s;
      s << (n_ - n_active_) << " fluid particles lie outside the domain box, e.g. particle " << id_[i] << " at (";
      for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << r[d];
      s << ")";
      throw std::invalid_argument(s.str());
    }
  }
  scan_state();
  require(nonfinite_ == 0, "fluid velocities or densities are not finite");
  refresh_diagnostics();
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::set_params(const SolverParams& p) {
  require(p.dp == p_.dp && p.h == p_.h && p.rho0 == p_.rho0 && p.gamma == p_.gamma,
          "set_params: dp, h, rho0 and gamma are fixed for the life of a solver");
  require(p.cell_factor == p_.cell_factor, "set_params: cell_factor is fixed for the life of a solver");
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
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::set_dummy_walls(std::vector<Real> pos, std::vector<Real> normal) {
  require(pos.size() % Dim == 0, "dummy wall positions: size is not a multiple of dim");
  require(normal.size() == pos.size(), "dummy wall normals: one per dummy particle");
  require(n_probe_ == 0, "set_dummy_walls: call it before set_probes");
  sort_fixed<Dim>(grid_, "dummy wall", pos, normal, dcell_start_, dnrm_);
  nd_ = static_cast<Index>(pos.size() / Dim);
  dpos_ = std::move(pos);
  dp_w_.assign(nd_, Real(0));
  drho_w_.assign(nd_, Real(p_.rho0));
  refresh_diagnostics();
}

template <int Dim, class Kernel>
interactions::DummyPressure<Dim, Kernel> Solver<Dim, Kernel>::dummy_pressure_functor(const physics::TaitEOS& eos) const {
  // p_w of the dummies from the fluid as it is now (the cell lists must be those of the current positions)
  interactions::DummyPressure<Dim, Kernel> dw{};
  dw.kernel = Kernel::make(Real(p_.h));
  dw.eos = eos;
  dw.grid = grid_;
  dw.cell_start = cell_start_.data();
  dw.fluid = particles::FluidView<Dim>{pos_.data(), vel_.data(), rho_.data(), nullptr, nullptr, n_};
  dw.dummy = dummy_view();
  for (int d = 0; d < Dim; ++d) dw.gravity[d] = Real(p_.gravity[d]);
  dw.p_min = Real(p_.dummy_p_min);
  return dw;
}

template <int Dim, class Kernel>
double Solver<Dim, Kernel>::wall_reach() const {
  // Lennard-Jones acts within r0; shifting needs the nearest wall normal within 2h
  return p_.shifting_A > 0 ? std::max(p_.lj_r0, 2.0 * p_.h) : p_.lj_r0;
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::ensure_buffers() {
  // allocated when a model first needs them; vorticity starts at 0 (a fluid at rest)
  if ((p_.compute_dudt || p_.correction != CorrectionKind::none) && dudt_.empty()) dudt_.assign(n_, Real(0));
  if (p_.viscosity == Viscosity::alpha_vor && vort_.empty()) {
    vort_.assign(n_, Real(0));
    alpha_.assign(n_, Real(0));
  }
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::sort_fluid() {
  const neighbors::CellGrid<Dim> g = grid_;
  const Real* pos = pos_.data();
  const Index n = n_;
  Index* key = key_.data();
  be::parallel_for(n, [&](std::int64_t i) {
    key[i] = g.key(particles::load<Dim>(pos, n, static_cast<Index>(i)));
  });
  be::counting_sort(key_.data(), n_, grid_.ncells + 1, cell_start_.data(), perm_.data(), slot_.data(),
                    id_.data());
  // scratch: drdt (the rates are dead at a sort: consumed by the stage update, or
  // recomputed by the next gather) and slot (dead once the sort is done)
  Real* tmp = drdt_.data();
  permute(pos_, perm_, n_, tmp);
  permute(vel_, perm_, n_, tmp);
  permute(rho_, perm_, n_, tmp);
  permute(pos0_, perm_, n_, tmp);
  permute(vel0_, perm_, n_, tmp);
  permute(rho0_, perm_, n_, tmp);
  permute(id_, perm_, n_, slot_.data());
  permute(vort_, perm_, n_, tmp);
  n_active_ = cell_start_[grid_.ncells];
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::compute_stage_fields() {
  const physics::TaitEOS eos = physics::TaitEOS::make(Real(p_.rho0), Real(cs_), Real(p_.gamma));
  const Real* rho = rho_.data();
  Real* out = prho2_.data();
  be::parallel_for(n_active_, [&](std::int64_t i) { out[i] = eos.pressure(rho[i]) / (rho[i] * rho[i]); });
  if (nd_ > 0) {  // dummy walls: p_w from the fluid of this stage (the cell lists are fresh)
    interactions::DummyPressure<Dim, Kernel> dw = dummy_pressure_functor(eos);
    dw.p_out = dp_w_.data();
    dw.rho_out = drho_w_.data();
    be::parallel_for(nd_, [&](std::int64_t w) { dw(static_cast<Index>(w)); });
  }
  alpha_max_ = p_.alpha;
  if (p_.viscosity == Viscosity::alpha_vor) {
    // alpha of this stage from the vorticity of the previous gather (one stage behind:
    // the pair alpha needs alpha_b of every neighbour before the pass starts)
    const physics::AlphaVorLopez2010 law = alpha_vor();
    const Real* w = vort_.data();
    Real* al = alpha_.data();
    alpha_max_ = be::reduce(
        n_active_, 0.0,
        [&](std::int64_t i) {
          al[i] = law.alpha(w[i]);
          return double(al[i]);
        },
        [](double x, double y) { return x > y ? x : y; });
  }
}

template <int Dim, class Kernel>
physics::AlphaVorLopez2010 Solver<Dim, Kernel>::alpha_vor() const {
  return physics::AlphaVorLopez2010::make(p_.dp, p_.vor_c_min, p_.vor_c_max, p_.vor_exponent, p_.vor_alpha_low,
                                          p_.vor_slope);
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::run_gather(const interactions::FluidRates<Dim, Kernel>& f) const {
  const Index n = n_active_;
  ++gather_passes_[direct_gather_ ? 0 : 1];
  if (direct_gather_) {  // the reference walk (tests)
    be::parallel_for_dynamic(n, [&](std::int64_t a) { f(static_cast<Index>(a)); });
    return;
  }
  // one vector loop per set of optional terms (interactions/fluid_rates.hpp)
  const interactions::Features ft = f.features();
  auto go = [&]<bool A, bool V, bool X>() {
    be::parallel_for_dynamic(n, [&](std::int64_t a) {
      f.template eval<interactions::StaticFeatures<A, V, X>>(static_cast<Index>(a));
    });
  };
  if (ft.extras) {
    if (ft.alpha) ft.vort ? go.template operator()<true, true, true>() : go.template operator()<true, false, true>();
    else ft.vort ? go.template operator()<false, true, true>() : go.template operator()<false, false, true>();
  } else {
    if (ft.alpha) ft.vort ? go.template operator()<true, true, false>() : go.template operator()<true, false, false>();
    else ft.vort ? go.template operator()<false, true, false>() : go.template operator()<false, false, false>();
  }
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::gather_rates(bool wall_check, bool shift, bool vort) {
  interactions::FluidRates<Dim, Kernel> f;
  const Real h = Real(p_.h);
  f.kernel = Kernel::make(h);
  f.visc = physics::Monaghan1994::make(h, Real(p_.beta), Real(p_.eta2_factor));
  f.xsph = physics::XSPH{Real(p_.xsph_eps), p_.xsph_bounded};
  f.delta = physics::DeltaSPHMolteni2009::make(Real(p_.delta), h, Real(cs_));
  f.use_delta = p_.density_filter == DensityFilter::delta_sph_molteni2009 ||
                p_.density_filter == DensityFilter::delta_sph_fourtakas2019;
  if (p_.density_filter == DensityFilter::delta_sph_fourtakas2019)  // hydrostatic part left out (density.hpp)
    for (int d = 0; d < Dim; ++d) f.delta.g_over_cs2[d] = Real(p_.rho0 * p_.gravity[d] / (cs_ * cs_));
  f.lj = physics::LennardJones::make(Real(p_.lj_D), Real(p_.lj_r0), p_.lj_p1, p_.lj_p2);
  f.grid = grid_;
  f.cell_start = cell_start_.data();
  f.wall_cell_start = wcell_start_.data();
  f.wall_reach2 = Real(wall_reach() * wall_reach());
  f.fluid = particles::FluidView<Dim>{pos_.data(), vel_.data(), rho_.data(), prho2_.data(),
                                    alpha_.empty() ? nullptr : alpha_.data(), n_};
  f.wall = particles::BoundaryView<Dim>{wpos_.data(), wnrm_.data(), nb_};
  f.dummy = dummy_view();
  f.dummy_cell_start = dcell_start_.empty() ? nullptr : dcell_start_.data();
  f.dummy_p = dp_w_.data();
  f.dummy_rho = drho_w_.data();
  f.out = particles::RatesView<Dim>{drdt_.data(), dvdt_.data(), drho_.data(),
                                    dudt_.empty() ? nullptr : dudt_.data(),
                                    wall_check && (p_.C_lj > 0 || p_.C_ac > 0) ? omega2_.data() : nullptr,
                                    shift ? gradc_.data() : nullptr,
                                    vort && !vort_.empty() ? vort_.data() : nullptr, n_};
  for (int d = 0; d < Dim; ++d) f.gravity[d] = Real(p_.gravity[d]);
  f.mass = Real(mass_);
  f.cs = Real(cs_);
  f.alpha = Real(p_.alpha);
  f.damping = Real(p_.damping);
  f.tensile = physics::ArtificialPressureMonaghan2000{Real(p_.tensile_eps), Real(1) / f.kernel.w(Real(p_.dp))};
  if (shift && gradc_.empty()) gradc_.resize(pos_.size());  // allocated when shifting is first used
  f.shifting = shifting();
  f.shifting.inv_w_dp = f.tensile.inv_w_dp;
  f.inv_C_lj2 = p_.C_lj > 0 ? Real(1.0 / (p_.C_lj * p_.C_lj)) : Real(0);
  f.inv_C_ac2 = p_.C_ac > 0 ? Real(1.0 / (p_.C_ac * p_.C_ac)) : Real(0);
  f.behind = wall_check ? behind_.data() : nullptr;
  run_gather(f);
  if (wall_check)  // behind-wall flags of this state -> ids that ever crossed
    for (Index i = 0; i < n_active_; ++i)
      if (behind_[i]) crossed_ever_[id_[i]] = 1;
  // inactive (out-of-box) particles are frozen: zero rates
  for (Index i = n_active_; i < n_; ++i) {
    for (int d = 0; d < Dim; ++d) drdt_[d * n_ + i] = dvdt_[d * n_ + i] = Real(0);
    drho_[i] = Real(0);
    if (!dudt_.empty()) dudt_[i] = Real(0);
    if (vort && !vort_.empty()) vort_[i] = Real(0);
    behind_[i] = 0;
  }
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::update_stage(int stage, double dt) {
  const integrators::TvdRk3Stage s = integrators::TvdRk3Stage::of(stage);
  const Real h = Real(dt);
  const Index n = n_, na = n_active_;
  Real *pos = pos_.data(), *vel = vel_.data(), *rho = rho_.data();
  const Real *pos0 = pos0_.data(), *vel0 = vel0_.data(), *rho0 = rho0_.data();
  const Real *drdt = drdt_.data(), *dvdt = dvdt_.data(), *drho = drho_.data();
  be::parallel_for(na, [&](std::int64_t i) {
    for (int d = 0; d < Dim; ++d) {
      const std::int64_t k = d * n + i;
      pos[k] = s.update(pos0[k], pos[k], drdt[k], h);
      vel[k] = s.update(vel0[k], vel[k], dvdt[k], h);
    }
    rho[i] = s.update(rho0[i], rho[i], drho[i], h);
  });
}

template <int Dim, class Kernel>
physics::ShiftingLind2012 Solver<Dim, Kernel>::shifting() const {
  return physics::ShiftingLind2012{Real(p_.shifting_A),  Real(p_.shifting_R),          Real(0),
                                   Real(p_.shifting_fs), Real(p_.shifting_isolated), Real(p_.shifting_max * p_.dp)};
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::apply_shift(double dt) {
  // after the last RK stage: grad C and div r are those of that stage's gather
  const physics::ShiftingLind2012 sh = shifting();
  const Real h = Real(p_.h), step = Real(dt);
  const Index n = n_;
  Real* pos = pos_.data();
  const Real *vel = vel_.data(), *gc = gradc_.data();
  be::parallel_for(n_active_, [&](std::int64_t i) {
    const Vec<Dim> g = particles::load<Dim>(gc, n, static_cast<Index>(i));
    const Real speed = sqrt(norm2(particles::load<Dim>(vel, n, static_cast<Index>(i))));
    const Real s = sh.factor(sqrt(norm2(g)), h, speed, step);
    for (int d = 0; d < Dim; ++d) pos[d * n + i] += s * g[d];
  });
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::apply_correction(double dt) {
  // after the RK3 update, with du/dt of the last stage's gather (same particle order)
  const physics::ThermoCorrection tc{p_.correction, Real(p_.correction_coef), Real(p_.correction_v_floor)};
  const Real step = Real(dt);
  const Index n = n_;
  const double m = mass_;
  Real* vel = vel_.data();
  const Real *rho = rho_.data(), *dudt = dudt_.data();
  delta_e_ += be::reduce(
      n_active_, 0.0,
      [&](std::int64_t i) {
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

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::set_probes(std::vector<Real> points, double interval, double S_min, std::vector<int> kinds,
                                     std::vector<double> radius, std::vector<double> wall_spacing,
                                     std::vector<Real> normals) {
  require(points.size() % Dim == 0, "probe points: size is not a multiple of dim");
  require(interval >= 0 && S_min >= 0, "probe interval and S_min must be >= 0");
  const std::size_t k = points.size() / Dim;
  if (kinds.empty()) kinds.assign(k, 0);
  require(kinds.size() == k, "probe kinds: one per probe");
  const bool any_wall = std::any_of(kinds.begin(), kinds.end(), [](int x) { return x == 1; });
  require(std::all_of(kinds.begin(), kinds.end(), [](int x) { return x == 0 || x == 1; }), "probe kind must be 0 or 1");
  require(!any_wall || (radius.size() == k && wall_spacing.size() == k), "wall probes need a radius and a wall spacing each");
  require(normals.empty() || normals.size() == k * Dim, "probe normals: dim components per probe");
  // wall patches: the face of the nearest wall particle, within radius in that face;
  // with dummy walls, the dummies of the layer nearest to the point (they read p_w)
  patch_start_.assign(k + 1, 0);
  patch_wall_.clear();
  patch_nrm_.assign(k * Dim, Real(0));
  patch_area_.assign(k, 0.0);
  const particles::BoundaryView<Dim> wall =
      nd_ > 0 ? dummy_view() : particles::BoundaryView<Dim>{wpos_.data(), wnrm_.data(), nb_};
  for (std::size_t j = 0; j < k; ++j) {
    patch_start_[j] = static_cast<Index>(patch_wall_.size());
    if (kinds[j] != 1) continue;
    require(radius[j] > 0 && wall_spacing[j] > 0, "wall probe radius and wall spacing must be > 0");
    require(wall.n > 0, "a wall probe needs wall particles");
    const Vec<Dim> x = particles::load<Dim>(points.data(), static_cast<Index>(k), static_cast<Index>(j));
    Index nearest = 0;
    Real best = norm2(x - wall.r(0));
    for (Index b = 1; b < wall.n; ++b) {
      const Real d2 = norm2(x - wall.r(b));
      if (d2 < best) best = d2, nearest = b;
    }
    Vec<Dim> n = wall.nrm(nearest);
    if (!normals.empty()) {
      const Vec<Dim> given = particles::load<Dim>(normals.data(), static_cast<Index>(k), static_cast<Index>(j));
      if (norm2(given) > Real(0)) n = given * (Real(1) / std::sqrt(norm2(given)));
    }
    const Vec<Dim> x0 = wall.r(nearest);
    const double R2 = radius[j] * radius[j], tol = 0.25 * (nd_ > 0 ? p_.dp : wall_spacing[j]);
    for (Index b = 0; b < wall.n; ++b) {
      const Vec<Dim> d = wall.r(b) - x;
      const double along = double(dot(wall.r(b) - x0, n));  // off the face's plane
      const double dn = double(dot(d, n));
      if (std::abs(along) > tol || double(dot(wall.nrm(b), n)) < 0.5) continue;
      if (double(norm2(d)) - dn * dn <= R2) patch_wall_.push_back(b);
    }
    const std::size_t np = patch_wall_.size() - static_cast<std::size_t>(patch_start_[j]);
    require(np > 0, "wall probe " + std::to_string(j) + ": no wall particle within its radius on the nearest wall face");
    for (int d = 0; d < Dim; ++d) patch_nrm_[j * Dim + static_cast<std::size_t>(d)] = n[d];
    patch_area_[j] = nd_ > 0 ? double(np) : double(np) * std::pow(wall_spacing[j], Dim - 1);  // dummies: a mean
  }
  patch_start_[k] = static_cast<Index>(patch_wall_.size());
  probe_kind_ = std::move(kinds);
  probe_pts_ = std::move(points);
  n_probe_ = k;
  probe_interval_ = interval;
  probe_S_min_ = S_min;
  // first sample at the first multiple of the interval at or after now
  probe_next_ = interval > 0 ? std::ceil(t_ / interval - 1e-9) * interval : t_;
  probe_samples_.clear();
}

template <int Dim, class Kernel>
std::vector<double> Solver<Dim, Kernel>::probe_now() {
  sort_fluid();  // cell lists of this state (a stable re-sort of sorted data changes nothing)
  return probe_values();
}

template <int Dim, class Kernel>
std::vector<double> Solver<Dim, Kernel>::probe_values() const {
  // the cell lists must be those of the current positions (called right after a sort)
  interactions::PressureProbe<Dim, Kernel> pr;
  pr.kernel = Kernel::make(Real(p_.h));
  pr.eos = physics::TaitEOS::make(Real(p_.rho0), Real(cs_), Real(p_.gamma));
  pr.grid = grid_;
  pr.cell_start = cell_start_.data();
  pr.fluid = particles::FluidView<Dim>{pos_.data(), vel_.data(), rho_.data(), nullptr, nullptr, n_};
  pr.mass = Real(mass_);
  interactions::WallPatchLoad<Dim> wp;
  wp.lj = physics::LennardJones::make(Real(p_.lj_D), Real(p_.lj_r0), p_.lj_p1, p_.lj_p2);
  wp.grid = grid_;
  wp.cell_start = cell_start_.data();
  wp.fluid = pr.fluid;
  wp.wall = particles::BoundaryView<Dim>{wpos_.data(), wnrm_.data(), nb_};
  wp.mass = Real(mass_);
  const interactions::DummyPressure<Dim, Kernel> dw = dummy_pressure_functor(pr.eos);  // dummy walls: a patch reads its mean p_w
  std::vector<double> out(n_probe_);
  const Index k = static_cast<Index>(n_probe_);
  for (Index j = 0; j < k; ++j) {
    if (probe_kind_[static_cast<std::size_t>(j)] == 1) {
      Vec<Dim> n;
      for (int d = 0; d < Dim; ++d) n[d] = patch_nrm_[static_cast<std::size_t>(j) * Dim + static_cast<std::size_t>(d)];
      double F = 0.0;
      for (Index i = patch_start_[static_cast<std::size_t>(j)]; i < patch_start_[static_cast<std::size_t>(j) + 1]; ++i)
        F += nd_ > 0 ? double(dw.pressure(patch_wall_[static_cast<std::size_t>(i)]))
                     : wp(patch_wall_[static_cast<std::size_t>(i)], n);
      out[static_cast<std::size_t>(j)] = F / patch_area_[static_cast<std::size_t>(j)];
      continue;
    }
    double p = 0.0, S = 0.0;
    pr(particles::load<Dim>(probe_pts_.data(), k, j), p, S);
    out[static_cast<std::size_t>(j)] = S >= probe_S_min_ ? p : 0.0;
  }
  return out;
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::sample_probes() {
  if (n_probe_ == 0 || t_ < probe_next_ - 1e-12 * (1.0 + std::abs(t_))) return;
  probe_samples_.push_back(t_);
  for (double p : probe_values()) probe_samples_.push_back(p);  // step_once has just sorted
  probe_next_ = probe_interval_ > 0 ? (std::floor(t_ / probe_interval_ + 1e-9) + 1.0) * probe_interval_ : t_;
}

template <int Dim, class Kernel>
std::vector<double> Solver<Dim, Kernel>::take_probe_samples() {
  std::vector<double> s;
  std::swap(s, probe_samples_);
  return s;
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::keep_pressure(double cs_before) {
  const physics::TaitEOS from = physics::TaitEOS::make(Real(p_.rho0), Real(cs_before), Real(p_.gamma));
  const physics::TaitEOS to = physics::TaitEOS::make(Real(p_.rho0), Real(cs_), Real(p_.gamma));
  Real* rho = rho_.data();
  be::parallel_for(n_active_, [&](std::int64_t i) { rho[i] = to.density_keeping_pressure(rho[i], from); });
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::density_filter() {
  if (p_.density_filter != DensityFilter::sigma_clip || n_active_ < 2) return;
  const Real* rho = rho_.data();
  const double n = n_active_;
  const double mean =
      be::reduce(n_active_, 0.0, [&](std::int64_t i) { return double(rho[i]); }, [](double a, double b) { return a + b; }) /
      n;
  const double var = be::reduce(
                         n_active_, 0.0,
                         [&](std::int64_t i) {
                           const double d = rho[i] - mean;
                           return d * d;
                         },
                         [](double a, double b) { return a + b; }) /
                     n;
  const physics::SigmaClip clip = physics::SigmaClip::make(mean, std::sqrt(var), p_.sigma_k);
  Real* r = rho_.data();
  be::parallel_for(n_active_, [&](std::int64_t i) { r[i] = clip.apply(r[i]); });
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::scan_state() {
  // max |v| over the active particles (they set cs); non-finite values anywhere:
  // a particle whose position went NaN is sorted out of the box, and must still count.
  const Real *pos = pos_.data(), *vel = vel_.data(), *rho = rho_.data();
  const Index n = n_, na = n_active_;
  const Sums s = be::reduce(
      n_, Sums{},
      [&](std::int64_t i) {
        double v2 = 0.0, r2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          v2 += double(vel[d * n + i]) * vel[d * n + i];
          r2 += double(pos[d * n + i]) * pos[d * n + i];
        }
        const bool bad = !std::isfinite(v2) || !std::isfinite(r2) || !std::isfinite(rho[i]) || rho[i] <= Real(0);
        return Sums{(bad || i >= na) ? 0.0 : v2, bad ? 1.0 : 0.0};
      },
      [](Sums a, Sums b) { return Sums{a.a > b.a ? a.a : b.a, a.b + b.b}; });
  max_v_ = std::sqrt(s.a);
  nonfinite_ = static_cast<std::int64_t>(s.b);
  cs_ = integrators::sound_speed(max_v_, p_.cs_factor, p_.cs_min);
}

template <int Dim, class Kernel>
Status Solver<Dim, Kernel>::step_once(double dt_cap) {
  // u^n, sorted; cs from u^n (scan_state at the end of the previous step)
  sort_fluid();
  sample_probes();
  const double delta_e_before = delta_e_;
  std::copy(pos_.begin(), pos_.end(), pos0_.begin());
  std::copy(vel_.begin(), vel_.end(), vel0_.begin());
  std::copy(rho_.begin(), rho_.end(), rho0_.begin());
  double dt = 0.0;
  for (int stage = 0; stage < integrators::kTvdRk3Stages; ++stage) {
    if (stage > 0) sort_fluid();
    compute_stage_fields();
    const bool shift = p_.shifting_A > 0 && stage == integrators::kTvdRk3Stages - 1;
    gather_rates(stage == 0, shift, p_.viscosity == Viscosity::alpha_vor);
    if (stage == 0) {
      const Real* a = dvdt_.data();
      const Index n = n_;
      const double max_a2 = be::reduce(
          n_active_, 0.0,
          [&](std::int64_t i) {
            double s = 0.0;
            for (int d = 0; d < Dim; ++d) s += double(a[d * n + i]) * a[d * n + i];
            return s;
          },
          [](double x, double y) { return x > y ? x : y; });
      double max_s = 0.0;
      if (p_.C_lj > 0 || p_.C_ac > 0) {
        const Real* w2 = omega2_.data();
        max_s = be::reduce(
            n_active_, 0.0, [&](std::int64_t i) { return double(w2[i]); },
            [](double x, double y) { return x > y ? x : y; });
      }
      dt = integrators::time_step(p_.h, cs_, alpha_max_, std::sqrt(max_a2), p_.C_cv, p_.C_f, max_s);
      if (!(dt >= p_.dt_min)) {
        std::ostringstream s;
        s << "time step collapsed to " << dt << " s (floor dt_min = " << p_.dt_min << " s) at t = " << t_
          << " s: max |dv/dt| = " << std::sqrt(max_a2) << " m/s^2, cs = " << cs_ << " m/s";
        diag_.message = s.str();
        return Status::dt_collapse;
      }
      if (dt > dt_cap) dt = dt_cap;
    }
    update_stage(stage, dt);
    if (shift) apply_shift(dt);
  }
  if (p_.correction != CorrectionKind::none) apply_correction(dt);
  density_filter();
  const double cs_before = cs_;
  scan_state();
  if (nonfinite_ == 0 && p_.cs_keep_pressure && cs_ != cs_before) keep_pressure(cs_before);
  if (nonfinite_ > 0) {
    // keep the last good state: u^n is still in the base buffers
    // where: the bad particle of lowest id, at its last good position (u^n, same order)
    Index worst = n_, worst_id = 0;
    for (Index i = 0; i < n_; ++i) {
      bool bad = !std::isfinite(rho_[i]) || rho_[i] <= Real(0);
      for (int d = 0; d < Dim; ++d) bad = bad || !std::isfinite(pos_[d * n_ + i]) || !std::isfinite(vel_[d * n_ + i]);
      if (bad && (worst == n_ || id_[i] < worst_id)) {
        worst = i;
        worst_id = id_[i];
      }
    }
    std::ostringstream s;
    s << nonfinite_ << " fluid particles got a non-finite or non-positive velocity/density in the step from t = "
      << t_ << " s (dt = " << dt << " s, cs = " << cs_ << " m/s); state restored to t = " << t_ << " s";
    if (worst < n_) {
      s << "; first: particle " << worst_id << ", last good position (";
      for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << pos0_[d * n_ + worst];
      s << ") m";
    }
    diag_.message = s.str();
    std::copy(pos0_.begin(), pos0_.end(), pos_.begin());
    std::copy(vel0_.begin(), vel0_.end(), vel_.begin());
    std::copy(rho0_.begin(), rho0_.end(), rho_.begin());
    delta_e_ = delta_e_before;
    scan_state();
    return Status::non_finite;
  }
  t_ += dt;
  dt_ = dt;
  ++steps_;
  return Status::ok;
}

template <int Dim, class Kernel>
Status Solver<Dim, Kernel>::step(std::int64_t n) {
  diag_.status = Status::ok;
  for (std::int64_t k = 0; k < n; ++k) {
    const Status s = step_once(1.0e30);
    if (s != Status::ok) return diag_.status = s;
  }
  return Status::ok;
}

template <int Dim, class Kernel>
Status Solver<Dim, Kernel>::advance(double t_end, std::int64_t max_steps) {
  diag_.status = Status::ok;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    const double left = t_end - t_;
    if (left <= 1e-12 * (1.0 + std::abs(t_end))) break;
    const Status s = step_once(left);
    if (s != Status::ok) return diag_.status = s;
  }
  if (std::abs(t_end - t_) <= 1e-12 * (1.0 + std::abs(t_end))) t_ = t_end;  // land exactly
  return Status::ok;
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::evaluate_rates() {
  sort_fluid();
  compute_stage_fields();
  gather_rates(true, false, true);
}

template <int Dim, class Kernel>
std::int64_t Solver<Dim, Kernel>::count_pairs() {
  sort_fluid();
  const Kernel k = Kernel::make(Real(p_.h));
  const Real supp2 = k.support() * k.support();
  const Real r02 = Real(p_.lj_r0 * p_.lj_r0);
  const neighbors::CellGrid<Dim> g = grid_;
  const Index *cs = cell_start_.data(), *ws = wcell_start_.data();
  const Real* pos = pos_.data();
  const Index n = n_;
  const particles::BoundaryView<Dim> wall{wpos_.data(), wnrm_.data(), nb_};
  return be::reduce(
      n_active_, std::int64_t(0),
      [&](std::int64_t a) {
        const Vec<Dim> ra = particles::load<Dim>(pos, n, static_cast<Index>(a));
        int c[Dim] = {};
        g.coords(ra, c);
        std::int64_t cnt = 0;
        neighbors::for_each_neighbor_run(g, cs, c, [&](Index b0, Index b1) {
          for (Index b = b0; b < b1; ++b)
            if (b != a && norm2(ra - particles::load<Dim>(pos, n, b)) < supp2) ++cnt;
        });
        neighbors::for_each_wall_within(g, ws, wall, ra, c, r02, [&](Index, const Vec<Dim>&, Real) { ++cnt; });
        return cnt;
      },
      [](std::int64_t x, std::int64_t y) { return x + y; });
}

template <int Dim, class Kernel>
std::vector<Real> Solver<Dim, Kernel>::pressure() const {
  const physics::TaitEOS eos = physics::TaitEOS::make(Real(p_.rho0), Real(cs_), Real(p_.gamma));
  std::vector<Real> p(n_);
  for (Index i = 0; i < n_; ++i) p[i] = eos.pressure(rho_[i]);
  return p;
}

template <int Dim, class Kernel>
std::vector<Real> Solver<Dim, Kernel>::wall_normal() const {
  const particles::BoundaryView<Dim> wall{wpos_.data(), wnrm_.data(), nb_};
  std::vector<Real> out(wnrm_.size());
  for (Index i = 0; i < nb_; ++i) particles::store<Dim>(out.data(), nb_, i, wall.nrm(i));
  return out;
}

template <int Dim, class Kernel>
std::size_t Solver<Dim, Kernel>::bytes_allocated() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  return b(pos_) + b(vel_) + b(rho_) + b(pos0_) + b(vel0_) + b(rho0_) + b(drdt_) + b(dvdt_) + b(drho_) +
         b(dudt_) + b(prho2_) + b(omega2_) + b(gradc_) + b(vort_) + b(alpha_) + b(id_) + b(key_) + b(perm_) + b(slot_) + b(cell_start_) + b(behind_) + b(crossed_ever_) + b(patch_wall_) + b(wpos_) + b(wnrm_) + b(wcell_start_) + b(dpos_) + b(dp_w_) + b(drho_w_) + b(dnrm_) + b(dcell_start_);
}

template <int Dim, class Kernel>
void Solver<Dim, Kernel>::refresh_diagnostics() {
  // rates and wall flags of the state being reported (one gather pass). The lagged
  // vorticity is state: it is reported as is, not recomputed, so that looking at a
  // run never changes it.
  sort_fluid();
  compute_stage_fields();
  gather_rates(true);
  const Real *pos = pos_.data(), *vel = vel_.data(), *rho = rho_.data();
  const Index n = n_;
  const double m = mass_;
  double g[3] = {p_.gravity[0], p_.gravity[1], p_.gravity[2]};
  const Sums e = be::reduce(
      n_active_, Sums{},
      [&](std::int64_t i) {
        double v2 = 0.0, gr = 0.0;
        for (int d = 0; d < Dim; ++d) {
          v2 += double(vel[d * n + i]) * vel[d * n + i];
          gr += g[d] * pos[d * n + i];
        }
        return Sums{0.5 * m * v2, -m * gr};
      },
      [](Sums a, Sums b) { return Sums{a.a + b.a, a.b + b.b}; });
  const Sums r = be::reduce(
      n_active_, Sums{}, [&](std::int64_t i) { return Sums{double(rho[i]), double(rho[i]) * rho[i]}; },
      [](Sums a, Sums b) { return Sums{a.a + b.a, a.b + b.b}; });
  diag_.t = t_;
  diag_.dt = dt_;
  diag_.cs = cs_;
  diag_.steps = steps_;
  diag_.e_kin = e.a;
  diag_.e_pot = e.b;
  diag_.max_v = max_v_;
  diag_.n_fluid = n_;
  diag_.n_boundary = nb_;
  diag_.n_out = n_ - n_active_;
  const double na = n_active_ > 0 ? double(n_active_) : 1.0;
  diag_.rho_mean = r.a / na;
  diag_.rho_std = std::sqrt(std::max(0.0, r.b / na - diag_.rho_mean * diag_.rho_mean));
  Index behind = 0, ever = 0;
  for (Index i = 0; i < n_active_; ++i) behind += behind_[i];
  for (Index i = 0; i < n_; ++i) ever += crossed_ever_[i];
  diag_.n_behind_wall = behind;
  diag_.n_crossed_ever = ever;
  diag_.e_injected = delta_e_;
  diag_.vort_mean = diag_.vort_max = 0.0;
  if (!vort_.empty()) {
    const Real* w = vort_.data();
    const Sums v = be::reduce(
        n_active_, Sums{}, [&](std::int64_t i) { return Sums{double(w[i]), double(w[i])}; },
        [](Sums a, Sums b) { return Sums{a.a + b.a, a.b > b.b ? a.b : b.b}; });
    diag_.vort_mean = v.a / na;
    diag_.vort_max = v.b;
  }
  interactions::WallLoads<Dim> wl;
  wl.lj = physics::LennardJones::make(Real(p_.lj_D), Real(p_.lj_r0), p_.lj_p1, p_.lj_p2);
  wl.grid = grid_;
  wl.wall_cell_start = wcell_start_.data();
  wl.fluid = particles::FluidView<Dim>{pos_.data(), vel_.data(), rho_.data(), nullptr, nullptr, n_};
  wl.wall = particles::BoundaryView<Dim>{wpos_.data(), wnrm_.data(), nb_};
  wl.mass = Real(mass_);
  const interactions::WallLoadSums<Dim> loads = be::reduce(
      n_active_, interactions::WallLoadSums<Dim>{}, [&](std::int64_t a) { return wl(static_cast<Index>(a)); },
      [](const interactions::WallLoadSums<Dim>& x, const interactions::WallLoadSums<Dim>& y) { return x + y; });
  for (int k = 0; k < 6; ++k) diag_.wall_load[k] = k < 2 * Dim ? loads.f[k] : 0.0;
  if (nd_ > 0) {
    interactions::DummyWallLoads<Dim, Kernel> dl;
    dl.kernel = Kernel::make(Real(p_.h));
    dl.grid = grid_;
    dl.dummy_cell_start = dcell_start_.data();
    dl.fluid = particles::FluidView<Dim>{pos_.data(), vel_.data(), rho_.data(), prho2_.data(), nullptr, n_};
    dl.dummy = dummy_view();
    dl.dummy_p = dp_w_.data();
    dl.dummy_rho = drho_w_.data();
    dl.mass = Real(mass_);
    const interactions::WallLoadSums<Dim> dload = be::reduce(
        n_active_, interactions::WallLoadSums<Dim>{}, [&](std::int64_t a) { return dl(static_cast<Index>(a)); },
        [](const interactions::WallLoadSums<Dim>& x, const interactions::WallLoadSums<Dim>& y) { return x + y; });
    for (int k = 0; k < 2 * Dim; ++k) diag_.wall_load[k] += dload.f[k];
  }
}

#define RIADA_INSTANTIATE(DIM, KERNEL, NAME) template class Solver<DIM, KERNEL>;
RIADA_FOR_EACH_VARIANT(RIADA_INSTANTIATE)

}  // namespace riada
