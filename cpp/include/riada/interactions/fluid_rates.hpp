// One gather pass per RK stage: for a fluid particle a, sum over its neighbours
// everything the stage needs (SPEC §1):
//   drho_a/dt = sum_b m v_ab . grad_a W_ab  [+ delta-SPH diffusion]
//   dv_a/dt   = - sum_b m (P_a + P_b + Pi_ab) grad_a W_ab + g + sum_walls f_LJ
//   (with dummy walls, b runs over the dummies within 2h too, in continuity and momentum)
//               [- damping v_a: dynamic relaxation, used only to settle a fluid at rest]
//   dr_a/dt   = v_a + eps sum_b (m / rhobar_ab) v_ba W_ab                (XSPH)
//   du_a/dt   = P_a sum_b m v_ab . grad_a W_ab                           (eq. 17 hook)
// and, for the time step (docs/theory/time_step.md), the squared local frequencies
//   wall spring  k_a = sum_walls k_LJ(r)
//   acoustic     w_a^2 = cs^2 |D_a|^2 / rho_a^2,  D_a = sum_b m grad_a W_ab
// (D_a = d(drho_a/dt)/dv_a: zero inside a regular lattice, large at a free surface
// or next to a clumped neighbour), each divided by its coefficient squared;
// and, when shifting is on, the grad C_a it uses (physics/shifting.hpp); and, when
// alpha_vor is on, the vorticity omega_a (physics/alpha_vor.hpp) that sets alpha_a for
// the next stage (the alpha of this stage comes in through fluid.alpha).
// with P = p / rho^2. Writes only particle a (house rule 2).
//
// The pair formula is written once (`pair`). Two traversals use it:
//  * operator()(a): the direct walk, one pair at a time (device code, and the
//    reference the CPU path is tested against);
//  * eval<Feat>(a): the CPU walk (docs/theory/performance.md). The candidates of each
//    cell run are filtered by distance in a vector loop into a short list of hits,
//    and the pair formula is then evaluated over the hits in a `#pragma omp simd`
//    loop: branch-free, gathered loads, lane-wise partial sums. Feat fixes at compile
//    time which optional terms are on, so that the vector loop carries none it does
//    not need.
#pragma once

#include <cstddef>

#include "riada/backend/hit_filter.hpp"
#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/alpha_vor.hpp"
#include "riada/physics/density.hpp"
#include "riada/physics/shifting.hpp"
#include "riada/physics/tensile.hpp"
#include "riada/physics/viscosity.hpp"
#include "riada/physics/walls.hpp"
#include "riada/physics/xsph.hpp"

