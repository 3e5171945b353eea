// The fluid particles' buffers and their sort by cell (SPEC §1 "Neighbour search"):
// the current stage u, the base u^n of the step, the rates L(u) and the per-stage
// fields, all SoA (component d of particle i at d*n + i) and kept in cell order.
// Memory lives in the backend's buffers; everything else sees views.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/kernel_correction.hpp"

namespace riada::solver {

// Reorder the blocks of n values of a field by perm, one block at a time through
// `tmp` (n entries). The buffers keep their size: no scratch of the largest field is
// swapped in, which used to leave scalar fields with 3n of capacity.
template <class B, class Buf, class T>
void permute(Buf& field, const Index* perm, Index n, T* tmp) {
  if (field.empty()) return;
  const std::size_t blocks = field.size() / n;
  for (std::size_t d = 0; d < blocks; ++d) {
    T* f = field.data() + d * n;
    B::gather(f, perm, n, tmp);
    B::parallel_for(n, RIADA_LAMBDA(std::int64_t i) { f[i] = tmp[i]; });
  }
}

// net periodic crossings per axis (a reduction's value: a namespace-scope type, as nvcc's
// extended lambdas need)
struct WrapCount {
  std::int64_t c[3];
};

template <int Dim, class B>
struct FluidStore {
  template <class T>
  using Buf = typename B::template Buffer<T>;

  Index n = 0, n_active = 0;  // active: inside the box, sorted first
  Buf<Real> pos, vel, rho, pos0, vel0, rho0;               // stage u and base u^n
  Buf<Real> drdt, dvdt, drho, dudt, prho2, omega2, gradc;  // rates, p/rho^2, dt and shifting terms
  Buf<Real> vort, alpha;  // alpha_vor: vorticity (state, lagged) and this stage's alpha
  Buf<Real> xsc;          // xsph_continuity: XSPH's correction dr/dt - v of the last gather (state, lagged)
  Buf<Real> kgc, kgcL;    // kernel_correction: B of the last gather (state, lagged) and this gather's L
  Buf<Index> id, key, perm, slot, cell_start;
  Buf<std::uint8_t> behind;        // by sorted index, set by the wall-side check
  Buf<std::uint8_t> crossed_ever;  // by particle id

  // host arrays in (SoA blocks); rho may be empty (rho0 everywhere)
  void init(std::vector<Real> p, std::vector<Real> v, std::vector<Real> r, double rho_0, Index ncells) {
    n = static_cast<Index>(p.size() / Dim);
    pos = B::upload(std::move(p));
    vel = B::upload(std::move(v));
    rho = r.empty() ? Buf<Real>(n, static_cast<Real>(rho_0)) : B::upload(std::move(r));
    id.resize(n);
    Index* ids = id.data();
    B::parallel_for(n, RIADA_LAMBDA(std::int64_t i) { ids[i] = static_cast<Index>(i); });
    pos0.resize(pos.size());
    vel0.resize(vel.size());
    rho0.resize(n);
    drdt.resize(pos.size());
    dvdt.resize(vel.size());
    drho.resize(n);
    prho2.resize(n);
    omega2.resize(n);
    key.resize(n);
    perm.resize(n);
    slot.resize(n);
    cell_start.resize(static_cast<std::size_t>(ncells) + 2);
    behind.assign(n, 0);
    crossed_ever.assign(n, 0);
  }

  // position of particle i, read to the host (messages)
  Vec<Dim> host_r(const Buf<Real>& field, Index i) const {
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d) r[d] = B::load(field.data(), static_cast<std::int64_t>(d) * n + i);
    return r;
  }

  // allocated when a model first needs them; vorticity starts at 0 (a fluid at rest)
  void ensure(bool want_dudt, bool want_alpha_vor, bool want_shift, bool want_xsc, bool want_kgc) {
    if (want_dudt && dudt.empty()) dudt.assign(n, Real(0));
    if (want_alpha_vor && vort.empty()) {
      vort.assign(n, Real(0));
      alpha.assign(n, Real(0));
    }
    if (want_shift && gradc.empty()) gradc.resize(pos.size());
    if (want_xsc && xsc.empty()) xsc.assign(pos.size(), Real(0));  // the first gather: continuity with v
    if (want_kgc && kgc.empty()) {  // the first gather: B = I (uncorrected)
      constexpr int nc = physics::KernelCorrection<Dim>::ncomp;
      kgc.assign(static_cast<std::size_t>(nc) * n, Real(0));
      kgcL.resize(static_cast<std::size_t>(nc) * n);
      Real* b = kgc.data();
      B::parallel_for(static_cast<std::int64_t>(Dim) * n, RIADA_LAMBDA(std::int64_t i) { b[i] = Real(1); });
    }
  }

