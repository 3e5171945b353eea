// The fixed particles of the boundary model (SPEC §1 "Walls"; docs/theory/walls.md),
// sorted by cell once (neighbors/wall_walk.hpp):
//  * wall particles on the wall faces: the Lennard-Jones repulsion of paper eq. 6, the
//    wall-side check and the wall loads (with dummy walls, a backstop);
//  * with Boundary::dummy_adami2012 or mdbc_english2022, dummy particles filling the solid
//    behind the faces on the fluid lattice, with the pressure p_w and density rho_w the
//    fluid extrapolates to them each stage (interactions/dummy_pressure.hpp, or from each
//    dummy's ghost node, interactions/mdbc_density.hpp).
#pragma once

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "riada/backend/serial.hpp"
#include "riada/config.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/solver/fluid_store.hpp"

namespace riada::solver {

// Fixed particles sorted by cell, on the host (once, at set-up): pos and normal (Dim
// blocks of n) are permuted in place; cell_start gets the cell runs and nrm the
// quantized normals; `more` (Dim blocks of n, or empty) is permuted with them. Throws if
// one lies outside the domain box (`what` names them).
template <int Dim>
void sort_fixed(const neighbors::CellGrid<Dim>& grid, const char* what, std::vector<Real>& pos,
                std::vector<Real>& normal, std::vector<Index>& cell_start, std::vector<std::int8_t>& nrm,
                std::vector<Real>* more = nullptr) {
  using H = backend::Serial;
  const Index n = static_cast<Index>(pos.size() / Dim);
  std::vector<Index> key(n), perm(n), slot(n);
  for (Index i = 0; i < n; ++i) {
    const Vec<Dim> r = particles::load<Dim>(pos.data(), n, i);
    key[i] = grid.key(r);
    if (key[i] == grid.ncells) {
      std::ostringstream s;
      s << what << " particle " << i << " at (";
      for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << r[d];
      s << ") lies outside the domain box";
      throw std::invalid_argument(s.str());
    }
  }
  cell_start.assign(static_cast<std::size_t>(grid.ncells) + 2, 0);
  if (n > 0) {
    std::vector<Index> id(n);
    for (Index i = 0; i < n; ++i) id[i] = i;
    H::counting_sort(key.data(), n, grid.ncells + 1, cell_start.data(), perm.data(), slot.data(), id.data());
    std::vector<Real> tmp(n);
    permute<H>(pos, perm.data(), n, n, tmp.data());
    permute<H>(normal, perm.data(), n, n, tmp.data());
    if (more && !more->empty()) permute<H>(*more, perm.data(), n, n, tmp.data());
  }
  nrm.resize(normal.size());
  for (std::size_t k = 0; k < normal.size(); ++k) nrm[k] = particles::quantize_normal(normal[k]);
}

template <int Dim, class B>
struct BoundaryStore {
  template <class T>
  using Buf = typename B::template Buffer<T>;

  // wall particles, sorted by cell once
  Index nb = 0;
  Buf<Real> wpos;
  Buf<std::int8_t> wnrm;  // particles::quantize_normal, SoA
  Buf<Index> wcell_start;
  // dummy particles, sorted by cell once; p_w and rho_w per stage; with mDBC, the ghost
  // node of each (same order)
  Index nd = 0;
  Buf<Real> dpos, dp_w, drho_w, dghost;
  Buf<Real> dvel;  // the no-slip velocity of the laminar term (Dim blocks); allocated when a gather needs it
  Buf<std::int8_t> dnrm;
  Buf<Index> dcell_start;

  // host arrays in: sorted on the host, then moved to the backend's memory
  void set_walls(const neighbors::CellGrid<Dim>& grid, std::vector<Real> pos, std::vector<Real> normal) {
    nb = sorted_upload(grid, "wall", std::move(pos), std::move(normal), wpos, wnrm, wcell_start);
  }
  void set_dummies(const neighbors::CellGrid<Dim>& grid, std::vector<Real> pos, std::vector<Real> normal,
                   double rho0, std::vector<Real> ghost = {}) {
    nd = sorted_upload(grid, "dummy wall", std::move(pos), std::move(normal), dpos, dnrm, dcell_start, &ghost);
    dghost = B::upload(std::move(ghost));
    dp_w.assign(nd, Real(0));
    drho_w.assign(nd, Real(rho0));
  }

  particles::BoundaryView<Dim> walls() const { return {wpos.data(), wnrm.data(), nb}; }
  particles::BoundaryView<Dim> dummies() const { return {dpos.data(), dnrm.data(), nd}; }

  // unit normals as the engine uses them (decoded from bytes), on the host
  std::vector<Real> wall_normal() const {
    const std::vector<Real> pos = B::download(wpos);
    const std::vector<std::int8_t> nrm = B::download(wnrm);
    const particles::BoundaryView<Dim> wall{pos.data(), nrm.data(), nb};
    std::vector<Real> out(nrm.size());
    for (Index i = 0; i < nb; ++i) particles::store<Dim>(out.data(), nb, i, wall.nrm(i));
    return out;
  }

  static Index sorted_upload(const neighbors::CellGrid<Dim>& grid, const char* what, std::vector<Real> pos,
                             std::vector<Real> normal, Buf<Real>& out_pos, Buf<std::int8_t>& out_nrm,
                             Buf<Index>& out_start, std::vector<Real>* more = nullptr) {
    std::vector<Index> start;
    std::vector<std::int8_t> nrm;
    sort_fixed<Dim>(grid, what, pos, normal, start, nrm, more);
    const Index n = static_cast<Index>(pos.size() / Dim);
    out_pos = B::upload(std::move(pos));
    out_nrm = B::upload(std::move(nrm));
    out_start = B::upload(std::move(start));
    return n;
  }

  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    return b(wpos) + b(wnrm) + b(wcell_start) + b(dpos) + b(dp_w) + b(drho_w) + b(dnrm) + b(dcell_start) +
           b(dghost) + b(dvel);
  }
};

}  // namespace riada::solver