namespace riada::interactions {

// Which optional pair terms are on. `extras` gates the rarely used options
// (delta-SPH, artificial pressure, shifting), each then checked at run time.
struct Features {
  bool alpha;   // per-particle alpha (alpha_vor)
  bool vort;    // vorticity wanted
  bool extras;  // delta-SPH, tensile or shifting may be on
};

// The same, fixed at compile time (the CPU path instantiates one loop per set).
template <bool Alpha, bool Vort, bool Extras>
struct StaticFeatures {
  static constexpr bool alpha = Alpha, vort = Vort, extras = Extras;
};

// Everything summed over the neighbours b of a; one pair's share has the same form.
// Vector sums keep 3 components in 2D as well (the third stays 0).
struct PairSums {
  Real cont = Real(0), diff = Real(0), xs_S = Real(0), divr = Real(0);
  Real acc[3] = {}, xs[3] = {}, D[3] = {}, gradc[3] = {};
  Real curl[3] = {};
  RIADA_HD PairSums& operator+=(const PairSums& o) {
    cont += o.cont, diff += o.diff, xs_S += o.xs_S, divr += o.divr;
    for (int d = 0; d < 3; ++d) {
      acc[d] += o.acc[d], xs[d] += o.xs[d], D[d] += o.D[d], gradc[d] += o.gradc[d], curl[d] += o.curl[d];
    }
    return *this;
  }
};

template <int Dim, class Kernel>
struct FluidRates {
  Kernel kernel;
  physics::Monaghan1994 visc;
  physics::XSPH xsph;
  physics::DeltaSPHMolteni2009 delta;  // used when use_delta
  physics::LennardJones lj;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;   // fluid cells
  const Index* wall_cell_start;  // walls sorted by cell (neighbors/wall_walk.hpp)
  Real wall_reach2;              // walls within this of a (r0^2, or (2h)^2 for shifting)
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> wall;
  // Dummy walls (Adami et al. 2012, interactions/dummy_pressure.hpp): none when dummy.n = 0.
  // They enter continuity and momentum as fluid particles at rest with p_w, rho_w.
  particles::BoundaryView<Dim> dummy;
  const Index* dummy_cell_start;  // dummies sorted by cell
  const Real* dummy_p;            // p_w of this stage
  const Real* dummy_rho;          // rho_w of this stage
  particles::RatesView<Dim> out;
  Vec<Dim> gravity;
  Real mass, cs, alpha, damping;
  Real inv_C_lj2, inv_C_ac2;  // 1/C^2 of the wall-spring and acoustic limits (0: off)
  physics::ArtificialPressureMonaghan2000 tensile;
  physics::ShiftingLind2012 shifting;  // used when out.gradc
  bool use_delta;
  // Wall-crossing check (optional): behind[a] = 1 when the nearest wall particle's
  // normal says a is on the solid side.
  std::uint8_t* behind;

  // The features this functor's settings ask for.
  RIADA_HD Features features() const {
    return Features{fluid.alpha != nullptr, out.vort != nullptr,
                    use_delta || tensile.eps > Real(0) || out.gradc != nullptr};
  }

  // State of particle a that every one of its pairs reads.
  struct Self {
    Vec<Dim> r, v;
    Real rho, P, alpha;
    Index a;
  };
  RIADA_HD Self self(Index a) const {
    return Self{fluid.r(a), fluid.v(a), fluid.rho[a], fluid.prho2[a], fluid.alpha ? fluid.alpha[a] : alpha, a};
  }

  // One pointer per field component, indexed by a plain int: the vector loop then
  // gathers with 32-bit indices (vgatherdps) instead of widening each index.
  struct Cols {
    const Real* r[Dim];
    const Real* v[Dim];
    const Real *rho, *P, *alpha;
  };
  RIADA_HD Cols cols() const {
    Cols C;
    for (int d = 0; d < Dim; ++d) {
      C.r[d] = fluid.pos + static_cast<std::size_t>(d) * fluid.n;
      C.v[d] = fluid.vel + static_cast<std::size_t>(d) * fluid.n;
    }
    C.rho = fluid.rho, C.P = fluid.prho2, C.alpha = fluid.alpha;
    return C;
  }

