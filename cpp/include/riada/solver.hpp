// Solver: one time step of WCSPH (SPEC §1) over a backend (backend/concept.hpp):
// sort by cell -> P = p/rho^2 -> gather pass -> RK3 stage update, three times;
// then the density filter, U_corr, the time step and diagnostics. This class only
// sequences; its parts each have one job (solver/):
//   fluid_store.hpp  particle buffers and the sort by cell
//   boundary.hpp     the fixed particles of the wall model
//   context.hpp      the functors of one state, filled in one place
//   probes.hpp       pressure probes and wall patches
//   diagnostics.hpp  what a run reports about a state
// No file I/O, no case parsing (DESIGN.md seams).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "riada/backend/concept.hpp"
#include "riada/backend/openmp.hpp"
#include "riada/config.hpp"
#include "riada/interactions/fluid_rates.hpp"
#include "riada/interactions/open_boundary.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/physics/alpha_vor.hpp"
#include "riada/physics/shifting.hpp"
#include "riada/solver/boundary.hpp"
#include "riada/solver/context.hpp"
#include "riada/solver/diagnostics.hpp"
#include "riada/solver/fluid_store.hpp"
#include "riada/solver/params.hpp"
#include "riada/solver/probes.hpp"

namespace riada {

template <int Dim, class Kernel, backend::Backend B = backend::OpenMP>
class Solver {
 public:
  using Backend = B;
  template <class T>
  using Buf = typename B::template Buffer<T>;

  // Host arrays, SoA blocks (component d of particle i at d*n + i); rho may be empty
  // (rho0 everywhere). Throws std::invalid_argument on bad input.
  Solver(const SolverParams& p, std::vector<Real> fluid_pos, std::vector<Real> fluid_vel,
         std::vector<Real> fluid_rho, std::vector<Real> wall_pos, std::vector<Real> wall_normal);

  Status step(std::int64_t n);                           // n full time steps
  Status advance(double t_end, std::int64_t max_steps);  // up to t_end (lands on it)
  void evaluate_rates();                                 // L(u) at the current state (testing)
  std::int64_t count_pairs();                            // fluid-fluid pairs within 2h + wall pairs within r0
  const Diagnostics& diagnostics();                      // of the current state (cached until it changes)

