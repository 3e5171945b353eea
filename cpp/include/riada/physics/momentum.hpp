// The pressure (and viscous) factor of the momentum pair term (SPEC §1, paper eq. 4):
//   dv_a/dt += -sum_b m_b (P_a + P_b + R_ab + Pi_ab) grad_a W_ab,   P = p / rho^2,
// with grad_a W_ab = F(r) r_ab: the factor of r_ab is -mF (P_a + P_b + R + Pi), mF = m_b F.
// Written once for the three places that need it: fluid pairs, dummy-wall pairs
// (interactions/fluid_rates.hpp) and the dummy-wall loads (interactions/wall_loads.hpp).
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

// p / rho^2, the P every pair term reads
RIADA_HD Real p_over_rho2(Real p, Real rho) { return p / (rho * rho); }

// R: Monaghan's artificial pressure (physics/tensile.hpp, 0 when off); pi: Pi_ab
RIADA_HD Real momentum_pair(Real mF, Real P_a, Real P_b, Real R, Real pi) { return -mF * (P_a + P_b + R + pi); }

}  // namespace riada::physics