  // One pair (a, b) with |r_ab| < 2h: its share of every sum.
  template <class Feat>
  RIADA_HD PairSums pair(const Self& A, const Cols& C, int b, const Feat& feat) const {
    PairSums t;
    Vec<Dim> rab, vab;
    for (int d = 0; d < Dim; ++d) {
      rab[d] = A.r[d] - C.r[d][b];
      vab[d] = A.v[d] - C.v[d][b];
    }
    const Real r2 = norm2(rab);
    const Real r = sqrt(r2);
    const Real F = kernel.f(r);  // grad_a W_ab = F r_ab
    const Real w = kernel.w(r);
    const Real vr = dot(vab, rab);
    const Real rho_b = C.rho[b];
    const Real rhobar = Real(0.5) * (A.rho + rho_b);
    const Real alpha_ab = feat.alpha ? Real(0.5) * (A.alpha + C.alpha[b]) : alpha;
    const Real pi = visc.pi_ab(vr, r2, alpha_ab, cs, rhobar);
    const Real P_b = C.P[b];
    Real R = Real(0);
    if (feat.extras && tensile.eps > Real(0)) R = tensile.term(A.P, P_b, w);
    const Real mF = mass * F;
    const Real fp = -mF * (A.P + P_b + R + pi);
    const Real xw = xsph.weight(mass, rhobar, w);  // eps m W / rhobar
    t.cont = mF * vr;
    t.xs_S = mass / rhobar * w;
    for (int d = 0; d < Dim; ++d) {
      t.acc[d] = fp * rab[d];
      t.xs[d] = -xw * vab[d];  // v_ba = -v_ab
      t.D[d] = mF * rab[d];
    }
    if (feat.vort) {
      physics::CurlSum<Dim> curl;
      curl.add(mass / rho_b, vab, rab * F);
      for (int d = 0; d < 3; ++d) t.curl[d] = curl.c[d];
    }
    if (feat.extras) {
      if (use_delta) t.diff = delta.term<Dim>(A.rho, rho_b, rab, r2 * F, r2, mass / rho_b);
      if (out.gradc) {
        const Real V_b = mass / rho_b;
        const Real sw = shifting.weight(V_b, w) * F;
        for (int d = 0; d < Dim; ++d) t.gradc[d] = sw * rab[d];
        t.divr = -V_b * F * r2;
      }
    }
    return t;
  }

  // One dummy b within 2h (Adami et al. 2012, interactions/dummy_pressure.hpp): the
  // continuity and momentum pair terms with v_b = 0 (static walls), p_b = p_w,
  // rho_b = rho_w and m_b = m (dummies sit on the fluid lattice). XSPH and vorticity
  // stay fluid-only, as in Adami et al. 2012. delta-SPH takes the dummies in: rho_w
  // continues the fluid's hydrostatic density into the wall, and without them the
  // diffusion of a truncated support drains the density next to a floor (-7 % on a
  // still-water floor, docs/theory/walls.md). Adds to cont, diff, acc and D.
  RIADA_HD void dummy_pair(const Self& A, Index b, Real& cont, Real& diff, Real* acc, Real* D) const {
    Vec<Dim> rab;
    for (int d = 0; d < Dim; ++d) rab[d] = A.r[d] - dummy.pos[static_cast<std::size_t>(d) * dummy.n + b];
    const Real r2 = norm2(rab);
    const Real F = kernel.f(sqrt(r2));
    const Real mF = mass * F;
    const Real rho_b = dummy_rho[b];
    const Real vr = dot(A.v, rab);
    const Real pi = visc.pi_ab(vr, r2, A.alpha, cs, Real(0.5) * (A.rho + rho_b));
    const Real fp = -mF * (A.P + dummy_p[b] / (rho_b * rho_b) + pi);
    cont += mF * vr;
    if (use_delta) diff += delta.term<Dim>(A.rho, rho_b, rab, r2 * F, r2, mass / rho_b);
    for (int d = 0; d < Dim; ++d) acc[d] += fp * rab[d], D[d] += mF * rab[d];
  }

  // Direct walk (device code; the reference for eval).
  RIADA_HD void operator()(Index a) const {
    const Self A = self(a);
    const Features feat = features();
    const Real supp2 = kernel.support() * kernel.support();
    int c[Dim] = {};
    grid.coords(A.r, c);
    const Cols C = cols();
    PairSums s;
    neighbors::for_each_neighbor_run(grid, cell_start, c, [&](Index b0, Index b1) {
      for (Index b = b0; b < b1; ++b) {
        if (b == a || norm2(A.r - fluid.r(b)) >= supp2) continue;
        s += pair(A, C, static_cast<int>(b), feat);
      }
    });
    if (dummy.n > 0)
      neighbors::for_each_neighbor_run(grid, dummy_cell_start, c, [&](Index b0, Index b1) {
        for (Index b = b0; b < b1; ++b) {
          Vec<Dim> rab = A.r - dummy.r(b);
          if (norm2(rab) < supp2) dummy_pair(A, b, s.cont, s.diff, s.acc, s.D);
        }
      });
    finish(A, c, s);
  }

#if !defined(__CUDACC__)
  static constexpr int kChunk = 64;   // candidates filtered per vector loop
  static constexpr int kHits = 256;   // hits evaluated per vector loop