  const SolverParams& params() const { return p_; }
  // Change the runtime physics (viscosity, walls, filters, time-step coefficients,
  // gravity). dp, h, rho0, gamma, the domain and the cells are fixed at construction.
  void set_params(const SolverParams& p);
  // Call after writing fields through the views: re-derives max|v|, cs, diagnostics.
  void sync();
  Index n_fluid() const { return fl_.n; }
  Index capacity() const { return fl_.cap; }  // the stride of the fluid fields (>= n_fluid)
  // the id the next particle to join gets (ids are unique, never reused; in checkpoints)
  std::uint64_t next_id() const { return fl_.next_id; }
  void set_next_id(std::uint64_t k) { fl_.next_id = k, ++version_; }
  // particles that had crossed a wall and have left the store since t = 0 (in checkpoints)
  std::uint64_t crossed_removed() const { return fl_.crossed_removed; }
  void set_crossed_removed(std::uint64_t k) { fl_.crossed_removed = k, ++version_; }
  // Particles join (host SoA blocks; rho may be empty: rho0), with new ids; sorted in.
  void add_particles(const std::vector<Real>& pos, const std::vector<Real>& vel, const std::vector<Real>& rho);
  // The particles of the current (sorted) order flagged in `gone` (one byte each) leave
  // the store; returns how many are left.
  Index remove_particles(const std::vector<std::uint8_t>& gone);
  // The particle set replaced by another (a checkpoint's): ids, positions, velocities
  // (SoA blocks of the new count) and densities; lagged model states start fresh, and
  // the fields set_field writes come after it.
  void reset_particles(const std::vector<Index>& id, const std::vector<Real>& pos, const std::vector<Real>& vel,
                       const std::vector<Real>& rho);
  // Open boundaries (interactions/open_boundary.hpp): the boundaries, and each particle's
  // zone in the current (sorted) order (0 fluid, k + 1 a buffer particle of boundary k).
  void set_open_boundaries(std::vector<OpenBoundarySpec> specs, const std::vector<std::uint8_t>& zone);
  std::size_t n_open_boundaries() const { return ob_.size(); }
  std::uint8_t* zone() { return ++version_, fl_.zone.empty() ? nullptr : fl_.zone.data(); }
  // per boundary, since t = 0: fluid mass in through it and out through it (kg), and the
  // energy m (|v|^2/2 - g.r) those particles carried (J); in checkpoints
  struct OpenBooks {
    std::vector<double> mass_in, mass_out, e_in, e_out;
  };
  const OpenBooks& open_books() const { return books_; }
  void set_open_books(const OpenBooks& b);
  // Capacity for at least c particles (views taken before are stale).
  void reserve(Index c) { fl_.reserve(c), ++version_; }
  Index n_boundary() const { return bd_.nb; }
  Index n_active() const { return fl_.n_active; }
  // writable views of the state: handing one out counts as a change (diagnostics re-measured)
  Real* pos() { return ++version_, fl_.pos.data(); }
  Real* vel() { return ++version_, fl_.vel.data(); }
  Real* rho() { return ++version_, fl_.rho.data(); }
  Index* id() { return fl_.id.data(); }
  std::uint8_t* crossed_ever() { return ++version_, fl_.crossed_ever.data(); }  // by particle id (diagnostic state)
  Real* drdt() { return fl_.drdt.data(); }
  Real* dvdt() { return fl_.dvdt.data(); }
  Real* drho() { return fl_.drho.data(); }
  Real* dudt() { return fl_.or_null(fl_.dudt); }
  Real* vorticity() { return ++version_, fl_.or_null(fl_.vort); }  // alpha_vor state (lagged one stage)
  Real* xsph_correction() { return ++version_, fl_.or_null(fl_.xsc); }  // xsph_continuity state (lagged one stage)
  Real* kernel_correction() { return ++version_, fl_.or_null(fl_.kgc); }  // kernel_correction's B (lagged one stage)
  double injected_energy() const { return clk_.delta_e; }
  void set_injected_energy(double e) { clk_.delta_e = e, ++version_; }
  // U_corr dissipation, bounded (ucorr.md): E0, the cap on E_kin + E_pot (NaN: taken from the
  // state when the next step begins), and the energy the cap has kept back; both in checkpoints
  double energy_bound() const { return clk_.e_bound; }
  void set_energy_bound(double e) { clk_.e_bound = e, ++version_; }
  double withheld_energy() const { return clk_.e_withheld; }
  void set_withheld_energy(double e) { clk_.e_withheld = e, ++version_; }
  double viscous_heat() const { return clk_.e_viscous; }  // dissipation kind: the viscosity's heat since t = 0 (J)
  void set_viscous_heat(double e) { clk_.e_viscous = e, ++version_; }
  double numerical_loss() const { return clk_.e_lost; }  // loss kind: the fluid's numerical loss since t = 0 (J)
  void set_numerical_loss(double e) { clk_.e_lost = e, ++version_; }
  double periodic_energy() const { return clk_.e_periodic; }  // periodic axes: E_pot the wraps moved (J)
  void set_periodic_energy(double e) { clk_.e_periodic = e, ++version_; }
  // Pressure probes (solver/probes.hpp): k points (Dim blocks of k); kinds[j] = 0 (or
  // kinds empty): the SPH interpolation, 1: a wall patch of radius[j] whose particles
  // each stand for wall_spacing[j]^(Dim-1) of wall; normals (Dim blocks of k, may be
  // empty): the face's normal into the fluid, a zero one takes the nearest wall
  // particle's. Throws if a patch holds no wall particle.
  void set_probes(std::vector<Real> points, double interval, double S_min, std::vector<int> kinds = {},
                  std::vector<double> radius = {}, std::vector<double> wall_spacing = {},
                  std::vector<Real> normals = {});
  // The dummy particles of Boundary::dummy_adami2012 (solver/boundary.hpp): Dim blocks
  // of positions and of unit normals into the fluid (the wall-load bins). Call before
  // set_probes: wall probes then read the dummies' p_w. Throws if one lies outside the
  // domain box, or if the wall model has no dummies.
  // dummy wall particles (SoA); with mDBC also their ghost nodes (SoA, same order)
  void set_dummy_walls(std::vector<Real> pos, std::vector<Real> normal, std::vector<Real> ghost = {});
  Boundary boundary() const { return p_.boundary; }
  Index n_dummy() const { return bd_.nd; }
  const Real* dummy_pos() const { return bd_.dpos.data(); }
  const Real* dummy_pressure() const { return bd_.dp_w.data(); }  // p_w of the last stage evaluated
  std::size_t n_probes() const { return probes_.size(); }
  std::vector<double> probe_now();            // p at every probe for the current state
  std::vector<double> take_probe_samples() { return probes_.take(); }  // rows (t, p_1..p_k) since the last call
  const Real* wall_pos() const { return bd_.wpos.data(); }
  std::vector<Real> wall_normal() const { return bd_.wall_normal(); }
  std::vector<Real> pressure() const;  // Tait EOS at the current cs
  // positions, velocities (Dim blocks of n) and densities in ascending particle id, and
  // the ids, on the host (whatever memory the backend keeps them in)
  struct HostState {
    std::vector<Real> pos, vel, rho;
    std::vector<Index> id;
  };
  HostState host_state() const;
  std::size_t bytes_allocated() const { return fl_.bytes() + bd_.bytes() + probes_.bytes(); }
  const neighbors::CellGrid<Dim>& grid() const { return grid_; }
  double time() const { return clk_.t; }
  void set_time(double t) { clk_.t = t, ++version_; }
  std::int64_t steps() const { return clk_.steps; }
  void set_steps(std::int64_t n) { clk_.steps = n, ++version_; }
  // Use the direct pair walk instead of the CPU vector walk (tests compare the two).
  void set_direct_gather(bool on) { walk_ = on ? backend::GatherWalk::direct : backend::GatherWalk::vector; }
  // Gather passes run so far by each walk {direct, vector}: tests check that the walk
  // they asked for is the one that ran (the two may agree bit for bit on some CPUs).
  std::array<std::int64_t, 2> gather_passes() const { return gather_passes_; }

