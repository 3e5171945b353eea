// Pressure probes (docs/theory/analysis.md; interactions/probe.hpp, wall_probe.hpp):
// k points sampled at the start of the first step at or after each multiple of
// `interval`. kind 0: the SPH interpolation at the point (0 where S < S_min). kind 1: a
// wall patch, the wall particles within radius of the point on the face of the wall
// particle nearest to it, each standing for wall_spacing^(Dim-1) of wall; with dummy
// walls, the dummies of the layer nearest to the point, whose mean p_w it reads.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "riada/config.hpp"
#include "riada/particles/fields.hpp"

namespace riada::solver {

template <int Dim, class B>
class Probes {
  template <class T>
  using Buf = typename B::template Buffer<T>;

 public:
  std::size_t size() const { return n_; }

  // wall: the particles patches are made of (walls, or dummies when `dummies`)
  void set(std::vector<Real> points, double interval, double S_min, std::vector<int> kinds, std::vector<double> radius,
           std::vector<double> wall_spacing, std::vector<Real> normals, const particles::BoundaryView<Dim>& wall,
           bool dummies, double dp, double t) {
    require(points.size() % Dim == 0, "probe points: size is not a multiple of dim");
    require(interval >= 0 && S_min >= 0, "probe interval and S_min must be >= 0");
    const std::size_t k = points.size() / Dim;
    if (kinds.empty()) kinds.assign(k, 0);
    require(kinds.size() == k, "probe kinds: one per probe");
    const bool any_wall = std::any_of(kinds.begin(), kinds.end(), RIADA_LAMBDA(int x) { return x == 1; });
    require(std::all_of(kinds.begin(), kinds.end(), RIADA_LAMBDA(int x) { return x == 0 || x == 1; }), "probe kind must be 0 or 1");
    require(!any_wall || (radius.size() == k && wall_spacing.size() == k), "wall probes need a radius and a wall spacing each");
    require(normals.empty() || normals.size() == k * Dim, "probe normals: dim components per probe");
    // wall patches: the face of the nearest wall particle, within radius in that face;
    // with dummy walls, the dummies of the layer nearest to the point (they read p_w)
    patch_start_.assign(k + 1, 0);
    patch_wall_.clear();
    patch_nrm_.assign(k * Dim, Real(0));
    patch_area_.assign(k, 0.0);
    for (std::size_t j = 0; j < k; ++j) {
      patch_start_[j] = static_cast<Index>(patch_wall_.size());
      if (kinds[j] != 1) continue;
      require(radius[j] > 0 && wall_spacing[j] > 0, "wall probe radius and wall spacing must be > 0");
      require(wall.n > 0, "a wall probe needs wall particles");
      const Vec<Dim> x = particles::load<Dim>(points.data(), static_cast<Index>(k), static_cast<Index>(j));
      Index nearest = 0;
      Real best = norm2(x - wall.r(0));
      for (Index b = 1; b < wall.n; ++b) {
        const Real d2 = norm2(x - wall.r(b));
        if (d2 < best) best = d2, nearest = b;
      }
      Vec<Dim> n = wall.nrm(nearest);
      if (!normals.empty()) {
        const Vec<Dim> given = particles::load<Dim>(normals.data(), static_cast<Index>(k), static_cast<Index>(j));
        if (norm2(given) > Real(0)) n = given * (Real(1) / std::sqrt(norm2(given)));
      }
      const Vec<Dim> x0 = wall.r(nearest);
      const double R2 = radius[j] * radius[j], tol = 0.25 * (dummies ? dp : wall_spacing[j]);
      for (Index b = 0; b < wall.n; ++b) {
        const Vec<Dim> d = wall.r(b) - x;
        const double along = double(dot(wall.r(b) - x0, n));  // off the face's plane
        const double dn = double(dot(d, n));
        if (std::abs(along) > tol || double(dot(wall.nrm(b), n)) < 0.5) continue;
        if (double(norm2(d)) - dn * dn <= R2) patch_wall_.push_back(b);
      }
      const std::size_t np = patch_wall_.size() - static_cast<std::size_t>(patch_start_[j]);
      require(np > 0, "wall probe " + std::to_string(j) + ": no wall particle within its radius on the nearest wall face");
      for (int d = 0; d < Dim; ++d) patch_nrm_[j * Dim + static_cast<std::size_t>(d)] = n[d];
      patch_area_[j] = dummies ? double(np) : double(np) * std::pow(wall_spacing[j], Dim - 1);  // dummies: a mean
    }
    patch_start_[k] = static_cast<Index>(patch_wall_.size());
    // what values() reads goes to the backend's memory
    kind_ = B::upload(std::move(kinds));
    pts_ = B::upload(std::move(points));
    d_start_ = B::upload(std::vector<Index>(patch_start_));
    d_wall_ = B::upload(std::vector<Index>(patch_wall_));
    d_nrm_ = B::upload(std::vector<Real>(patch_nrm_));
    d_area_ = B::upload(std::vector<double>(patch_area_));
    n_ = k;
    interval_ = interval;
    S_min_ = S_min;
    dummies_ = dummies;
    // first sample at the first multiple of the interval at or after now
    next_ = interval > 0 ? std::ceil(t / interval - 1e-9) * interval : t;
    samples_.clear();
  }

