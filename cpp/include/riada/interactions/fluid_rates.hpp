// One gather pass per RK stage: for a fluid particle a, sum over its neighbours
// everything the stage needs (SPEC §1):
//   drho_a/dt = sum_b m v_ab . grad_a W_ab  [+ delta-SPH diffusion]
//               (xsph_continuity: v_ab + dv^_a - dv^_b, with XSPH's correction dv^ of the
//               previous gather, so that the density follows the motion dr/dt)
//   dv_a/dt   = - sum_b m (P_a + P_b + Pi_ab) grad_a W_ab + g + sum_walls f_LJ
//               (kernel_correction: P_a B_a + P_b B_b in place of P_a + P_b, B the lagged
//               inverse of the moment matrix L summed here too: physics/kernel_correction.hpp;
//               continuity stays uncorrected, so that rho follows the summation density and
//               the fluid keeps its volume)
//   (with dummy walls, b runs over the dummies within 2h too, in continuity and momentum)
//               [- damping v_a: dynamic relaxation, used only to settle a fluid at rest]
//   dr_a/dt   = v_a + eps sum_b (m / rhobar_ab) v_ba W_ab                (XSPH)
//   du_a/dt   = P_a sum_b m v_ab . grad_a W_ab                           (eq. 17 hook)
//               or, with dudt_heat (U_corr kind "dissipation", docs/theory/ucorr.md), the
//               artificial viscosity's heating 1/2 sum_b m Pi_ab v_ab . grad_a W_ab
//               (+ sum_w m Pi_aw v_a . grad_a W_aw over dummies: the wall takes no share)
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
//  * the CPU vector walk of backend/cpu/gather.hpp (docs/theory/performance.md), which
//    calls the same `pair`, `dummy_pair` and `finish` in another order.
// Walk: how a run of fixed particles is scanned (neighbors/wall_walk.hpp), the backend's.
#pragma once

#include <cstddef>

#include "riada/config.hpp"
#include "riada/interactions/wall_side.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/neighbors/wall_walk.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/alpha_vor.hpp"
#include "riada/physics/density.hpp"
#include "riada/physics/kernel_correction.hpp"
#include "riada/physics/laminar.hpp"
#include "riada/physics/momentum.hpp"
#include "riada/physics/shifting.hpp"
#include "riada/physics/tensile.hpp"
#include "riada/physics/viscosity.hpp"
#include "riada/physics/walls.hpp"
#include "riada/physics/xsph.hpp"

namespace riada::interactions {

// Which optional pair terms are on. `extras` gates the rarely used options
// (artificial pressure, shifting, the viscous heating of U_corr "dissipation", the
// laminar viscosity): all are computed when any is on, and `finish` reads only those
// asked for (an unused laminar term has nu = 0).
// delta-SPH (the riada preset's filter) has a flag of its own. No pair term is under
// a run-time flag: GCC 12 does not vectorize a loop with a condition on a
// loop-invariant flag (docs/theory/performance.md).
struct Features {
  bool alpha;   // per-particle alpha (alpha_vor)
  bool vort;    // vorticity wanted
  bool delta;   // delta-SPH diffusion
  bool extras;  // tensile, shifting or the viscous heating may be on
  bool xcont;   // continuity with the XSPH velocity (xsph_continuity)
  bool kgc = false;  // kernel-gradient correction (kernel_correction)
};

// The same, fixed at compile time (the CPU path instantiates one loop per set).
template <bool Alpha, bool Vort, bool Delta, bool Extras, bool XCont, bool KGC = false>
struct StaticFeatures {
  static constexpr bool alpha = Alpha, vort = Vort, delta = Delta, extras = Extras, xcont = XCont, kgc = KGC;
};

// Everything summed over the neighbours b of a; one pair's share has the same form.
// Vector sums keep 3 components in 2D as well (the third stays 0).
struct PairSums {
  Real cont = Real(0), diff = Real(0), xs_S = Real(0), divr = Real(0), heat = Real(0);
  Real acc[3] = {}, xs[3] = {}, D[3] = {}, gradc[3] = {};
  Real curl[3] = {};
  Real L[6] = {};  // kernel_correction's moment matrix (packed)
  RIADA_HD PairSums& operator+=(const PairSums& o) {
    cont += o.cont, diff += o.diff, xs_S += o.xs_S, divr += o.divr, heat += o.heat;
    for (int d = 0; d < 3; ++d) {
      acc[d] += o.acc[d], xs[d] += o.xs[d], D[d] += o.D[d], gradc[d] += o.gradc[d], curl[d] += o.curl[d];
    }
    for (int k = 0; k < 6; ++k) L[k] += o.L[k];
    return *this;
  }
};

template <int Dim, class Kernel, class Walk = neighbors::DirectWalk>
struct FluidRates {
  static constexpr int dim = Dim;
  using KGC = physics::KernelCorrection<Dim>;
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
  physics::LaminarMorris1997 laminar;  // nu4 = 0: off
  // the velocity each dummy has in the laminar term, 2 v_w - v~ (no-slip; Adami et al.
  // 2012), Dim blocks of dummy.n; set whenever the extras are on with dummies
  const Real* dummy_vel = nullptr;
  bool use_delta;
  // out.dudt holds the viscous heating instead of eq. 17's compression work (an extra)
  bool dudt_heat = false;
  // Wall-crossing check (optional): behind[a] = 1 when the nearest wall particle's
  // normal says a is on the solid side.
  std::uint8_t* behind;

