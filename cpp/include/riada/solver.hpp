// Solver: owns the particle buffers and sequences one time step (SPEC §1):
// sort by cell -> P = p/rho^2 -> gather pass -> RK3 stage update, three times;
// then the density filter, U_corr hook, diagnostics. Backend-agnostic sequencing;
// no file I/O, no case parsing (DESIGN.md seams).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "riada/config.hpp"
#include "riada/interactions/dummy_pressure.hpp"
#include "riada/interactions/fluid_rates.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/physics/alpha_vor.hpp"
#include "riada/physics/shifting.hpp"
#include "riada/physics/thermo_correction.hpp"

namespace riada {

enum class DensityFilter : int { none = 0, sigma_clip = 1, delta_sph_molteni2009 = 2, delta_sph_fourtakas2019 = 3 };
enum class Viscosity : int { constant = 0, alpha_vor = 1 };
using physics::CorrectionKind;

// Everything the engine needs, in SI units. The Python layer fills every field.
struct SolverParams {
  double dp = 0.02;
  double h = 0.026;            // smoothing length (k_h * dp)
  double rho0 = 1000.0;
  double gamma = 7.0;
  double cs_min = 10.0;        // lower bound of the sound speed (m/s)
  double cs_factor = 10.0;     // cs = max(cs_factor * max|v|, cs_min)
  bool cs_keep_pressure = false;  // when cs changes, remap densities so that p is continuous
  double alpha = 0.01;         // Monaghan alpha (Viscosity::constant)
  Viscosity viscosity = Viscosity::constant;
  // alpha_vor (SPEC §2, paper eqs. 10-14): omega_min/max = c_min/c_max dp^exponent
  double vor_c_min = 0.02, vor_c_max = 0.03, vor_exponent = -1.7;
  double vor_alpha_low = 0.001, vor_slope = 3.0;
  double beta = 0.0;
  double eta2_factor = 0.01;   // eta^2 = eta2_factor h^2
  double xsph_eps = 0.5;
  bool xsph_bounded = true;    // own-velocity weight kept >= 1 - eps next to clumps (xsph.md); false = paper
  double gravity[3] = {0.0, 0.0, -9.81};
  double lj_D = 5.0;
  double lj_r0 = 0.0199;
  int lj_p1 = 4;
  int lj_p2 = 2;
  DensityFilter density_filter = DensityFilter::sigma_clip;
  double sigma_k = 2.0;        // clip to mean +- sigma_k * std
  double delta = 0.1;          // delta-SPH coefficient
  double C_cv = 1.0;           // paper 1.5 is unstable (docs/theory/time_step.md)
  double C_f = 0.3;
  double C_lj = 1.0;           // wall-spring limit dt <= C_lj / sqrt(k); 0 = off (paper)
  double C_ac = 1.0;           // local acoustic limit dt <= C_ac / w_a; 0 = off (paper)
  double dt_min = 1.0e-7;      // a step below this is a collapse: stop
  double domain_lo[3] = {0.0, 0.0, 0.0};
  double domain_hi[3] = {1.0, 1.0, 1.0};
  double cell_factor = 1.0;    // cell size = cell_factor * 2h (>= 1)
  double tensile_eps = 0.0;    // Monaghan (2000) artificial pressure (0.2 typical); 0 = off (paper)
  // Particle shifting, Lind et al. (2012) / Skillen et al. (2013); A = 0: off (paper)
  double shifting_A = 0.0;
  double shifting_R = 0.2;
  double shifting_fs = 2.75;       // div r below this is a free surface (3D 2.75, 2D 1.5)
  double shifting_isolated = 1.0;  // div r below this is a splash, not shifted (3D 1.0, 2D 0.7)
  double shifting_max = 0.1;       // |dr| <= shifting_max * dp per step
  double damping = 0.0;        // dv/dt -= damping * v (1/s): dynamic relaxation, settling only
  bool compute_dudt = false;   // keep du/dt of eq. 17 even without a correction (testing)
  // Thermodynamic correction U_corr (SPEC §3, paper eq. 18)
  CorrectionKind correction = CorrectionKind::none;
  double correction_coef = 0.0;
  double correction_v_floor = 1.0e-6;  // m/s: no direction to add along below this
  // Dummy walls (Adami et al. 2012; Solver::set_dummy_walls): floor of the wall pressure
  double dummy_p_min = 0.0;
};

enum class Status : int { ok = 0, non_finite = 1, dt_collapse = 2 };

struct Diagnostics {
  double t = 0.0, dt = 0.0, cs = 0.0;
  std::int64_t steps = 0;
  double e_kin = 0.0, e_pot = 0.0;
  double max_v = 0.0;
  double rho_mean = 0.0, rho_std = 0.0;
  Index n_fluid = 0, n_boundary = 0;
  Index n_out = 0;            // fluid particles outside the domain box (frozen)
  Index n_behind_wall = 0;    // fluid particles on the solid side of a wall now
  Index n_crossed_ever = 0;   // distinct fluid particles ever found behind a wall
  double vort_mean = 0.0, vort_max = 0.0;  // vorticity of the last stage (alpha_vor only), 1/s
  double e_injected = 0.0;    // kinetic energy added by U_corr since t = 0 (J)
  double wall_load[6] = {};   // fluid force on walls facing +x, -x, +y, -y(, +z, -z) (N), interactions/wall_loads.hpp
  Status status = Status::ok;
  std::string message;        // what went wrong, when status != ok
};

template <int Dim, class Kernel>
class Solver {
 public:
  // Arrays are SoA blocks (component d of particle i at d*n + i); rho may be empty
  // (rho0 everywhere). Throws std::invalid_argument on bad input.
  Solver(const SolverParams& p, std::vector<Real> fluid_pos, std::vector<Real> fluid_vel,
         std::vector<Real> fluid_rho, std::vector<Real> wall_pos, std::vector<Real> wall_normal);

