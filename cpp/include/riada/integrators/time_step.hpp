// Sound speed and variable time step (paper eqs. 7-9, SPEC §1):
//   cs    = max(cs_factor * max_a |v_a|, cs_min)          (cs_factor = 10)
//   dt_cv = h / (cs + 0.6 alpha_max cs)
//   dt_f  = min_a sqrt(h / |dv_a/dt|)
//   dt    = min(C_cv dt_cv, C_f dt_f)
// riada adds, where the paper is silent, the limit of the fastest local oscillator:
//   dt_loc = 1 / sqrt(max_a s_a),  s_a = max(k_a / C_lj^2, w_a^2 / C_ac^2)
// with k_a the Lennard-Jones wall stiffness and w_a the particle's acoustic
// self-frequency (interactions/fluid_rates.hpp), and dt = min(C_cv dt_cv, C_f dt_f, dt_loc).
#pragma once

#include "riada/config.hpp"

namespace riada::integrators {

RIADA_HD double sound_speed(double max_v, double cs_factor, double cs_min) {
  const double c = cs_factor * max_v;
  return c > cs_min ? c : cs_min;
}

RIADA_HD double dt_cv(double h, double cs, double alpha_max) { return h / (cs + 0.6 * alpha_max * cs); }

RIADA_HD double dt_f(double h, double max_acc) {
  return max_acc > 0.0 ? sqrt(h / max_acc) : 1.0e30;  // no force: no force limit
}

RIADA_HD double dt_local(double max_s) { return max_s > 0.0 ? 1.0 / sqrt(max_s) : 1.0e30; }

RIADA_HD double time_step(double h, double cs, double alpha_max, double max_acc, double C_cv, double C_f,
                          double max_s = 0.0) {
  const double a = C_cv * dt_cv(h, cs, alpha_max);
  const double b = C_f * dt_f(h, max_acc);
  const double c = dt_local(max_s);
  const double ab = a < b ? a : b;
  return ab < c ? ab : c;
}

}  // namespace riada::integrators