  // The features this functor's settings ask for.
  RIADA_HD Features features() const {
    return Features{fluid.alpha != nullptr, out.vort != nullptr, use_delta,
                    tensile.eps > Real(0) || out.gradc != nullptr || (dudt_heat && out.dudt != nullptr) ||
                        laminar.nu4 > Real(0),
                    fluid.xc != nullptr, fluid.B != nullptr};
  }

  // State of particle a that every one of its pairs reads.
  struct Self {
    Vec<Dim> r, v;
    Real rho, P, alpha;
    Index a;
    Vec<Dim> xc;  // XSPH's lagged correction (zero without xsph_continuity)
    Real B[KGC::ncomp];  // kernel_correction's lagged B_a (the identity without it)
  };
  RIADA_HD Self self(Index a) const {
    Self A{fluid.r(a), fluid.v(a), fluid.rho[a], fluid.prho2[a], fluid.alpha ? fluid.alpha[a] : alpha, a,
           fluid.xc ? particles::load<Dim>(fluid.xc, fluid.n, a) : Vec<Dim>::zero(), {}};
    if (fluid.B)
      for (int k = 0; k < KGC::ncomp; ++k) A.B[k] = fluid.B[static_cast<std::size_t>(k) * fluid.n + a];
    else
      KGC::identity(A.B);
    return A;
  }

