// The engine's parameters, status and diagnostics: plain data the Python layer fills
// and reads (bindings/module.cpp). SI units throughout.
#pragma once

#include <cstdint>
#include <string>

#include "riada/config.hpp"
#include "riada/physics/thermo_correction.hpp"

namespace riada {

enum class DensityFilter : int { none = 0, sigma_clip = 1, delta_sph_molteni2009 = 2, delta_sph_fourtakas2019 = 3 };
enum class Viscosity : int { constant = 0, alpha_vor = 1 };
// The wall model (docs/theory/walls.md): Lennard-Jones wall particles (paper eq. 6), or
// dummy particles with the extrapolated pressure of Adami et al. (2012) and the
// Lennard-Jones particles as a backstop (solver/boundary.hpp).
enum class Boundary : int { lennard_jones = 0, dummy_adami2012 = 1 };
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
  Boundary boundary = Boundary::lennard_jones;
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

}  // namespace riada