  // CPU walk: the same sums as operator(), in another order (lane-wise partial sums).
  template <class Feat>
  void eval(Index a) const {
    const Self A = self(a);
    const Feat feat{};
    const Real supp2 = kernel.support() * kernel.support();
    int c[Dim] = {};
    grid.coords(A.r, c);
    PairSums s;
    Index hit[kHits + 16];  // + 16: the filter stores whole vectors
    int nh = 0;
    const Index n = fluid.n;
    neighbors::for_each_neighbor_run(grid, cell_start, c, [&](Index b0, Index b1) {
      for (Index s0 = b0; s0 < b1; s0 += kChunk) {
        const int len = static_cast<int>(b1 - s0 < Index(kChunk) ? b1 - s0 : Index(kChunk));
        if (nh + len > kHits) {
          add_hits(A, hit, nh, feat, s);
          nh = 0;
        }
        nh = backend::filter_hits<Dim>(fluid.pos, n, s0, len, A.r.c, supp2, a, hit, nh);
      }
    });
    add_hits(A, hit, nh, feat, s);
    if (dummy.n > 0) {  // dummy walls: the same filter over their cells, then a vector loop
      nh = 0;
      neighbors::for_each_neighbor_run(grid, dummy_cell_start, c, [&](Index b0, Index b1) {
        for (Index s0 = b0; s0 < b1; s0 += kChunk) {
          const int len = static_cast<int>(b1 - s0 < Index(kChunk) ? b1 - s0 : Index(kChunk));
          if (nh + len > kHits) {
            add_dummy_hits(A, hit, nh, s);
            nh = 0;
          }
          nh = backend::filter_hits<Dim>(dummy.pos, dummy.n, s0, len, A.r.c, supp2, ~Index(0), hit, nh);
        }
      });
      add_dummy_hits(A, hit, nh, s);
    }
    finish(A, c, s);
  }

  void add_dummy_hits(const Self& A, const Index* hit, int nh, PairSums& s) const {
    Real cont = 0, diff = 0, a0 = 0, a1 = 0, a2 = 0, D0 = 0, D1 = 0, D2 = 0;
    const FluidRates f = *this;  // local copies, as in add_hits
    const Self Al = A;
#pragma omp simd reduction(+ : cont, diff, a0, a1, a2, D0, D1, D2)
    for (int k = 0; k < nh; ++k) {
      Real c = 0, df = 0, acc[3] = {}, D[3] = {};
      f.dummy_pair(Al, hit[k], c, df, acc, D);
      cont += c, diff += df, a0 += acc[0], a1 += acc[1], a2 += acc[2], D0 += D[0], D1 += D[1], D2 += D[2];
    }
    s.cont += cont;
    s.diff += diff;
    s.acc[0] += a0, s.acc[1] += a1, s.acc[2] += a2;
    s.D[0] += D0, s.D[1] += D1, s.D[2] += D2;
  }