  // One pointer per field component, indexed by a plain int: the vector loop then
  // gathers with 32-bit indices (vgatherdps) instead of widening each index.
  struct Cols {
    const Real* r[Dim];
    const Real* v[Dim];
    const Real* xc[Dim];  // null without xsph_continuity
    const Real* B[KGC::ncomp];  // null without kernel_correction
    const Real *rho, *P, *alpha;
  };
  RIADA_HD Cols cols() const {
    Cols C;
    for (int d = 0; d < Dim; ++d) {
      C.r[d] = fluid.pos + static_cast<std::size_t>(d) * fluid.n;
      C.v[d] = fluid.vel + static_cast<std::size_t>(d) * fluid.n;
      C.xc[d] = fluid.xc ? fluid.xc + static_cast<std::size_t>(d) * fluid.n : nullptr;
    }
    for (int k = 0; k < KGC::ncomp; ++k) C.B[k] = fluid.B ? fluid.B + static_cast<std::size_t>(k) * fluid.n : nullptr;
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
    if (feat.extras) R = tensile.term(A.P, P_b, w);  // exactly 0 when off (eps = 0)
    const Real mF = mass * F;
    const Real fp = physics::momentum_pair(mF, A.P, P_b, R, pi);
    const Real xw = xsph.weight(mass, rhobar, w);  // eps m W / rhobar
    const Real cv = mF * vr;  // continuity with the momentum velocities
    if (feat.xcont) {  // ... or with the velocities the particles move with (lagged correction)
      Real vhr = vr;
      for (int d = 0; d < Dim; ++d) vhr += (A.xc[d] - C.xc[d][b]) * rab[d];
      t.cont = mF * vhr;
    } else {
      t.cont = cv;
    }
    t.xs_S = mass / rhobar * w;
    for (int d = 0; d < Dim; ++d) {
      t.acc[d] = fp * rab[d];
      t.xs[d] = -xw * vab[d];  // v_ba = -v_ab
      t.D[d] = mF * rab[d];
    }
    if (feat.kgc) {  // P_a B_a + P_b B_b in the pressure term; continuity stays uncorrected
      Real Bb[KGC::ncomp];
      for (int k = 0; k < KGC::ncomp; ++k) Bb[k] = C.B[k][b];
      const Vec<Dim> Ba_r = KGC::apply(A.B, rab), Bb_r = KGC::apply(Bb, rab);
      const Real fv = physics::momentum_pair(mF, Real(0), Real(0), R, pi);  // Pi (and R) uncorrected
      for (int d = 0; d < Dim; ++d) t.acc[d] = -mF * (A.P * Ba_r[d] + P_b * Bb_r[d]) + fv * rab[d];
      KGC::add_outer(t.L, -(mass / rho_b) * F, rab);
    }
    if (feat.vort) {
      physics::CurlSum<Dim> curl;
      curl.add(mass / rho_b, vab, rab * F);
      for (int d = 0; d < 3; ++d) t.curl[d] = curl.c[d];
    }
    if (feat.delta) t.diff = delta.term<Dim>(A.rho, rho_b, rab, r2 * F, r2, mass / rho_b);
    // The extras are computed whenever one of them is on, and read only where asked
    // for (finish): no condition on a run-time flag inside the vector loop.
    if (feat.extras) {
      t.heat = Real(0.5) * pi * cv;  // a's half of the pair's Pi work (dudt_heat)
      const Real V_b = mass / rho_b;     // shifting (out.gradc)
      const Real sw = shifting.weight(V_b, w) * F;
      for (int d = 0; d < Dim; ++d) t.gradc[d] = sw * rab[d];
      t.divr = -V_b * F * r2;
      const Real kl = laminar.factor(mF, r2, A.rho, rho_b);
      for (int d = 0; d < Dim; ++d) t.acc[d] += kl * vab[d];
    }
    return t;
  }

  // One dummy b within 2h (Adami et al. 2012, interactions/dummy_pressure.hpp): the
  // continuity and momentum pair terms with v_b = 0 (static walls), p_b = p_w,
  // rho_b = rho_w and m_b = m (dummies sit on the fluid lattice). XSPH and vorticity
  // stay fluid-only, as in Adami et al. 2012. delta-SPH takes the dummies in: rho_w
  // continues the fluid's hydrostatic density into the wall, and without them the
  // diffusion of a truncated support drains the density next to a floor (-7 % on a
  // still-water floor, docs/theory/walls.md). Its share of cont, diff, heat, acc and D
  // (returned by value, as `pair`'s: arrays written through pointers in the vector
  // loop would not vectorize).
  template <class Feat>
  RIADA_HD PairSums dummy_pair(const Self& A, Index b, const Feat& feat) const {
    PairSums t;
    Vec<Dim> rab;
    for (int d = 0; d < Dim; ++d) rab[d] = A.r[d] - dummy.pos[static_cast<std::size_t>(d) * dummy.n + b];
    const Real r2 = norm2(rab);
    const Real F = kernel.f(sqrt(r2));
    const Real mF = mass * F;
    const Real rho_b = dummy_rho[b];
    const Real vr = dot(A.v, rab);
    const Real pi = visc.pi_ab(vr, r2, A.alpha, cs, Real(0.5) * (A.rho + rho_b));
    const Real fp = physics::momentum_pair(mF, A.P, physics::p_over_rho2(dummy_p[b], rho_b), Real(0), pi);
    t.cont = feat.xcont ? mF * dot(A.v + A.xc, rab) : mF * vr;  // the static wall has no XSPH motion
    if (feat.delta) t.diff = delta.term<Dim>(A.rho, rho_b, rab, r2 * F, r2, mass / rho_b);
    if (feat.extras) t.heat = pi * mF * vr;  // the whole pair's Pi work: the static wall takes none
    for (int d = 0; d < Dim; ++d) t.acc[d] = fp * rab[d], t.D[d] = mF * rab[d];
    if (feat.kgc) {  // a's B on both sides: the fixed dummy has no B of its own
      const Vec<Dim> Ba_r = KGC::apply(A.B, rab);
      const Real P_w = physics::p_over_rho2(dummy_p[b], rho_b);
      const Real fv = physics::momentum_pair(mF, Real(0), Real(0), Real(0), pi);
      for (int d = 0; d < Dim; ++d) t.acc[d] = -mF * (A.P + P_w) * Ba_r[d] + fv * rab[d];
      KGC::add_outer(t.L, -(mass / rho_b) * F, rab);
    }
    if (feat.extras) {  // laminar viscosity against the dummy's no-slip velocity
      const Real kl = laminar.factor(mF, r2, A.rho, rho_b);
      for (int d = 0; d < Dim; ++d) t.acc[d] += kl * (A.v[d] - dummy_vel[static_cast<std::size_t>(d) * dummy.n + b]);
    }
    return t;
  }

