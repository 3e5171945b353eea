// The CPU traversals of the fluid gather pass (docs/theory/performance.md). The pair
// formulas are those of interactions/fluid_rates.hpp (`pair`, `dummy_pair`, `finish`);
// only the order of the walk is the backend's:
//  * the candidates of each cell run are filtered by distance in a vector loop into a
//    short list of hits (cpu/hit_filter.hpp), and the pair formula is then evaluated
//    over the hits in a `#pragma omp simd` loop: branch-free, gathered loads, lane-wise
//    partial sums. Feat fixes at compile time which optional terms are on, so that the
//    vector loop carries none it does not need;
//  * FilteredWalk scans the runs of fixed particles (walls, dummies) the same way.
// Host code only: the shared headers never include this file.
#pragma once

#include <cstdint>

#include "riada/backend/concept.hpp"
#include "riada/backend/cpu/hit_filter.hpp"
#include "riada/config.hpp"
#include "riada/interactions/fluid_rates.hpp"
#include "riada/particles/fields.hpp"

namespace riada::backend::cpu {

// A run [b0, b1) of sorted particles: f(b, r_ab, r2) for each b within reach of r,
// in increasing index (the neighbors::DirectWalk contract, through the vector filter).
struct FilteredWalk {
  template <int Dim, class F>
  static void visit(const Real* pos, Index n, Index b0, Index b1, const Vec<Dim>& r, Real reach2, F&& f) {
    constexpr int kChunk = 64;
    Index hit[kChunk + 16];
    for (Index s0 = b0; s0 < b1; s0 += kChunk) {
      const int len = static_cast<int>(b1 - s0 < Index(kChunk) ? b1 - s0 : Index(kChunk));
      const int nh = filter_hits<Dim>(pos, n, s0, len, r.c, reach2, ~Index(0), hit, 0);
      for (int k = 0; k < nh; ++k) {
        const Index b = hit[k];
        const Vec<Dim> rab = r - particles::load<Dim>(pos, n, b);
        f(b, rab, norm2(rab));
      }
    }
  }
};

constexpr int kChunk = 64;   // candidates filtered per vector loop
constexpr int kHits = 256;   // hits evaluated per vector loop

template <class Feat, class R>
void add_dummy_hits(const R& f0, const typename R::Self& A, const Index* hit, int nh, const Feat& feat,
                    interactions::PairSums& s) {
  Real cont = 0, diff = 0, heat = 0, a0 = 0, a1 = 0, a2 = 0, D0 = 0, D1 = 0, D2 = 0;
  Real L0 = 0, L1 = 0, L2 = 0, L3 = 0, L4 = 0, L5 = 0;
  const R f = f0;  // local copies, as in add_hits
  const typename R::Self Al = A;
#pragma omp simd reduction(+ : cont, diff, heat, a0, a1, a2, D0, D1, D2, L0, L1, L2, L3, L4, L5)
  for (int k = 0; k < nh; ++k) {
    const interactions::PairSums t = f.dummy_pair(Al, hit[k], feat);
    cont += t.cont, a0 += t.acc[0], a1 += t.acc[1], a2 += t.acc[2], D0 += t.D[0], D1 += t.D[1], D2 += t.D[2];
    if (feat.delta) diff += t.diff;
    if (feat.extras) heat += t.heat;
    if (feat.kgc) L0 += t.L[0], L1 += t.L[1], L2 += t.L[2], L3 += t.L[3], L4 += t.L[4], L5 += t.L[5];
  }
  s.L[0] += L0, s.L[1] += L1, s.L[2] += L2, s.L[3] += L3, s.L[4] += L4, s.L[5] += L5;
  s.cont += cont;
  s.diff += diff;
  s.heat += heat;
  s.acc[0] += a0, s.acc[1] += a1, s.acc[2] += a2;
  s.D[0] += D0, s.D[1] += D1, s.D[2] += D2;
}

template <class Feat, class R>
void add_hits(const R& f0, const typename R::Self& A, const Index* hit, int nh, const Feat& feat,
              interactions::PairSums& s) {
  Real cont = 0, diff = 0, xs_S = 0, divr = 0, heat = 0;
  Real a0 = 0, a1 = 0, a2 = 0, x0 = 0, x1 = 0, x2 = 0, D0 = 0, D1 = 0, D2 = 0;
  Real g0 = 0, g1 = 0, g2 = 0, c0 = 0, c1 = 0, c2 = 0;
  Real L0 = 0, L1 = 0, L2 = 0, L3 = 0, L4 = 0, L5 = 0;  // kernel_correction's moment matrix
  // Local copies: the vector loop keeps its lane sums in memory, and reads through
  // `f0` or `A` could alias them, which stops GCC from vectorizing at all.
  const R f = f0;
  const typename R::Self Al = A;
  const typename R::Cols C = f.cols();
#pragma omp simd reduction(+ : cont, diff, xs_S, divr, heat, a0, a1, a2, x0, x1, x2, D0, D1, D2, g0, g1, g2, c0, c1, c2, \
                                L0, L1, L2, L3, L4, L5)
  for (int k = 0; k < nh; ++k) {
    const interactions::PairSums t = f.pair(Al, C, static_cast<int>(hit[k]), feat);
    cont += t.cont, diff += t.diff, xs_S += t.xs_S, divr += t.divr;
    if (feat.extras) heat += t.heat;  // compiled out of the loops without extras
    a0 += t.acc[0], a1 += t.acc[1], a2 += t.acc[2];
    x0 += t.xs[0], x1 += t.xs[1], x2 += t.xs[2];
    D0 += t.D[0], D1 += t.D[1], D2 += t.D[2];
    g0 += t.gradc[0], g1 += t.gradc[1], g2 += t.gradc[2];
    c0 += t.curl[0], c1 += t.curl[1], c2 += t.curl[2];
    if (feat.kgc) L0 += t.L[0], L1 += t.L[1], L2 += t.L[2], L3 += t.L[3], L4 += t.L[4], L5 += t.L[5];
  }
  interactions::PairSums p;
  p.cont = cont, p.diff = diff, p.xs_S = xs_S, p.divr = divr, p.heat = heat;
  p.acc[0] = a0, p.acc[1] = a1, p.acc[2] = a2;
  p.xs[0] = x0, p.xs[1] = x1, p.xs[2] = x2;
  p.D[0] = D0, p.D[1] = D1, p.D[2] = D2;
  p.gradc[0] = g0, p.gradc[1] = g1, p.gradc[2] = g2;
  p.curl[0] = c0, p.curl[1] = c1, p.curl[2] = c2;
  p.L[0] = L0, p.L[1] = L1, p.L[2] = L2, p.L[3] = L3, p.L[4] = L4, p.L[5] = L5;
  s += p;
}