  template <class Feat>
  void add_hits(const Self& A, const Index* hit, int nh, const Feat& feat, PairSums& s) const {
    Real cont = 0, diff = 0, xs_S = 0, divr = 0;
    Real a0 = 0, a1 = 0, a2 = 0, x0 = 0, x1 = 0, x2 = 0, D0 = 0, D1 = 0, D2 = 0;
    Real g0 = 0, g1 = 0, g2 = 0, c0 = 0, c1 = 0, c2 = 0;
    // Local copies: the vector loop keeps its lane sums in memory, and reads through
    // `this` or `A` could alias them, which stops GCC from vectorizing at all.
    const FluidRates f = *this;
    const Self Al = A;
    const Cols C = f.cols();
#pragma omp simd reduction(+ : cont, diff, xs_S, divr, a0, a1, a2, x0, x1, x2, D0, D1, D2, g0, g1, g2, c0, c1, c2)
    for (int k = 0; k < nh; ++k) {
      const PairSums t = f.pair(Al, C, static_cast<int>(hit[k]), feat);
      cont += t.cont, diff += t.diff, xs_S += t.xs_S, divr += t.divr;
      a0 += t.acc[0], a1 += t.acc[1], a2 += t.acc[2];
      x0 += t.xs[0], x1 += t.xs[1], x2 += t.xs[2];
      D0 += t.D[0], D1 += t.D[1], D2 += t.D[2];
      g0 += t.gradc[0], g1 += t.gradc[1], g2 += t.gradc[2];
      c0 += t.curl[0], c1 += t.curl[1], c2 += t.curl[2];
    }
    PairSums p;
    p.cont = cont, p.diff = diff, p.xs_S = xs_S, p.divr = divr;
    p.acc[0] = a0, p.acc[1] = a1, p.acc[2] = a2;
    p.xs[0] = x0, p.xs[1] = x1, p.xs[2] = x2;
    p.D[0] = D0, p.D[1] = D1, p.D[2] = D2;
    p.gradc[0] = g0, p.gradc[1] = g1, p.gradc[2] = g2;
    p.curl[0] = c0, p.curl[1] = c1, p.curl[2] = c2;
    s += p;
  }
#endif

  // The walls of a's cell (Lennard-Jones, the spring frequency, the behind-wall
  // check) and the outputs of particle a.
  RIADA_HD void finish(const Self& A, const int* c, const PairSums& s) const {
    const Index a = A.a;
    Vec<Dim> acc, xs, D;
    for (int d = 0; d < Dim; ++d) acc[d] = s.acc[d], xs[d] = s.xs[d], D[d] = s.D[d];
    const Real supp2 = kernel.support() * kernel.support();
    Real best = supp2;
    Index nearest = wall.n;
    Real wall_k = Real(0);
    // the behind-wall check looks for the nearest wall within 2h; forces need only r0
    const Real reach2 = behind && supp2 > wall_reach2 ? supp2 : wall_reach2;
    neighbors::for_each_wall_within(grid, wall_cell_start, wall, A.r, c, reach2,
                                    [&](Index b, const Vec<Dim>& rab, Real r2) {
                                      acc += rab * lj.factor(r2);
                                      wall_k += lj.stiffness(r2);
                                      if (r2 < best) {
                                        best = r2;
                                        nearest = b;
                                      }
                                    });
    if (behind) behind[a] = (nearest < wall.n && dot(A.r - wall.r(nearest), wall.nrm(nearest)) < Real(0)) ? 1 : 0;

    acc += gravity;
    if (damping > Real(0)) acc -= A.v * damping;
    particles::store<Dim>(out.dvdt, out.n, a, acc);
    particles::store<Dim>(out.drdt, out.n, a, A.v + xs * xsph.scale(s.xs_S));
    out.drho[a] = s.cont + s.diff;
    if (out.dudt) out.dudt[a] = A.P * s.cont;
    if (out.vort) out.vort[a] = sqrt(s.curl[0] * s.curl[0] + s.curl[1] * s.curl[1] + s.curl[2] * s.curl[2]);
    if (out.gradc) {
      Vec<Dim> gradc;
      for (int d = 0; d < Dim; ++d) gradc[d] = s.gradc[d];
      const Vec<Dim> wall_n = nearest < wall.n ? wall.nrm(nearest) : Vec<Dim>::zero();  // a wall within 2h
      particles::store<Dim>(out.gradc, out.n, a, shifting.used_gradient(gradc, D, s.divr, wall_n));
    }
    if (out.omega2) {
      const Real w_ac = cs * cs * norm2(D) / (A.rho * A.rho) * inv_C_ac2;
      const Real w_lj = wall_k * inv_C_lj2;
      out.omega2[a] = w_ac > w_lj ? w_ac : w_lj;
    }
  }
};

}  // namespace riada::interactions