  Status step(std::int64_t n);                       // n full time steps
  Status advance(double t_end, std::int64_t max_steps);  // up to t_end (lands on it)
  void evaluate_rates();                             // L(u) at the current state (testing)
  std::int64_t count_pairs();                        // fluid-fluid pairs within 2h + wall pairs within r0
  const Diagnostics& diagnostics() { refresh_diagnostics(); return diag_; }

  const SolverParams& params() const { return p_; }
  // Change the runtime physics (viscosity, walls, filters, time-step coefficients,
  // gravity). dp, h, rho0, gamma, the domain and the cells are fixed at construction.
  void set_params(const SolverParams& p);
  // Call after writing fields through the views: re-derives max|v|, cs, diagnostics.
  void sync() { sort_fluid(); scan_state(); refresh_diagnostics(); }
  Index n_fluid() const { return n_; }
  Index n_boundary() const { return nb_; }
  Index n_active() const { return n_active_; }
  Real* pos() { return pos_.data(); }
  Real* vel() { return vel_.data(); }
  Real* rho() { return rho_.data(); }
  Index* id() { return id_.data(); }
  std::uint8_t* crossed_ever() { return crossed_ever_.data(); }  // by particle id (diagnostic state)
  Real* drdt() { return drdt_.data(); }
  Real* dvdt() { return dvdt_.data(); }
  Real* drho() { return drho_.data(); }
  Real* dudt() { return dudt_.empty() ? nullptr : dudt_.data(); }
  Real* vorticity() { return vort_.empty() ? nullptr : vort_.data(); }  // alpha_vor state (lagged one stage)
  double injected_energy() const { return delta_e_; }
  void set_injected_energy(double e) { delta_e_ = e; }
  // Pressure probes at k points (Dim blocks of k), sampled at the start of the first
  // step at or after each multiple of `interval`. kinds[j] = 0 (or kinds empty): the SPH
  // interpolation at the point; a probe with S < S_min reads 0 (interactions/probe.hpp).
  // kinds[j] = 1: a wall patch, the wall particles within radius[j] of the point on the
  // face of the wall particle nearest to it, each standing for wall_spacing[j]^(Dim-1)
  // of wall (interactions/wall_probe.hpp). normals (Dim blocks of k, may be empty): the
  // face's normal into the fluid; a zero one takes the nearest wall particle's (on an
  // edge that is the edge's mean normal). Throws if a patch holds no wall particle.
  void set_probes(std::vector<Real> points, double interval, double S_min, std::vector<int> kinds = {},
                  std::vector<double> radius = {}, std::vector<double> wall_spacing = {},
                  std::vector<Real> normals = {});
  // Dummy wall particles (Adami et al. 2012, interactions/dummy_pressure.hpp): fixed
  // particles filling the solid behind the walls on the fluid lattice (mass m), which
  // enter continuity and momentum with the pressure the fluid extrapolates to them.
  // Dim blocks of positions and of unit normals into the fluid (the wall-load bins).
  // Call before set_probes: wall probes then read the dummies' p_w. Throws if one lies
  // outside the domain box.
  void set_dummy_walls(std::vector<Real> pos, std::vector<Real> normal);
  Index n_dummy() const { return nd_; }
  const Real* dummy_pos() const { return dpos_.data(); }
  const Real* dummy_pressure() const { return dp_w_.data(); }  // p_w of the last stage evaluated
  std::size_t n_probes() const { return n_probe_; }
  std::vector<double> probe_now();            // p at every probe for the current state
  std::vector<double> take_probe_samples();   // rows (t, p_1..p_k) since the last call
  const Real* wall_pos() const { return wpos_.data(); }
  std::vector<Real> wall_normal() const;  // unit normals as the engine uses them (decoded from bytes)
  std::vector<Real> pressure() const;                 // Tait EOS at the current cs
  std::size_t bytes_allocated() const;
  const neighbors::CellGrid<Dim>& grid() const { return grid_; }
  double time() const { return t_; }
  void set_time(double t) { t_ = t; }
  std::int64_t steps() const { return steps_; }
  void set_steps(std::int64_t n) { steps_ = n; }
  // Use the direct pair walk instead of the CPU vector walk (tests compare the two).
  void set_direct_gather(bool on) { direct_gather_ = on; }
  // Gather passes run so far by each walk {direct, vector}: tests check that the walk
  // they asked for is the one that ran (the two may agree bit for bit on some CPUs).
  std::array<std::int64_t, 2> gather_passes() const { return gather_passes_; }

