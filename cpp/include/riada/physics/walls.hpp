// Lennard-Jones wall repulsion from boundary particles (paper eq. 6, SPEC §1):
//   f_a = D ((r0/r)^p1 - (r0/r)^p2) r_ab / r^2   for r < r0, else 0  (per unit mass)
// Paper values D = 5 m^2/s^2, p1 = 4, p2 = 2, r0 = dp - 0.1 mm.
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

RIADA_HD Real ipow(Real x, int n) {
  Real r = Real(1);
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

struct LennardJones {
  Real D, r0, r02;
  int p1, p2;

  RIADA_HD static LennardJones make(Real D, Real r0, int p1, int p2) {
    return LennardJones{D, r0, r0 * r0, p1, p2};
  }
  // The factor s with f_a = s * r_ab; zero outside r0 (and at r = 0, which no sane
  // geometry reaches).
  RIADA_HD Real factor(Real r2) const {
    if (r2 >= r02 || r2 <= Real(0)) return Real(0);
    const Real q = r0 / sqrt(r2);
    return D * (ipow(q, p1) - ipow(q, p2)) / r2;
  }
  // Potential per unit mass, Phi(r) = int_r^r0 |f| dr' = D ((q^p1 - 1)/p1 - (q^p2 - 1)/p2),
  // q = r0/r (J/kg, zero at r0, >= 0 inside it for p1 > p2): the energy a particle pressed
  // into the wall holds and gives back when it leaves, the energy budget's wall term (ucorr.md)
  RIADA_HD double potential(Real r2) const {
    if (r2 >= r02 || r2 <= Real(0)) return 0.0;
    const double q = double(r0) / sqrt(double(r2));
    return double(D) * ((pow(q, double(p1)) - 1.0) / p1 - (pow(q, double(p2)) - 1.0) / p2);
  }
  // Radial stiffness k = -d|f|/dr = D ((p1+1) q^p1 - (p2+1) q^p2) / r^2 (1/s^2): a
  // particle held by the wall oscillates at omega = sqrt(k), which bounds an explicit
  // time step (integrators/time_step.hpp, docs/theory/time_step.md).
  RIADA_HD Real stiffness(Real r2) const {
    if (r2 >= r02 || r2 <= Real(0)) return Real(0);
    const Real q = r0 / sqrt(r2);
    return D * (Real(p1 + 1) * ipow(q, p1) - Real(p2 + 1) * ipow(q, p2)) / r2;
  }
};

}  // namespace riada::physics