 // The pieces of a step. Not for callers, but public: nvcc does not allow a device
  // lambda (RIADA_LAMBDA) inside a private or protected member function.
  using Ctx = solver::Context<Dim, Kernel, typename B::Walk>;
  Ctx context() { return Ctx::make(p_, grid_, fl_, bd_, clk_.cs, clk_.mass); }
  bool dummy_walls() const { return p_.boundary != Boundary::lennard_jones; }  // a model with dummies
  void wrap_fluid() {  // periodic axes: back into the box, the potential energy across the seam booked
    const std::array<std::int64_t, 3> net = fl_.wrap(grid_);
    for (int d = 0; d < Dim; ++d)
      if (net[d] != 0) {
        double gp = 0.0;
        for (int e = 0; e < Dim; ++e) gp += p_.gravity[e] * double(grid_.period[d][e]);
        clk_.e_periodic += clk_.mass * double(net[d]) * gp;
      }
  }
  void sort_fluid() {
    wrap_fluid();
    fl_.sort(grid_);
  }
  void compute_stage_fields();  // p/rho^2, dummy p_w and, with alpha_vor, alpha from the lagged vorticity
  void gather_rates(bool wall_check, bool shift = false, bool vort = false);
  void apply_correction(double dt, double e_start);  // e_start: the loss kind's energy at the step's start
  void hand_to_flow(double dE, solver::Sums e);     // dissipation, loss: every velocity scaled
  solver::Sums mechanical_energy();  // {E_kin, E_pot} of the fluid now (J)
  double wall_energy();              // E_wall: what the Lennard-Jones walls hold now (J)
  void ensure_buffers();
  physics::AlphaVorLopez2010 alpha_vor() const;
  double wall_reach() const;
  void apply_shift(double dt);
  physics::ShiftingLind2012 shifting() const;
  void update_stage(int stage, double dt);
  double stable_dt(double dt_cap);  // SPEC eqs. 7-9 from the stage-0 rates; 0 on a collapse
  void density_filter();
  void keep_pressure(double cs_before);  // cs changed: densities remapped at constant p
  void scan_state();                     // max |v|, non-finite count, cs for the next step
  Status restore_last_good(double dt, const solver::Clock& before);
  Status step_once(double dt_cap);
  interactions::OpenZones<Dim> zones_at(double t) const;  // the open boundaries at time t
  void impose_open(double t);   // velocity and density of the buffer particles at time t
  void open_transfer();         // buffer -> fluid -> buffer, new and leaving particles, books

 private:
  SolverParams p_;
  neighbors::CellGrid<Dim> grid_;
  solver::FluidStore<Dim, B> fl_;
  solver::BoundaryStore<Dim, B> bd_;
  solver::Probes<Dim, B> probes_;
  solver::Clock clk_;
  std::int64_t nonfinite_ = 0;
  double alpha_max_ = 0.0;  // largest alpha of the current stage
  backend::GatherWalk walk_ = backend::GatherWalk::vector;
  std::array<std::int64_t, 2> gather_passes_ = {0, 0};
  Diagnostics diag_;
  std::vector<OpenBoundarySpec> ob_;
  OpenBooks books_;
  std::uint64_t version_ = 1, diag_version_ = 0;  // the state's version, and that of diag_
  std::uint64_t presorted_ = 0;  // the version open_transfer left sorted (the next step need not sort it again)
};

}  // namespace riada
