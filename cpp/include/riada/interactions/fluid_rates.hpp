// One gather pass per RK stage: for a fluid particle a, sum over its neighbours
// everything the stage needs (SPEC §1):
//   drho_a/dt = sum_b m v_ab . grad_a W_ab  [+ delta-SPH diffusion]
//   dv_a/dt   = - sum_b m (P_a + P_b + Pi_ab) grad_a W_ab + g + sum_walls f_LJ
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
#pragma once

#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/alpha_vor.hpp"
#include "riada/physics/density.hpp"
#include "riada/physics/shifting.hpp"
#include "riada/physics/tensile.hpp"
#include "riada/physics/viscosity.hpp"
#include "riada/physics/walls.hpp"
#include "riada/physics/xsph.hpp"

namespace riada::interactions {

template <int Dim, class Kernel>
struct FluidRates {
  Kernel kernel;
  physics::Monaghan1994 visc;
  physics::XSPH xsph;
  physics::DeltaSPHMolteni2009 delta;  // used when use_delta
  physics::LennardJones lj;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;   // fluid cells
  const Index* wall_start;   // per fluid cell: its wall list (neighbors/wall_lists.hpp)
  const Index* wall_list;
  particles::FluidView<Dim> fluid;
  particles::BoundaryView<Dim> wall;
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

  RIADA_HD void operator()(Index a) const {
    const Vec<Dim> ra = fluid.r(a);
    const Vec<Dim> va = fluid.v(a);
    const Real rho_a = fluid.rho[a];
    const Real P_a = fluid.prho2[a];
    const Real alpha_a = fluid.alpha ? fluid.alpha[a] : alpha;
    const Real supp2 = kernel.support() * kernel.support();

    int c[Dim] = {};
    grid.coords(ra, c);

    Real cont = Real(0), diff = Real(0);
    Vec<Dim> acc = Vec<Dim>::zero();
    Vec<Dim> xs = Vec<Dim>::zero();
    Real xs_S = Real(0);  // sum_b (m/rhobar) W_ab, for the XSPH bound
    Vec<Dim> D = Vec<Dim>::zero();
    Vec<Dim> gradc = Vec<Dim>::zero();
    Real divr = Real(0);
    const bool want_shift = out.gradc != nullptr;
    const bool want_vort = out.vort != nullptr;
    physics::CurlSum<Dim> curl;

    neighbors::for_each_neighbor_run(grid, cell_start, c, [&](Index b0, Index b1) {
      for (Index b = b0; b < b1; ++b) {
        if (b == a) continue;
        const Vec<Dim> rab = ra - fluid.r(b);
        const Real r2 = norm2(rab);
        if (r2 >= supp2) continue;
        const Real r = sqrt(r2);
        const Real F = kernel.f(r);  // grad_a W_ab = F r_ab
        const Vec<Dim> vab = va - fluid.v(b);
        const Real vr = dot(vab, rab);
        const Real rho_b = fluid.rho[b];
        cont += mass * F * vr;
        D += rab * (mass * F);
        if (use_delta) diff += delta.term(rho_a, rho_b, r2 * F, r2, mass / rho_b);
        const Real rhobar = Real(0.5) * (rho_a + rho_b);
        const Real alpha_ab = fluid.alpha ? Real(0.5) * (alpha_a + fluid.alpha[b]) : alpha;
        const Real pi = visc.pi_ab(vr, r2, alpha_ab, cs, rhobar);
        const Real P_b = fluid.prho2[b];
        const Real w = kernel.w(r);
        const Real R = tensile.eps > Real(0) ? tensile.term(P_a, P_b, w) : Real(0);
        acc -= rab * (mass * (P_a + P_b + R + pi) * F);
        xs -= vab * xsph.weight(mass, rhobar, w);  // v_ba = -v_ab
        xs_S += mass / rhobar * w;
        if (want_vort) curl.add(mass / rho_b, vab, rab * F);
        if (want_shift) {
          const Real V_b = mass / rho_b;
          gradc += rab * (shifting.weight(V_b, w) * F);
          divr -= V_b * F * r2;
        }
      }
    });

    Real best = supp2;
    Index nearest = wall.n;
    Real wall_k = Real(0);
    {
      const Index cell = grid.linear(c);
      for (Index k = wall_start[cell]; k < wall_start[cell + 1]; ++k) {
        const Index b = wall_list[k];
        const Vec<Dim> rab = ra - wall.r(b);
        const Real r2 = norm2(rab);
        acc += rab * lj.factor(r2);
        wall_k += lj.stiffness(r2);
        if (r2 < best) {
          best = r2;
          nearest = b;
        }
      }
    }
    if (behind) behind[a] = (nearest < wall.n && dot(ra - wall.r(nearest), wall.nrm(nearest)) < Real(0)) ? 1 : 0;

    acc += gravity;
    if (damping > Real(0)) acc -= va * damping;
    particles::store<Dim>(out.dvdt, out.n, a, acc);
    particles::store<Dim>(out.drdt, out.n, a, va + xs * xsph.scale(xs_S));
    out.drho[a] = cont + diff;
    if (out.dudt) out.dudt[a] = P_a * cont;
    if (want_vort) out.vort[a] = curl.magnitude();
    if (want_shift) {
      const Vec<Dim> wall_n = nearest < wall.n ? wall.nrm(nearest) : Vec<Dim>::zero();  // a wall within 2h
      particles::store<Dim>(out.gradc, out.n, a, shifting.used_gradient(gradc, D, divr, wall_n));
    }
    if (out.omega2) {
      const Real w_ac = cs * cs * norm2(D) / (rho_a * rho_a) * inv_C_ac2;
      const Real w_lj = wall_k * inv_C_lj2;
      out.omega2[a] = w_ac > w_lj ? w_ac : w_lj;
    }
  }
};

}  // namespace riada::interactions