  // Periodic axes (neighbors/cell_grid.hpp): a particle that has left the box across
  // one re-enters a period away; pos and the step's base pos0 move alike, so that the
  // RK3 combinations of the two stay what they were. Returns the net number of crossings
  // per axis (+1: moved one period up), which the energy books need.
  std::array<std::int64_t, 3> wrap(const neighbors::CellGrid<Dim>& grid) {
    std::array<std::int64_t, 3> net = {0, 0, 0};
    if (!grid.periodic) return net;
    const neighbors::CellGrid<Dim> g = grid;
    Real *p = pos.data(), *p0 = pos0.data();
    const Index m = n;
    Index* code = slot.data();  // scratch: dead until the sort
    B::parallel_for(m, RIADA_LAMBDA(std::int64_t i) {
      const Index a = static_cast<Index>(i);
      int moved[Dim];
      const Vec<Dim> w = neighbors::wrap(g, particles::load<Dim>(p, m, a), moved);
      Index k = 0;
      bool any = false;
      for (int d = Dim - 1; d >= 0; --d) k = k * 3 + static_cast<Index>(moved[d] + 1), any = any || moved[d] != 0;
      code[a] = k;
      if (!any) return;
      particles::store<Dim>(p, m, a, w);
      Vec<Dim> b = particles::load<Dim>(p0, m, a);
      for (int d = 0; d < Dim; ++d)
        for (int e = 0; e < Dim; ++e) b[e] += Real(moved[d]) * g.period[d][e];
      particles::store<Dim>(p0, m, a, b);
    });
    using Net = WrapCount;
    const Net t = B::reduce(
        m, Net{{0, 0, 0}},
        RIADA_LAMBDA(std::int64_t i) {
          Net r{{0, 0, 0}};
          Index k = code[i];
          for (int d = 0; d < Dim; ++d, k /= 3) r.c[d] = static_cast<std::int64_t>(k % 3) - 1;
          return r;
        },
        RIADA_LAMBDA(Net x, Net y) { return Net{{x.c[0] + y.c[0], x.c[1] + y.c[1], x.c[2] + y.c[2]}}; });
    for (int d = 0; d < 3; ++d) net[d] = t.c[d];
    return net;
  }

  void sort(const neighbors::CellGrid<Dim>& grid) {
    const neighbors::CellGrid<Dim> g = grid;
    const Real* p = pos.data();
    const Index m = n;
    Index* k = key.data();
    B::parallel_for(m, RIADA_LAMBDA(std::int64_t i) { k[i] = g.key(particles::load<Dim>(p, m, static_cast<Index>(i))); });
    B::counting_sort(key.data(), n, grid.ncells + 1, cell_start.data(), perm.data(), slot.data(), id.data());
    // scratch: drdt (the rates are dead at a sort: consumed by the stage update, or
    // recomputed by the next gather) and slot (dead once the sort is done)
    Real* tmp = drdt.data();
    const Index* pm = perm.data();
    permute<B>(pos, pm, n, tmp);
    permute<B>(vel, pm, n, tmp);
    permute<B>(rho, pm, n, tmp);
    permute<B>(pos0, pm, n, tmp);
    permute<B>(vel0, pm, n, tmp);
    permute<B>(rho0, pm, n, tmp);
    permute<B>(id, pm, n, slot.data());
    permute<B>(vort, pm, n, tmp);
    permute<B>(xsc, pm, n, tmp);
    permute<B>(kgc, pm, n, tmp);  // kgcL is dead at a sort (consumed right after its gather)
    n_active = B::load(cell_start.data(), grid.ncells);  // the out-of-box bin starts here
  }

  void save_base() {
    B::copy(pos.data(), static_cast<std::int64_t>(pos.size()), pos0.data());
    B::copy(vel.data(), static_cast<std::int64_t>(vel.size()), vel0.data());
    B::copy(rho.data(), static_cast<std::int64_t>(rho.size()), rho0.data());
  }
  void restore_base() {
    B::copy(pos0.data(), static_cast<std::int64_t>(pos.size()), pos.data());
    B::copy(vel0.data(), static_cast<std::int64_t>(vel.size()), vel.data());
    B::copy(rho0.data(), static_cast<std::int64_t>(rho.size()), rho.data());
  }

  static Real* or_null(Buf<Real>& b) { return b.empty() ? nullptr : b.data(); }
  static const Real* or_null(const Buf<Real>& b) { return b.empty() ? nullptr : b.data(); }

  // positions, velocities, densities; with_stage: p/rho^2 and alpha of this stage too
  particles::FluidView<Dim> view(bool with_stage = false) const {
    return {pos.data(), vel.data(), rho.data(), with_stage ? prho2.data() : nullptr,
            with_stage ? or_null(alpha) : nullptr, n};
  }

  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    return b(pos) + b(vel) + b(rho) + b(pos0) + b(vel0) + b(rho0) + b(drdt) + b(dvdt) + b(drho) + b(dudt) +
           b(prho2) + b(omega2) + b(gradc) + b(vort) + b(alpha) + b(xsc) + b(kgc) + b(kgcL) + b(id) + b(key) + b(perm) + b(slot) +
           b(cell_start) + b(behind) + b(crossed_ever);
  }
};

}  // namespace riada::solver