  // Direct walk (device code, and the reference for the CPU vector walk of
  // backend/cpu/gather.hpp). Across a periodic axis the pairs of a's images are a's
  // pairs (neighbors/cell_grid.hpp, for_each_image): the same sums, from the image.
  RIADA_HD void operator()(Index a) const {
    const Self A = self(a);
    const Features feat = features();
    const Real supp2 = kernel.support() * kernel.support();
    int c[Dim] = {};
    grid.coords(A.r, c);
    const Cols C = cols();
    PairSums s;
    auto walk = [&](const Self& As, const int* cs) {
      neighbors::for_each_neighbor_run(grid, cell_start, cs, [&](Index b0, Index b1) {
        for (Index b = b0; b < b1; ++b) {
          if (b == a || norm2(As.r - fluid.r(b)) >= supp2) continue;
          s += pair(As, C, static_cast<int>(b), feat);
        }
      });
      if (dummy.n > 0)
        neighbors::for_each_neighbor_run(grid, dummy_cell_start, cs, [&](Index b0, Index b1) {
          for (Index b = b0; b < b1; ++b) {
            Vec<Dim> rab = As.r - dummy.r(b);
            if (norm2(rab) < supp2) s += dummy_pair(As, b, feat);
          }
        });
    };
    walk(A, c);
    neighbors::for_each_periodic_image(grid, A.r, [&](const Vec<Dim>& q, const int* cq) {
      Self Aq = A;
      Aq.r = q;
      walk(Aq, cq);
    });
    finish(A, c, s);
  }


  // The walls of a's cell (Lennard-Jones, the spring frequency, the behind-wall
  // check) and the outputs of particle a.
  RIADA_HD void finish(const Self& A, const int* c, const PairSums& s) const {
    const Index a = A.a;
    Vec<Dim> acc, xs, D;
    for (int d = 0; d < Dim; ++d) acc[d] = s.acc[d], xs[d] = s.xs[d], D[d] = s.D[d];
    const Real supp2 = kernel.support() * kernel.support();
    Real best = supp2;
    Index nearest = wall.n;
    Vec<Dim> r_an = Vec<Dim>::zero();
    Real wall_k = Real(0);
    // the behind-wall check looks for the nearest wall within 2h; forces need only r0
    const Real reach2 = behind && supp2 > wall_reach2 ? supp2 : wall_reach2;
    neighbors::for_each_wall_within<Walk>(grid, wall_cell_start, wall, A.r, c, reach2,
                                    [&](Index b, const Vec<Dim>& rab, Real r2) {
                                      acc += rab * lj.factor(r2);
                                      wall_k += lj.stiffness(r2);
                                      if (r2 < best) {
                                        best = r2;
                                        nearest = b;
                                        r_an = rab;
                                      }
                                    });
    if (behind) behind[a] = behind_wall<Dim>(r_an, wall, nearest) ? 1 : 0;

    acc += gravity;
    if (damping > Real(0)) acc -= A.v * damping;
    particles::store<Dim>(out.dvdt, out.n, a, acc);
    particles::store<Dim>(out.drdt, out.n, a, A.v + xs * xsph.scale(s.xs_S));
    out.drho[a] = s.cont + s.diff;
    if (out.L)
      for (int k = 0; k < KGC::ncomp; ++k) out.L[static_cast<std::size_t>(k) * out.n + a] = s.L[k];
    if (out.dudt) out.dudt[a] = dudt_heat ? s.heat : A.P * s.cont;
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
