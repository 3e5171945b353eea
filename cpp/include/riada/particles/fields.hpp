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
  // XSPH's correction dv^ = dr/dt - v of the previous gather (Dim blocks), which
  // continuity adds to v (xsph_continuity); nullptr: continuity with v
  const Real* xc = nullptr;
  // kernel_correction: the lagged correction matrix B of each particle (packed symmetric,
  // physics/kernel_correction.hpp, ncomp blocks); nullptr: uncorrected pressure term
  const Real* B = nullptr;
  RIADA_HD Vec<Dim> r(Index i) const { return load<Dim>(pos, n, i); }
  RIADA_HD Vec<Dim> v(Index i) const { return load<Dim>(vel, n, i); }
};

// Wall normals are stored as signed bytes, 127 * n (SoA blocks like the reals): 3 bytes
// instead of 12 per wall particle, and there are 2-4 wall particles per fluid particle.
// Axis-aligned normals are exact; others are off by at most about 0.5 degrees, which
// only the behind-wall side test, the wall-load bins and the shifting's wall direction
// see (none is sensitive to it).
inline constexpr Real kNormalScale = Real(127);

RIADA_HD std::int8_t quantize_normal(Real c) {
  const Real q = c * kNormalScale;
  return static_cast<std::int8_t>(q >= 0 ? (q > kNormalScale ? kNormalScale : q + Real(0.5))
                                         : (q < -kNormalScale ? -kNormalScale : q - Real(0.5)));
}

// Fixed wall particles, sorted by cell once at start-up. normal points into the fluid.
template <int Dim>
struct BoundaryView {
  const Real* pos;
  const std::int8_t* normal;  // quantize_normal of each component
  Index n;
  RIADA_HD Vec<Dim> r(Index i) const { return load<Dim>(pos, n, i); }
  RIADA_HD Vec<Dim> nrm(Index i) const {
    Vec<Dim> v;
    for (int d = 0; d < Dim; ++d) v[d] = Real(normal[static_cast<std::size_t>(d) * n + i]);
    const Real l2 = norm2(v);
    return l2 > Real(0) ? v * (Real(1) / std::sqrt(l2)) : v;  // unit again (a quantized one is within 1 %)
  }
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
  Real* L = nullptr;  // kernel_correction: the moment matrix L_a of this gather (packed); nullptr: not wanted
};

}  // namespace riada::particles
