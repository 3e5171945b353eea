// Part of the solver's definitions (instantiated by cpp/src/solver.cpp, and for the
// device by cpp/src/cuda/solver_cuda.cu): open boundaries (interactions/open_boundary.hpp,
// docs/theory/open_boundaries.md): their set-up, the buffer particles' state each stage,
// and the transfer at the end of a step (buffer -> fluid -> buffer, particles made and
// leaving, the mass and energy books).
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

#include "riada/interactions/open_boundary.hpp"
#include "riada/solver.hpp"
#include "require.hpp"

namespace riada {

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_open_boundaries(std::vector<OpenBoundarySpec> specs, const std::vector<std::uint8_t>& zone) {
  require(specs.size() <= static_cast<std::size_t>(interactions::kMaxOpenBoundaries), "at most 8 open boundaries");
  require(zone.size() == fl_.n, "set_open_boundaries: one zone per fluid particle");
  for (const OpenBoundarySpec& s : specs) {
    double n2 = 0.0;
    for (int d = 0; d < Dim; ++d) n2 += s.normal[d] * s.normal[d];
    require(std::abs(n2 - 1.0) < 1e-6, "an open boundary's normal must be a unit vector");
    require(s.depth > 0, "an open boundary's buffer needs a positive depth");
    require(!s.t.empty() && s.t.size() == s.U.size(), "an open boundary's speed table needs times and speeds, one each");
    for (std::size_t k = 1; k < s.t.size(); ++k) require(s.t[k] > s.t[k - 1], "an open boundary's times must increase");
  }
  for (std::uint8_t z : zone) require(z <= specs.size(), "a zone names an open boundary that is not there");
  ob_ = std::move(specs);
  books_ = OpenBooks{std::vector<double>(ob_.size()), std::vector<double>(ob_.size()), std::vector<double>(ob_.size()),
                     std::vector<double>(ob_.size())};
  fl_.zone = B::upload(std::vector<std::uint8_t>(zone));
  if (fl_.cap > fl_.n) fl_.zone.resize(fl_.cap);  // (a host vector's resize zero-fills; a device's keeps room)
  ++version_;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_open_books(const OpenBooks& b) {
  require(b.mass_in.size() == ob_.size() && b.mass_out.size() == ob_.size() && b.e_in.size() == ob_.size() &&
              b.e_out.size() == ob_.size(),
          "set_open_books: one value per open boundary in each book");
  books_ = b;
  ++version_;
}

template <int Dim, class Kernel, backend::Backend B>
interactions::OpenZones<Dim> Solver<Dim, Kernel, B>::zones_at(double t) const {
  interactions::OpenZones<Dim> z;
  z.count = static_cast<int>(ob_.size());
  for (std::size_t k = 0; k < ob_.size(); ++k) {
    const OpenBoundarySpec& s = ob_[k];
    interactions::OpenZone<Dim>& o = z.z[k];
    for (int d = 0; d < Dim; ++d) {
      o.at[d] = Real(s.at[d]), o.n[d] = Real(s.normal[d]), o.lo[d] = Real(s.lo[d]), o.hi[d] = Real(s.hi[d]);
    }
    o.depth = Real(s.depth);
    o.back = Real(0.5 * p_.dp);
    o.inlet = s.inlet ? 1 : 0;
    o.imposed_velocity = s.imposed_velocity ? 1 : 0;
    o.imposed_density = s.imposed_density ? 1 : 0;
    o.level = Real(s.level);
    // U(t), piecewise linear in the table, held at its ends
    double U = s.U.front();
    if (t >= s.t.back()) {
      U = s.U.back();
    } else if (t > s.t.front()) {
      std::size_t k1 = 1;
      while (s.t[k1] < t) ++k1;
      const double w = (t - s.t[k1 - 1]) / (s.t[k1] - s.t[k1 - 1]);
      U = s.U[k1 - 1] + w * (s.U[k1] - s.U[k1 - 1]);
    }
    o.U = Real(U);
  }
  return z;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::impose_open(double t) {
  const Ctx ctx = context();
  double g2 = 0.0;
  for (int d = 0; d < Dim; ++d) g2 += p_.gravity[d] * p_.gravity[d];
  const interactions::OpenBoundaryState<Dim, Kernel, typename B::Walk> f{
      ctx.kernel, ctx.eos, ctx.grid, ctx.cell_start, ctx.fluid, fl_.vel.data(), fl_.rho.data(), fl_.zone.data(),
      zones_at(t), ctx.mass, Real(std::sqrt(g2))};
  B::parallel_for(fl_.n_active, RIADA_LAMBDA(std::int64_t i) { f(static_cast<Index>(i)); });
}

// What happens to particle i at the end of a step: open_transfer's codes, with the
// boundary concerned (1-based) in the bits above kCodeBits
enum : Index { kStay = 0, kEnter = 1, kBecomeBuffer = 2, kLeave = 3, kBackflow = 4 };
inline constexpr Index kCodeBits = 4;

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::open_transfer() {
  const interactions::OpenZones<Dim> Z = zones_at(clk_.t);
  const Index na = fl_.n_active, st = fl_.cap, n0 = fl_.n;
  const Real *pos = fl_.pos.data(), *vel = fl_.vel.data();
  std::uint8_t* zone = fl_.zone.data();
  Index* code = fl_.key.data();  // scratch until the next sort
  Index* slot = fl_.slot.data();
  std::uint8_t* gone = fl_.leaving_flags();
  // 1. classify by the signed distance s to each plane (s > 0: the domain's side):
  //    a buffer particle that crossed its plane enters (an inlet's; an outlet's flowing
  //    back), one beyond its buffer's far side or box leaves; fluid in a buffer becomes
  //    that outlet's buffer particle, or, flowing back into an inlet's, leaves
  B::parallel_for(n0, RIADA_LAMBDA(std::int64_t i) {
    Index c = kStay, k = zone[i];
    if (i < na) {
      const Vec<Dim> x = particles::load<Dim>(pos, st, static_cast<Index>(i));
      if (k != 0) {
        const interactions::OpenZone<Dim>& o = Z.z[k - 1];
        const Real s = o.s(x);
        if (s >= Real(0)) c = kEnter;
        else if (s < -o.depth * Real(1.001) || !o.in_box(x)) c = kLeave;  // (slack: a particle made on the far plane stays)
      } else {
        for (int j = 0; j < Z.count; ++j) {
          const interactions::OpenZone<Dim>& o = Z.z[j];
          const Real s = o.s(x);
          // fluid on a lattice node of an inlet's plane must not be taken for backflow when
          // it sags by a hair: it flows back once dp/2 behind the plane
          if (s < (o.inlet ? -o.back : Real(0)) && s >= -o.depth * Real(1.001) && o.in_box(x)) {
            c = o.inlet ? kBackflow : kBecomeBuffer, k = static_cast<Index>(j + 1);
            break;
          }
        }
      }
    }
    code[i] = c | (k << kCodeBits);
    if (c == kEnter) zone[i] = 0;
    if (c == kBecomeBuffer) zone[i] = static_cast<std::uint8_t>(k);
    gone[i] = c == kLeave || c == kBackflow ? 1 : 0;
    // an inlet's particle that entered leaves a new one `depth` behind it
    slot[i] = c == kEnter && Z.z[k - 1].inlet ? 1 : 0;
  });
  // 2. the books per boundary: mass and energy m (|v|^2/2 - g.r) across each plane
  const double m = clk_.mass;
  const double g[3] = {p_.gravity[0], p_.gravity[1], p_.gravity[2]};
  for (int k = 0; k < Z.count; ++k) {
    const Index mine = static_cast<Index>(k + 1);
    const solver::Sums in_out[2] = {
        B::reduce(
            n0, solver::Sums{},
            RIADA_LAMBDA(std::int64_t i) {
              const Index c = code[i] & ((Index(1) << kCodeBits) - 1);
              const bool into = c == kEnter;
              if ((code[i] >> kCodeBits) != mine || !into) return solver::Sums{};
              double v2 = 0.0, gr = 0.0;
              for (int d = 0; d < Dim; ++d) v2 += double(vel[d * st + i]) * vel[d * st + i], gr += g[d] * pos[d * st + i];
              return solver::Sums{1.0, m * (0.5 * v2 - gr)};
            },
            RIADA_LAMBDA(solver::Sums a, solver::Sums b) { return solver::Sums{a.a + b.a, a.b + b.b}; }),
        B::reduce(
            n0, solver::Sums{},
            RIADA_LAMBDA(std::int64_t i) {
              const Index c = code[i] & ((Index(1) << kCodeBits) - 1);
              const bool out = c == kBecomeBuffer || c == kBackflow;
              if ((code[i] >> kCodeBits) != mine || !out) return solver::Sums{};
              double v2 = 0.0, gr = 0.0;
              for (int d = 0; d < Dim; ++d) v2 += double(vel[d * st + i]) * vel[d * st + i], gr += g[d] * pos[d * st + i];
              return solver::Sums{1.0, m * (0.5 * v2 - gr)};
            },
            RIADA_LAMBDA(solver::Sums a, solver::Sums b) { return solver::Sums{a.a + b.a, a.b + b.b}; })};
    books_.mass_in[k] += m * in_out[0].a, books_.e_in[k] += in_out[0].b;
    books_.mass_out[k] += m * in_out[1].a, books_.e_out[k] += in_out[1].b;
  }
  // 3. the new buffer particles, at the end of the store
  const Index made = B::exclusive_scan(slot, static_cast<std::int64_t>(n0));
  if (made > 0) {
    require(fl_.next_id + made <= 0xffffffffu, "open boundaries: particle ids would pass 2^32 - 1");
    fl_.make_room(made);  // may lay the buffers out anew: every pointer is taken again
    const Index s2 = fl_.cap;
    Real *p2 = fl_.pos.data(), *v2 = fl_.vel.data(), *r2 = fl_.rho.data();
    Real *p0 = fl_.pos0.data(), *v0 = fl_.vel0.data(), *r0 = fl_.rho0.data();
    std::uint8_t* z2 = fl_.zone.data();
    Index* id2 = fl_.id.data();
    const Index *sl = fl_.slot.data(), *cd = fl_.key.data();
    const std::uint64_t first = fl_.next_id;
    fl_.fresh_states(n0, made);
    B::parallel_for(n0, RIADA_LAMBDA(std::int64_t i) {
      const Index c = cd[i] & ((Index(1) << kCodeBits) - 1), k = cd[i] >> kCodeBits;
      if (c != kEnter || !Z.z[k - 1].inlet) return;
      const interactions::OpenZone<Dim>& o = Z.z[k - 1];
      const Index j = n0 + sl[i];
      const Vec<Dim> y = particles::load<Dim>(p2, s2, static_cast<Index>(i)) - o.n * o.depth;
      const Vec<Dim> v = particles::load<Dim>(v2, s2, static_cast<Index>(i));
      particles::store<Dim>(p2, s2, j, y);
      particles::store<Dim>(p0, s2, j, y);
      particles::store<Dim>(v2, s2, j, v);
      particles::store<Dim>(v0, s2, j, v);
      r2[j] = r2[i];
      r0[j] = r2[i];
      z2[j] = static_cast<std::uint8_t>(k);
      id2[j] = static_cast<Index>(first + sl[i]);
    });
    fl_.n = n0 + made;
    fl_.next_id += made;
  }
  // 4. the leaving particles go: a truncation behind the sort's leaving bin. The store is
  //    then sorted as the next step's first sort would sort it (a stable re-sort of sorted
  //    data changes nothing): that sort is skipped unless the state is touched before it
  wrap_fluid();
  fl_.sort(grid_, true);
  presorted_ = version_;
}

}  // namespace riada