  bool due(double t) const { return n_ > 0 && t >= next_ - 1e-12 * (1.0 + std::abs(t)); }

  void record(double t, const std::vector<double>& values) {
    samples_.push_back(t);
    for (double p : values) samples_.push_back(p);
    next_ = interval_ > 0 ? (std::floor(t / interval_ + 1e-9) + 1.0) * interval_ : t;
  }

  // rows (t, p_1..p_k) since the last call
  std::vector<double> take() {
    std::vector<double> s;
    std::swap(s, samples_);
    return s;
  }

  // p at every probe, one probe per backend thread; ctx: solver/context.hpp of the
  // current state (cell runs fresh)
  template <class Ctx>
  std::vector<double> values(const Ctx& ctx) const {
    const auto pr = ctx.pressure_probe();
    const auto wp = ctx.wall_patch_load();
    const auto dw = ctx.dummy_pressure();  // dummy walls: a patch reads its mean p_w
    Buf<double> out(n_);
    double* o = out.data();
    const Index k = static_cast<Index>(n_);
    const int* kind = kind_.data();
    const Real *pts = pts_.data(), *pnrm = d_nrm_.data();
    const Index *start = d_start_.data(), *wall = d_wall_.data();
    const double* area = d_area_.data();
    const double S_min = S_min_;
    const bool dummies = dummies_;
    B::parallel_for(k, RIADA_LAMBDA(std::int64_t jj) {
      const Index j = static_cast<Index>(jj);
      if (kind[j] == 1) {
        Vec<Dim> n;
        for (int d = 0; d < Dim; ++d) n[d] = pnrm[static_cast<std::size_t>(j) * Dim + static_cast<std::size_t>(d)];
        double F = 0.0;
        for (Index i = start[j]; i < start[j + 1]; ++i) F += dummies ? double(dw.pressure(wall[i])) : wp(wall[i], n);
        o[j] = F / area[j];
        return;
      }
      double p = 0.0, S = 0.0;
      pr(particles::load<Dim>(pts, k, j), p, S);
      o[j] = S >= S_min ? p : 0.0;
    });
    return B::download(out);
  }

  std::size_t bytes() const { return (patch_wall_.capacity() + d_wall_.capacity()) * sizeof(Index); }

 private:
  static void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  }
  Buf<Real> pts_;
  std::size_t n_ = 0;
  double interval_ = 0.0, next_ = 0.0, S_min_ = 0.0;
  bool dummies_ = false;
  std::vector<double> samples_;
  Buf<int> kind_;
  // wall probes, built on the host: their wall particles (CSR, sorted wall index), unit
  // normal into the fluid (Dim per probe), N_patch s^(Dim-1) (m^2; m in 2D)
  std::vector<Index> patch_start_, patch_wall_;
  std::vector<Real> patch_nrm_;
  std::vector<double> patch_area_;
  Buf<Index> d_start_, d_wall_;  // the same in the backend's memory
  Buf<Real> d_nrm_;
  Buf<double> d_area_;
};

}  // namespace riada::solver