// The vector walk for particle a: the same sums as the direct walk R::operator()(a),
// in another order (lane-wise partial sums).
template <class Feat, class R>
void vector_gather(const R& f, Index a) {
  constexpr int Dim = R::dim;
  const typename R::Self A = f.self(a);
  const Feat feat{};
  const Real supp2 = f.kernel.support() * f.kernel.support();
  int c[Dim] = {};
  f.grid.coords(A.r, c);
  interactions::PairSums s;
  Index hit[kHits + 16];  // + 16: the filter stores whole vectors
  const Index n = f.fluid.n;
  // the pairs seen from As (a itself, or a periodic image of it) in the cells around cs
  auto walk = [&](const typename R::Self& As, const int* cs) {
    int nh = 0;
    neighbors::for_each_neighbor_run(f.grid, f.cell_start, cs, [&](Index b0, Index b1) {
      for (Index s0 = b0; s0 < b1; s0 += kChunk) {
        const int len = static_cast<int>(b1 - s0 < Index(kChunk) ? b1 - s0 : Index(kChunk));
        if (nh + len > kHits) {
          add_hits(f, As, hit, nh, feat, s);
          nh = 0;
        }
        nh = filter_hits<Dim>(f.fluid.pos, n, s0, len, As.r.c, supp2, a, hit, nh);
      }
    });
    add_hits(f, As, hit, nh, feat, s);
    if (f.dummy.n > 0) {  // dummy walls: the same filter over their cells, then a vector loop
      nh = 0;
      neighbors::for_each_neighbor_run(f.grid, f.dummy_cell_start, cs, [&](Index b0, Index b1) {
        for (Index s0 = b0; s0 < b1; s0 += kChunk) {
          const int len = static_cast<int>(b1 - s0 < Index(kChunk) ? b1 - s0 : Index(kChunk));
          if (nh + len > kHits) {
            add_dummy_hits(f, As, hit, nh, feat, s);
            nh = 0;
          }
          nh = filter_hits<Dim>(f.dummy.pos, f.dummy.n, s0, len, As.r.c, supp2, ~Index(0), hit, nh);
        }
      });
      add_dummy_hits(f, As, hit, nh, feat, s);
    }
  };
  walk(A, c);
  neighbors::for_each_periodic_image(f.grid, A.r, [&](const Vec<Dim>& q, const int* cq) {
    typename R::Self Aq = A;
    Aq.r = q;
    walk(Aq, cq);
  });
  f.finish(A, c, s);
}

// The gather pass over particles [0, n) on a host backend: one vector loop per set of
// optional terms, or the direct walk.
template <class Exec, class R>
void run_gather(const R& f, Index n, GatherWalk walk) {
  if (walk == GatherWalk::direct) {  // the reference walk (tests)
    Exec::parallel_for_dynamic(n, [&](std::int64_t a) { f(static_cast<Index>(a)); });
    return;
  }
  const interactions::Features ft = f.features();
  // alpha_vor sets both alpha and vort, and no loop is compiled for one without the other;
  // kernel_correction's loops are compiled for the riada preset's set only (delta-SPH on,
  // no alpha_vor): the rest take the direct walk
  if (ft.alpha != ft.vort || (ft.kgc && (ft.alpha || !ft.delta))) {
    Exec::parallel_for_dynamic(n, [&](std::int64_t a) { f(static_cast<Index>(a)); });
    return;
  }
  auto go = [&]<bool AV, bool D, bool X, bool XC, bool KC>() {
    Exec::parallel_for_dynamic(n, [&](std::int64_t a) {
      vector_gather<interactions::StaticFeatures<AV, AV, D, X, XC, KC>>(f, static_cast<Index>(a));
    });
  };
  if (ft.kgc) {  // 4 more instantiations per solver variant
    auto go_k = [&]<bool X>() {
      ft.xcont ? go.template operator()<false, true, X, true, true>() : go.template operator()<false, true, X, false, true>();
    };
    ft.extras ? go_k.template operator()<true>() : go_k.template operator()<false>();
    return;
  }
  // one loop per set of flags: 16 instantiations per solver variant
  auto go_x = [&]<bool AV, bool D, bool X>() {
    ft.xcont ? go.template operator()<AV, D, X, true, false>() : go.template operator()<AV, D, X, false, false>();
  };
  auto go_e = [&]<bool AV, bool D>() {
    ft.extras ? go_x.template operator()<AV, D, true>() : go_x.template operator()<AV, D, false>();
  };
  auto go_d = [&]<bool AV>() {
    ft.delta ? go_e.template operator()<AV, true>() : go_e.template operator()<AV, false>();
  };
  ft.alpha ? go_d.template operator()<true>() : go_d.template operator()<false>();
}

}  // namespace riada::backend::cpu
