// What the interaction functors of one state share, filled in one place: the kernel,
// EOS and wall law at this cs, the cell grid and cell runs, views of the fluid and of
// the fixed particles, gravity and the particle mass. Each make_* gives a functor of
// interactions/ ready to launch; Walk is the backend's (neighbors/wall_walk.hpp).
#pragma once

#include "riada/config.hpp"
#include "riada/interactions/dummy_pressure.hpp"
#include "riada/interactions/dummy_velocity.hpp"
#include "riada/interactions/mdbc_density.hpp"
#include "riada/interactions/probe.hpp"
#include "riada/interactions/wall_loads.hpp"
#include "riada/interactions/wall_probe.hpp"
#include "riada/interactions/wall_side.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/eos.hpp"
#include "riada/physics/walls.hpp"
#include "riada/solver/boundary.hpp"
#include "riada/solver/fluid_store.hpp"
#include "riada/solver/params.hpp"

namespace riada::solver {

template <int Dim, class Kernel, class Walk>
struct Context {
  Kernel kernel;
  physics::TaitEOS eos;
  physics::LennardJones lj;
  neighbors::CellGrid<Dim> grid;
  const Index* cell_start;          // fluid cell runs of the current positions
  particles::FluidView<Dim> fluid;  // positions, velocities, densities
  const Real* prho2;                // p/rho^2 of the last compute_stage_fields
  particles::BoundaryView<Dim> wall, dummy;
  const Index *wall_cell_start, *dummy_cell_start;
  Real *dummy_p, *dummy_rho;        // p_w, rho_w of the last stage
  const Real* dummy_ghost;          // mDBC: the dummies' ghost nodes
  Vec<Dim> gravity;
  Real mass, dummy_p_min;

  template <class B>
  static Context make(const SolverParams& p, const neighbors::CellGrid<Dim>& grid, const FluidStore<Dim, B>& fl,
                      BoundaryStore<Dim, B>& bd, double cs, double mass) {
    Context c;
    c.kernel = Kernel::make(Real(p.h()));
    c.eos = physics::TaitEOS::make(Real(p.rho0), Real(cs), Real(p.gamma));
    c.lj = physics::LennardJones::make(Real(p.lj_D), Real(p.lj_r0), p.lj_p1, p.lj_p2);
    c.grid = grid;
    c.cell_start = fl.cell_start.data();
    c.fluid = fl.view();
    c.prho2 = fl.prho2.data();
    c.wall = bd.walls();
    c.dummy = bd.dummies();
    c.wall_cell_start = bd.wcell_start.data();
    c.dummy_cell_start = bd.dcell_start.empty() ? nullptr : bd.dcell_start.data();
    c.dummy_p = bd.dp_w.data();
    c.dummy_rho = bd.drho_w.data();
    c.dummy_ghost = bd.dghost.empty() ? nullptr : bd.dghost.data();
    for (int d = 0; d < Dim; ++d) c.gravity[d] = Real(p.gravity[d]);
    c.mass = Real(mass);
    c.dummy_p_min = Real(p.dummy_p_min);
    return c;
  }

  // p_w, rho_w of the dummies from the fluid as it is now
  interactions::DummyPressure<Dim, Kernel, Walk> dummy_pressure() const {
    interactions::DummyPressure<Dim, Kernel, Walk> dw{};
    dw.kernel = kernel;
    dw.eos = eos;
    dw.grid = grid;
    dw.cell_start = cell_start;
    dw.fluid = fluid;
    dw.dummy = dummy;
    dw.gravity = gravity;
    dw.p_min = dummy_p_min;
    dw.p_out = dummy_p;
    dw.rho_out = dummy_rho;
    return dw;
  }
  // mDBC: rho_w, p_w of the dummies from the fluid around their ghost nodes
  interactions::MdbcDensity<Dim, Kernel, Walk> mdbc_density() const {
    return {kernel, eos, grid, cell_start, fluid, dummy, dummy_ghost, mass, dummy_p_min, dummy_p, dummy_rho};
  }
  // the laminar term's no-slip dummy velocities, averaged at the ghost nodes (mDBC) or at the dummies
  interactions::DummyNoSlipVelocity<Dim, Kernel, Walk> dummy_velocity(bool at_ghosts) const {
    return {kernel, grid, cell_start, fluid, dummy, at_ghosts ? dummy_ghost : nullptr, nullptr};
  }
  interactions::WallLoads<Dim, Walk> wall_loads() const { return {lj, grid, wall_cell_start, fluid, wall, mass}; }
  interactions::DummyWallLoads<Dim, Kernel, Walk> dummy_wall_loads() const {
    particles::FluidView<Dim> f = fluid;
    f.prho2 = prho2;
    return {kernel, grid, dummy_cell_start, f, dummy, dummy_p, dummy_rho, mass};
  }
  interactions::PressureProbe<Dim, Kernel> pressure_probe() const { return {kernel, eos, grid, cell_start, fluid, mass}; }
  interactions::WallPatchLoad<Dim> wall_patch_load() const { return {lj, grid, cell_start, fluid, wall, mass}; }
  interactions::WallSide<Dim, Walk> wall_side() const {
    return {grid, wall_cell_start, wall, fluid, kernel.support() * kernel.support()};
  }
};

}  // namespace riada::solver
