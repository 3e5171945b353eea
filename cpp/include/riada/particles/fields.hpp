// Structure-of-arrays views of the particle fields: plain pointers (POD), so a
// view can be copied to a device as is. A vector field of n particles is stored
// as Dim consecutive blocks of n reals: component d of particle i is at d*n + i.
#pragma once

#include <cstdint>

#include "riada/config.hpp"

namespace riada::particles {

template <int Dim>
RIADA_HD Vec<Dim> load(const Real* field, Index n, Index i) {
  Vec<Dim> v;
  for (int d = 0; d < Dim; ++d) v[d] = field[static_cast<std::size_t>(d) * n + i];
  return v;
}

template <int Dim>
RIADA_HD void store(Real* field, Index n, Index i, const Vec<Dim>& v) {
  for (int d = 0; d < Dim; ++d) field[static_cast<std::size_t>(d) * n + i] = v[d];
}

// Read-only state of the fluid at one RK stage, sorted by cell.
template <int Dim>
struct FluidView {
  const Real* pos;
  const Real* vel;
  const Real* rho;
  const Real* prho2;  // p_a / rho_a^2, precomputed once per stage
  const Real* alpha;  // per-particle alpha (alpha_vor hook); nullptr: constant alpha
  Index n;            // stride of the vector fields (number of fluid particles)
  RIADA_HD Vec<Dim> r(Index i) const { return load<Dim>(pos, n, i); }
  RIADA_HD Vec<Dim> v(Index i) const { return load<Dim>(vel, n, i); }
};

// Fixed wall particles, sorted by cell once at start-up. normal points into the fluid.
template <int Dim>
struct BoundaryView {
  const Real* pos;
  const Real* normal;
  Index n;
  RIADA_HD Vec<Dim> r(Index i) const { return load<Dim>(pos, n, i); }
  RIADA_HD Vec<Dim> nrm(Index i) const { return load<Dim>(normal, n, i); }
};

// Time derivatives written by the gather pass, one writer per particle.
template <int Dim>
struct RatesView {
  Real* drdt;   // XSPH-corrected velocity
  Real* dvdt;   // acceleration
  Real* drho;   // density rate
  Real* dudt;   // compression work per unit mass (U_corr hook); nullptr: not wanted
  Real* omega2; // squared local frequency over its coefficient (1/s^2), bounds dt; nullptr: not wanted
  Real* gradc;  // shifting: the grad C the shift uses (Dim blocks); nullptr: not wanted
  Real* vort;   // alpha_vor: vorticity magnitude (1/s); nullptr: not wanted
  Index n;
};

}  // namespace riada::particles
