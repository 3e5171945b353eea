// The engine's parameters, status and diagnostics: plain data the Python layer fills
// and reads (bindings/module.cpp). SI units throughout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "riada/config.hpp"
#include "riada/physics/thermo_correction.hpp"

namespace riada {

// The named options of the case file, one X(name) each, in the order of their values;
// the C++ enum and its Python binding are both made from the list (RIADA_ENUM).
#define RIADA_DENSITY_FILTERS(X) X(none) X(sigma_clip) X(delta_sph_molteni2009) X(delta_sph_fourtakas2019)
#define RIADA_VISCOSITIES(X) X(constant) X(alpha_vor)
// The wall model (docs/theory/walls.md): Lennard-Jones wall particles (paper eq. 6), or
// dummy particles with the extrapolated pressure of Adami et al. (2012) or the ghost-node
// density of mDBC (English et al. 2022), with the Lennard-Jones particles as a backstop
// (solver/boundary.hpp).
#define RIADA_BOUNDARIES(X) X(lennard_jones) X(dummy_adami2012) X(mdbc_english2022)

#define RIADA_ENUM_VALUE(name) name,
#define RIADA_ENUM(Name, LIST) enum class Name : int { LIST(RIADA_ENUM_VALUE) };
RIADA_ENUM(DensityFilter, RIADA_DENSITY_FILTERS)
RIADA_ENUM(Viscosity, RIADA_VISCOSITIES)
RIADA_ENUM(Boundary, RIADA_BOUNDARIES)
using physics::CorrectionKind;

// The engine's parameters, one X(type, name) each. The name is the case file's physics
// key (a nested key joined by '_': alpha_vor.c_min -> alpha_vor_c_min); its default,
// range and meaning live in the schema alone (python/riada/params.py, `riada schema`),
// and PhysicsParams.to_core copies every field of this list by name
// (tests/case/test_params_reach_engine.py). No defaults here: a SolverParams is all
// zeros until the Python layer fills it.
#define RIADA_PHYSICS_PARAMS(X)                                                                          \
  X(double, dp) X(double, h_factor) X(double, rho0) X(double, gamma) X(double, cs_min) X(double, cs_factor) \
  X(bool, cs_keep_pressure) X(double, alpha) X(Viscosity, viscosity) X(double, nu)                        \
  X(double, alpha_vor_c_min) X(double, alpha_vor_c_max) X(double, alpha_vor_exponent)                    \
  X(double, alpha_vor_alpha_low) X(double, alpha_vor_slope)                                               \
  X(CorrectionKind, correction_kind) X(double, correction_coef) X(double, correction_v_floor)            \
  X(bool, correction_bounded)                                                                            \
  X(double, beta) X(double, eta2_factor) X(double, xsph_eps) X(bool, xsph_bounded) X(bool, xsph_continuity)  \
  X(bool, kernel_correction) X(double, kernel_correction_lo) X(double, kernel_correction_hi)             \
  X(Boundary, boundary) X(double, dummy_p_min)                                                            \
  X(double, lj_D) X(int, lj_p1) X(int, lj_p2) X(double, lj_r0)                                            \
  X(DensityFilter, density_filter) X(double, sigma_k) X(double, delta)                                    \
  X(double, C_cv) X(double, C_f) X(double, C_lj) X(double, C_ac) X(double, dt_min) X(double, cell_factor) \
  X(double, tensile_eps) X(double, shifting_A) X(double, shifting_R) X(double, shifting_fs)               \
  X(double, shifting_isolated) X(double, shifting_max) X(double, damping)

// Set by the run, not by the case's physics table.
#define RIADA_RUN_PARAMS(X) X(bool, compute_dudt) /* keep du/dt of eq. 17 even without a correction (tests) */

struct SolverParams {
#define RIADA_DECLARE_PARAM(T, name) T name{};
  RIADA_PHYSICS_PARAMS(RIADA_DECLARE_PARAM)
  RIADA_RUN_PARAMS(RIADA_DECLARE_PARAM)
#undef RIADA_DECLARE_PARAM
  double gravity[3] = {};    // physics key `gravity`, padded to 3 components
  double domain_lo[3] = {};  // the box particles must stay in (the run's domain)
  double domain_hi[3] = {};
  // periodic axes (docs/theory/periodic.md): bit d set, axis d wraps; the box is one
  // period along it. periodic_shift[d]: what crossing it adds to the other coordinates
  // (its own component is ignored: the period hi - lo)
  int periodic = 0;
  double periodic_shift[3][3] = {};
  double h() const { return h_factor * dp; }  // smoothing length
};

// One open boundary (interactions/open_boundary.hpp, docs/theory/open_boundaries.md), as
// the Python layer fills it: the plane, its buffer, and the laws of velocity and density.
struct OpenBoundarySpec {
  bool inlet = true;
  double at[3] = {}, normal[3] = {};  // a point of the plane; the unit normal into the domain
  double lo[3] = {}, hi[3] = {};      // the box the buffer lies in
  double depth = 0.0;                 // buffer depth behind the plane (m)
  bool imposed_velocity = true;       // else extrapolated
  bool imposed_density = true;        // hydrostatic below `level`; else extrapolated
  double level = 0.0;                 // free-surface height (last axis, m)
  std::vector<double> t, U;           // the normal speed U(t) into the domain (m/s), piecewise linear; one row: constant
};

enum class Status : int { ok = 0, non_finite = 1, dt_collapse = 2 };

struct Diagnostics {
  double t = 0.0, dt = 0.0, cs = 0.0;
  std::int64_t steps = 0;
  double e_kin = 0.0, e_pot = 0.0;
  double e_elastic = 0.0;     // elastic energy the Tait EOS holds at this cs, sum m e(rho) (J; physics/eos.hpp)
  double max_v = 0.0;
  double rho_mean = 0.0, rho_std = 0.0;
  Index n_fluid = 0, n_boundary = 0;
  Index n_out = 0;            // fluid particles outside the domain box (frozen)
  Index n_behind_wall = 0;    // fluid particles on the solid side of a wall now
  Index n_crossed_ever = 0;   // distinct fluid particles ever found behind a wall
  double vort_mean = 0.0, vort_max = 0.0;  // vorticity of the last stage (alpha_vor only), 1/s
  double e_injected = 0.0;    // kinetic energy added by U_corr since t = 0 (J)
  double e_withheld = 0.0;    // U_corr (dissipation, bounded): energy the bound E <= E0 kept back since t = 0 (J)
  double e_viscous = 0.0;     // U_corr (dissipation): heat of the artificial viscosity since t = 0 (J)
  double e_lost = 0.0;        // U_corr (loss): the fluid's numerical loss of E_kin + E_pot + E_wall since t = 0 (J)
  double e_wall = 0.0;        // energy the Lennard-Jones walls hold, sum m Phi(r) (J; interactions/wall_loads.hpp)
  double wall_load[6] = {};   // fluid force on walls facing +x, -x, +y, -y(, +z, -z) (N), interactions/wall_loads.hpp
  Status status = Status::ok;
  std::string message;        // what went wrong, when status != ok
};

}  // namespace riada
