// The fluid particles' buffers and their sort by cell (SPEC §1 "Neighbour search"):
// the current stage u, the base u^n of the step, the rates L(u) and the per-stage
// fields, all SoA and kept in cell order. The buffers hold `cap` particles (the stride:
// component d of particle i at d*cap + i), of which the first n are particles; a store
// that gains particles grows its capacity by steps, not by one (`reserve`).
// Memory lives in the backend's buffers; everything else sees views.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/kernel_correction.hpp"

namespace riada::solver {

// Reorder the first n values of each block (stride `stride`) of a field by perm, one
// block at a time through `tmp` (n entries). The buffers keep their size: no scratch of
// the largest field is swapped in, which used to leave scalar fields with 3n of capacity.
template <class B, class Buf, class T>
void permute(Buf& field, const Index* perm, Index n, Index stride, T* tmp) {
  if (field.empty()) return;
  const std::size_t blocks = field.size() / stride;
  for (std::size_t d = 0; d < blocks; ++d) {
    T* f = field.data() + d * stride;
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

  Index n = 0, n_active = 0;  // particles, of which the active ones (inside the box) are sorted first
  Index cap = 0;              // capacity: the stride of every field
  Buf<Real> pos, vel, rho, pos0, vel0, rho0;               // stage u and base u^n
  Buf<Real> drdt, dvdt, drho, dudt, prho2, omega2, gradc;  // rates, p/rho^2, dt and shifting terms
  Buf<Real> vort, alpha;  // alpha_vor: vorticity (state, lagged) and this stage's alpha
  Buf<Real> xsc;          // xsph_continuity: XSPH's correction dr/dt - v of the last gather (state, lagged)
  Buf<Real> kgc, kgcL;    // kernel_correction: B of the last gather (state, lagged) and this gather's L
  Buf<Index> id, key, perm, slot, cell_start;
  Buf<std::uint8_t> behind;        // set by the wall-side check
  Buf<std::uint8_t> crossed_ever;  // ever found behind a wall (moves with its particle at each sort)
  // the id the next particle to join gets: ids are unique and never reused, so a run
  // that creates particles holds it in its checkpoints; below 2^32 (Index: 4 bytes a
  // particle; an inlet making 1e5 a second takes 11 simulated hours to reach it)
  std::uint64_t next_id = 0;
  Buf<std::uint8_t> gone;            // 1: leaves the store at the next sort (allocated on first use)
  Buf<std::uint8_t> zone;            // open boundaries: 0 fluid, k + 1 a buffer particle of boundary k (else empty)
  std::uint64_t crossed_removed = 0;  // particles that had crossed a wall and have left since

  // host arrays in (SoA blocks of n, no spare capacity); rho may be empty (rho0 everywhere)
  void init(std::vector<Real> p, std::vector<Real> v, std::vector<Real> r, double rho_0, Index ncells) {
    n = cap = static_cast<Index>(p.size() / Dim);
    next_id = n;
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
    cell_start.resize(static_cast<std::size_t>(ncells) + 3);  // + the out-of-box and the leaving bin, + 1
    behind.assign(n, 0);
    crossed_ever.assign(n, 0);
  }

  // position of particle i, read to the host (messages)
  Vec<Dim> host_r(const Buf<Real>& field, Index i) const {
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d) r[d] = B::load(field.data(), static_cast<std::int64_t>(d) * cap + i);
    return r;
  }

  // allocated when a model first needs them; vorticity starts at 0 (a fluid at rest)
  void ensure(bool want_dudt, bool want_alpha_vor, bool want_shift, bool want_xsc, bool want_kgc) {
    if (want_dudt && dudt.empty()) dudt.assign(cap, Real(0));
    if (want_alpha_vor && vort.empty()) {
      vort.assign(cap, Real(0));
      alpha.assign(cap, Real(0));
    }
    if (want_shift && gradc.empty()) gradc.resize(pos.size());
    if (want_xsc && xsc.empty()) xsc.assign(pos.size(), Real(0));  // the first gather: continuity with v
    if (want_kgc && kgc.empty()) {  // the first gather: B = I (uncorrected)
      constexpr int nc = physics::KernelCorrection<Dim>::ncomp;
      kgc.assign(static_cast<std::size_t>(nc) * cap, Real(0));
      kgcL.resize(static_cast<std::size_t>(nc) * cap);
      Real* b = kgc.data();
      B::parallel_for(static_cast<std::int64_t>(Dim) * cap, RIADA_LAMBDA(std::int64_t i) { b[i] = Real(1); });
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
    const Index m = n, st = cap;
    Index* code = slot.data();  // scratch: dead until the sort
    B::parallel_for(m, RIADA_LAMBDA(std::int64_t i) {
      const Index a = static_cast<Index>(i);
      int moved[Dim];
      const Vec<Dim> w = neighbors::wrap(g, particles::load<Dim>(p, st, a), moved);
      Index k = 0;
      bool any = false;
      for (int d = Dim - 1; d >= 0; --d) k = k * 3 + static_cast<Index>(moved[d] + 1), any = any || moved[d] != 0;
      code[a] = k;
      if (!any) return;
      particles::store<Dim>(p, st, a, w);
      Vec<Dim> b = particles::load<Dim>(p0, st, a);
      for (int d = 0; d < Dim; ++d)
        for (int e = 0; e < Dim; ++e) b[e] += Real(moved[d]) * g.period[d][e];
      particles::store<Dim>(p0, st, a, b);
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

  // By cell; behind the cells the out-of-box bin (key ncells) and, with `leaving`, the
  // particles flagged in `gone` (key ncells + 1), which the store then drops: removal is
  // a truncation.
  void sort(const neighbors::CellGrid<Dim>& grid, bool leaving = false) {
    const neighbors::CellGrid<Dim> g = grid;
    const Real* p = pos.data();
    const Index st = cap;
    Index* k = key.data();
    const std::uint8_t* out = leaving ? gone.data() : nullptr;
    B::parallel_for(n, RIADA_LAMBDA(std::int64_t i) {
      k[i] = out && out[i] ? g.ncells + 1 : g.key(particles::load<Dim>(p, st, static_cast<Index>(i)));
    });
    B::counting_sort(key.data(), n, grid.ncells + 2, cell_start.data(), perm.data(), slot.data(), id.data());
    // scratch: drdt (the rates are dead at a sort: consumed by the stage update, or
    // recomputed by the next gather) and slot (dead once the sort is done)
    Real* tmp = drdt.data();
    const Index* pm = perm.data();
    permute<B>(pos, pm, n, cap, tmp);
    permute<B>(vel, pm, n, cap, tmp);
    permute<B>(rho, pm, n, cap, tmp);
    permute<B>(pos0, pm, n, cap, tmp);
    permute<B>(vel0, pm, n, cap, tmp);
    permute<B>(rho0, pm, n, cap, tmp);
    permute<B>(id, pm, n, cap, slot.data());
    permute<B>(crossed_ever, pm, n, cap, behind.data());  // behind: rewritten by the next wall-side check
    permute<B>(zone, pm, n, cap, behind.data());
    permute<B>(vort, pm, n, cap, tmp);
    permute<B>(xsc, pm, n, cap, tmp);
    permute<B>(kgc, pm, n, cap, tmp);  // kgcL is dead at a sort (consumed right after its gather)
    n_active = B::load(cell_start.data(), grid.ncells);  // the out-of-box bin starts here
    if (leaving) {
      const Index keep = B::load(cell_start.data(), grid.ncells + 1);
      const std::uint8_t* ever = crossed_ever.data();
      crossed_removed += static_cast<std::uint64_t>(B::reduce(
          static_cast<std::int64_t>(n - keep), std::int64_t(0),
          RIADA_LAMBDA(std::int64_t i) { return std::int64_t(ever[keep + i]); },
          RIADA_LAMBDA(std::int64_t x, std::int64_t y) { return x + y; }));
      B::fill(gone.data(), static_cast<std::int64_t>(cap), std::uint8_t(0));
      n = keep;
    }
  }

  // the leaving flags, one per slot (zeros until flagged)
  std::uint8_t* leaving_flags() {
    if (gone.empty()) gone.assign(cap, 0);
    return gone.data();
  }

  // Particles joining at the end (host arrays, SoA blocks of m; rho may be empty: rho0),
  // with the ids next_id, next_id + 1, ...; their lagged model states start as a fresh
  // particle's, their base u^n is themselves. The capacity grows by half again when it
  // runs out, never by one. They find their cells at the next sort.
  void append(const std::vector<Real>& p, const std::vector<Real>& v, const std::vector<Real>& r, double rho_0) {
    const Index m = static_cast<Index>(p.size() / Dim);
    if (m == 0) return;
    make_room(m);
    auto put = [&](Buf<Real>& f, const std::vector<Real>& host, int blocks) {
      for (int d = 0; d < blocks; ++d)
        B::store(host.data() + static_cast<std::size_t>(d) * m, m, f.data() + static_cast<std::size_t>(d) * cap + n);
    };
    put(pos, p, Dim), put(vel, v, Dim), put(pos0, p, Dim), put(vel0, v, Dim);
    if (r.empty()) {
      B::fill(rho.data() + n, m, Real(rho_0)), B::fill(rho0.data() + n, m, Real(rho_0));
    } else {
      put(rho, r, 1), put(rho0, r, 1);
    }
    std::vector<Index> ids(m);
    for (Index i = 0; i < m; ++i) ids[i] = static_cast<Index>(next_id + i);
    B::store(ids.data(), m, id.data() + n);
    fresh_states(n, m);
    n += m;
    next_id += m;
  }

  // room for m more particles (capacity grown by half again when it runs out)
  void make_room(Index m) {
    if (static_cast<std::uint64_t>(n) + m > cap) {
      const std::uint64_t want = std::max<std::uint64_t>(std::uint64_t(n) + m, std::uint64_t(cap) + cap / 2 + 64);
      reserve(static_cast<Index>(std::min<std::uint64_t>(want, 0xffffffffu)));
    }
  }

  // the per-particle states of a particle that has just joined, for slots [from, from + m)
  // (its fields and id are the caller's): never behind a wall, fluid, lagged model states
  // as at a fresh start
  void fresh_states(Index from, Index m) {
    B::fill(crossed_ever.data() + from, m, std::uint8_t(0));
    B::fill(behind.data() + from, m, std::uint8_t(0));
    if (!zone.empty()) B::fill(zone.data() + from, m, std::uint8_t(0));
    if (!dudt.empty()) B::fill(dudt.data() + from, m, Real(0));
    if (!vort.empty()) B::fill(vort.data() + from, m, Real(0));
    for (int d = 0; d < Dim && !xsc.empty(); ++d) B::fill(xsc.data() + static_cast<std::size_t>(d) * cap + from, m, Real(0));
    for (int k = 0; k < physics::KernelCorrection<Dim>::ncomp && !kgc.empty(); ++k)
      B::fill(kgc.data() + static_cast<std::size_t>(k) * cap + from, m, k < Dim ? Real(1) : Real(0));
  }

  // Capacity c (>= n): every buffer laid out again with stride c, its n particles kept
  // (the spare entries are zero). Views taken before are stale after it.
  void reserve(Index c) {
    if (c <= cap) return;
    auto restride = [&](auto& f) {
      if (f.empty()) return;
      using T = typename std::decay_t<decltype(f)>::value_type;
      const std::size_t blocks = f.size() / cap;
      std::decay_t<decltype(f)> g(blocks * c, T(0));
      for (std::size_t d = 0; d < blocks; ++d) B::copy(f.data() + d * cap, static_cast<std::int64_t>(n), g.data() + d * c);
      f = std::move(g);
    };
    restride(pos), restride(vel), restride(rho), restride(pos0), restride(vel0), restride(rho0);
    restride(drdt), restride(dvdt), restride(drho), restride(dudt), restride(prho2), restride(omega2), restride(gradc);
    restride(vort), restride(alpha), restride(xsc), restride(kgc), restride(kgcL);
    restride(id), restride(key), restride(perm), restride(slot), restride(behind), restride(crossed_ever), restride(gone), restride(zone);
    cap = c;
  }

  // the base u^n of the step (the whole buffers: n particles and the spare capacity alike)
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
            with_stage ? or_null(alpha) : nullptr, cap};
  }

  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    return b(pos) + b(vel) + b(rho) + b(pos0) + b(vel0) + b(rho0) + b(drdt) + b(dvdt) + b(drho) + b(dudt) +
           b(prho2) + b(omega2) + b(gradc) + b(vort) + b(alpha) + b(xsc) + b(kgc) + b(kgcL) + b(id) + b(key) + b(perm) + b(slot) +
           b(cell_start) + b(behind) + b(crossed_ever) + b(gone) + b(zone);
  }
};

}  // namespace riada::solver
