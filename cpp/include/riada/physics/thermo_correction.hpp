// Thermodynamic correction U_corr (paper eqs. 15-18, SPEC §3; docs/theory/ucorr.md):
// the compression work per unit mass du_a/dt = (p_a/rho_a^2) sum_b m v_ab . grad_a W_ab
// (eq. 17) is returned to the flow as kinetic energy, once per full time step after
// the RK3 update, only where du_a/dt > 0, along the particle's own velocity:
//   paper  (eq. 18):  |v_a'| = |v_a| + C_ucorr sqrt(du_a/dt dt / rho_a)   (paper's units)
//   energy (riada):   |v_a'|^2 = |v_a|^2 + 2 C_E du_a/dt dt               (C_E dimensionless:
//                     the fraction of the compression work handed back)
//   dissipation (riada): Delta E = C_D dt sum_a m q_a, q_a the artificial viscosity's heating
//                     1/2 sum_b m Pi_ab v_ab . grad_a W_ab (interactions/fluid_rates.hpp), handed
//                     to the whole flow by scaling every velocity (Solver::apply_correction):
//                     C_D is the fraction of what the viscosity took out that is handed back.
//                     Not per particle: factor() leaves it alone. Bounded (correction.bounded):
//                     Delta E <= E0 - (E_kin + E_pot), E0 the fluid's energy when the first
//                     corrected step began (energy_room).
//   loss (riada):     the fraction C_L of the fluid's numerical loss handed back the same way:
//                     the fall of E_kin + E_pot + E_wall over the step (E_wall: the
//                     Lennard-Jones walls' springs), signed and summed since t = 0 (Clock::e_lost), so a step
//                     that gains energy is paid off by the next losses before anything is
//                     handed back: Delta E = max(0, C_L e_lost - handed - withheld). All the
//                     channels (viscosity, XSPH, walls, integration), not the viscosity alone.
//                     Bounded as the dissipation kind (correction.bounded).
// Nothing happens where |v_a| < v_floor (no direction to add along).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

#define RIADA_CORRECTION_KINDS(X) X(none) X(paper) X(energy) X(dissipation) X(loss)
#define RIADA_CORRECTION_VALUE(name) name,
enum class CorrectionKind : int { RIADA_CORRECTION_KINDS(RIADA_CORRECTION_VALUE) };
#undef RIADA_CORRECTION_VALUE

// paper and energy act on each particle from its du/dt; dissipation and loss scale the whole flow
RIADA_HD constexpr bool per_particle(CorrectionKind k) { return k == CorrectionKind::paper || k == CorrectionKind::energy; }
// the kinds that hand energy to the whole flow, and may be bounded by E0
RIADA_HD constexpr bool whole_flow(CorrectionKind k) { return k == CorrectionKind::dissipation || k == CorrectionKind::loss; }

struct ThermoCorrection {
  CorrectionKind kind;
  Real coef;
  Real v_floor;

  // The factor v_a' = factor * v_a (1 where nothing is added).
  RIADA_HD Real factor(Real speed, Real dudt, Real dt, Real rho) const {
    if (!per_particle(kind) || !(dudt > Real(0)) || !(speed > v_floor))
      return Real(1);
    Real s = speed;
    if (kind == CorrectionKind::paper)
      s = speed + coef * sqrt(dudt * dt / rho);
    else
      s = sqrt(speed * speed + Real(2) * coef * dudt * dt);
    return s / speed;
  }
};

// What the bounded dissipation and loss kinds may still hand back: the fluid in a closed tank with
// resting walls cannot hold more mechanical energy than it started with (E0 = e_bound).
// NaN bound (never set): no room.
RIADA_HD double energy_room(double e_mech, double e_bound) {
  const double room = e_bound - e_mech;
  return room > 0.0 ? room : 0.0;
}

}  // namespace riada::physics