 private:
  void sort_fluid();
  void compute_stage_fields();  // p/rho^2, dummy p_w and, with alpha_vor, alpha from the lagged vorticity
  void gather_rates(bool wall_check, bool shift = false, bool vort = false);
  void run_gather(const interactions::FluidRates<Dim, Kernel>& f) const;
  void apply_correction(double dt);
  void sample_probes();
  std::vector<double> probe_values() const;
  void ensure_buffers();
  physics::AlphaVorLopez2010 alpha_vor() const;
  double wall_reach() const;
  interactions::DummyPressure<Dim, Kernel> dummy_pressure_functor(const physics::TaitEOS& eos) const;
  void apply_shift(double dt);
  physics::ShiftingLind2012 shifting() const;
  void update_stage(int stage, double dt);
  void density_filter();
  void keep_pressure(double cs_before);  // cs changed: densities remapped at constant p
  void scan_state();           // max |v|, non-finite count, cs for the next step
  void refresh_diagnostics();
  Status step_once(double dt_cap);

  SolverParams p_;
  neighbors::CellGrid<Dim> grid_;
  Index n_ = 0, nb_ = 0, n_active_ = 0;
  bool direct_gather_ = false;
  mutable std::array<std::int64_t, 2> gather_passes_ = {0, 0};
  double t_ = 0.0, dt_ = 0.0, cs_ = 0.0, max_v_ = 0.0, mass_ = 0.0;
  std::int64_t steps_ = 0, nonfinite_ = 0;
  Diagnostics diag_;

  // fluid, sorted by cell: current stage u, base u^n, rates L(u)
  std::vector<Real> pos_, vel_, rho_, pos0_, vel0_, rho0_;
  std::vector<Real> drdt_, dvdt_, drho_, dudt_, prho2_, omega2_, gradc_;
  std::vector<Real> vort_, alpha_;  // alpha_vor: vorticity (state, lagged) and this stage's alpha
  double delta_e_ = 0.0;            // U_corr: injected kinetic energy
  double alpha_max_ = 0.0;          // largest alpha of the current stage
  // probes
  std::vector<Real> probe_pts_;
  std::size_t n_probe_ = 0;
  double probe_interval_ = 0.0, probe_next_ = 0.0, probe_S_min_ = 0.0;
  std::vector<double> probe_samples_;
  std::vector<int> probe_kind_;
  std::vector<Index> patch_start_, patch_wall_;  // wall probes: their wall particles (CSR, sorted wall index)
  std::vector<Real> patch_nrm_;                  // wall probes: unit normal into the fluid (Dim per probe)
  std::vector<double> patch_area_;               // wall probes: N_patch s^(Dim-1) (m^2; m in 2D)
  std::vector<Index> id_, key_, perm_, slot_, cell_start_;
  std::vector<std::uint8_t> behind_;        // by sorted index, set at stage 0
  std::vector<std::uint8_t> crossed_ever_;  // by particle id
  // walls, sorted by cell once
  std::vector<Real> wpos_;
  std::vector<std::int8_t> wnrm_;  // particles::quantize_normal, SoA
  std::vector<Index> wcell_start_;  // walls sorted by cell, built once (neighbors/wall_walk.hpp)
  // dummy walls, sorted by cell once; p_w and rho_w per stage
  Index nd_ = 0;
  std::vector<Real> dpos_, dp_w_, drho_w_;
  std::vector<std::int8_t> dnrm_;
  std::vector<Index> dcell_start_;
  particles::BoundaryView<Dim> dummy_view() const { return {dpos_.data(), dnrm_.data(), nd_}; }
};

}  // namespace riada
