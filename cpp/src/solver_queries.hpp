// Part of the solver's definitions (instantiated by cpp/src/solver.cpp, and for the
// device by cpp/src/cuda/solver_cuda.cu): what the solver answers about a state without stepping it: rates (tests),
// diagnostics, probes, pair counts, pressures.
#pragma once

#include <vector>

#include "riada/physics/eos.hpp"
#include "riada/solver.hpp"

#include <algorithm>

namespace riada {

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::set_probes(std::vector<Real> points, double interval, double S_min, std::vector<int> kinds,
                                        std::vector<double> radius, std::vector<double> wall_spacing,
                                        std::vector<Real> normals) {
  // patches are made of the wall particles, or of the dummies with dummy walls (on the host)
  const bool dw = dummy_walls();
  const std::vector<Real> pos = B::download(dw ? bd_.dpos : bd_.wpos);
  const std::vector<std::int8_t> nrm = B::download(dw ? bd_.dnrm : bd_.wnrm);
  const particles::BoundaryView<Dim> wall{pos.data(), nrm.data(), dw ? bd_.nd : bd_.nb};
  probes_.set(std::move(points), interval, S_min, std::move(kinds), std::move(radius), std::move(wall_spacing),
              std::move(normals), wall, dw, p_.dp, clk_.t);
}

template <int Dim, class Kernel, backend::Backend B>
std::vector<double> Solver<Dim, Kernel, B>::probe_now() {
  sort_fluid();  // cell lists of this state (a stable re-sort of sorted data changes nothing)
  return probes_.values(context());
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::evaluate_rates() {
  ++version_;  // the wall-side check may mark new crossings
  sort_fluid();
  compute_stage_fields();
  gather_rates(true, false, true);
}

template <int Dim, class Kernel, backend::Backend B>
const Diagnostics& Solver<Dim, Kernel, B>::diagnostics() {
  if (diag_version_ == version_) return diag_;
  // the stage fields (p/rho^2, p_w) of the state being reported; no gather of all pairs
  sort_fluid();
  compute_stage_fields();
  solver::measure<Dim, B>(diag_, context(), fl_, bd_.nb, dummy_walls(), clk_, p_.gravity);
  diag_version_ = version_;
  return diag_;
}

template <int Dim, class Kernel, backend::Backend B>
std::int64_t Solver<Dim, Kernel, B>::count_pairs() {
  sort_fluid();
  const Kernel k = Kernel::make(Real(p_.h()));
  const Real supp2 = k.support() * k.support();
  const Real r02 = Real(p_.lj_r0 * p_.lj_r0);
  const neighbors::CellGrid<Dim> g = grid_;
  const Index *cs = fl_.cell_start.data(), *ws = bd_.wcell_start.data();
  const Real* pos = fl_.pos.data();
  const Index n = fl_.cap;  // the stride
  const particles::BoundaryView<Dim> wall = bd_.walls();
  const particles::BoundaryView<Dim> dummy = bd_.dummies();
  const Index* ds = bd_.dcell_start.empty() ? nullptr : bd_.dcell_start.data();
  return B::reduce(
      fl_.n_active, std::int64_t(0),
      RIADA_LAMBDA(std::int64_t a) {
        const Vec<Dim> ra = particles::load<Dim>(pos, n, static_cast<Index>(a));
        int c[Dim] = {};
        g.coords(ra, c);
        std::int64_t cnt = 0;
        neighbors::for_each_image(g, ra, c, [&](const Vec<Dim>& q, const int* cq) {
          neighbors::for_each_neighbor_run(g, cs, cq, [&](Index b0, Index b1) {
            for (Index b = b0; b < b1; ++b)
              if (b != a && norm2(q - particles::load<Dim>(pos, n, b)) < supp2) ++cnt;
          });
          if (dummy.n > 0)  // dummy walls: their pairs within 2h, as the gather makes them
            neighbors::for_each_neighbor_run(g, ds, cq, [&](Index b0, Index b1) {
              for (Index b = b0; b < b1; ++b)
                if (norm2(q - dummy.r(b)) < supp2) ++cnt;
            });
        });
        neighbors::for_each_wall_within<typename B::Walk>(g, ws, wall, ra, c, r02,
                                                          [&](Index, const Vec<Dim>&, Real) { ++cnt; });
        return cnt;
      },
      RIADA_LAMBDA(std::int64_t x, std::int64_t y) { return x + y; });
}

template <int Dim, class Kernel, backend::Backend B>
std::vector<Real> Solver<Dim, Kernel, B>::pressure() const {
  const physics::TaitEOS eos = physics::TaitEOS::make(Real(p_.rho0), Real(clk_.cs), Real(p_.gamma));
  Buf<Real> p(fl_.n);
  const Real* rho = fl_.rho.data();
  Real* out = p.data();
  B::parallel_for(fl_.n, RIADA_LAMBDA(std::int64_t i) { out[i] = eos.pressure(rho[i]); });
  return B::download(p);
}

template <int Dim, class Kernel, backend::Backend B>
typename Solver<Dim, Kernel, B>::HostState Solver<Dim, Kernel, B>::host_state() const {
  const std::vector<Real> pos = B::download(fl_.pos), vel = B::download(fl_.vel), rho = B::download(fl_.rho);
  const std::vector<Index> id = B::download(fl_.id);
  const std::size_t n = fl_.n, st = fl_.cap;
  // ascending id (ids are unique, not necessarily 0..n-1 once particles come and go)
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return id[x] < id[y]; });
  HostState h{std::vector<Real>(Dim * n), std::vector<Real>(Dim * n), std::vector<Real>(n), std::vector<Index>(n)};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
      h.pos[d * n + k] = pos[d * st + i];
      h.vel[d * n + k] = vel[d * st + i];
    }
    h.rho[k] = rho[i];
    h.id[k] = id[i];
  }
  return h;
}

}  // namespace riada
