// nanobind module riada._core_<flavour> (riada._core loads the one this CPU runs best:
// python/riada/_core.py): the Solver variants of every backend, their
// parameters, the particle fields (zero-copy views on the host backends, copies on a
// device backend), and a small `testing` submodule that exposes the pure formulas and
// the neighbour search to the Python test suite.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <type_traits>
#include <string>
#include <vector>

#include "riada/backend/openmp.hpp"
#include "riada/backend/cpu/hit_filter.hpp"
#include "riada/backend/serial.hpp"
#include "riada/integrators/time_step.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/density.hpp"
#include "riada/physics/eos.hpp"
#include "riada/physics/kernels.hpp"
#include "riada/physics/shifting.hpp"
#include "riada/physics/viscosity.hpp"
#include "riada/physics/walls.hpp"
#include "riada/solver.hpp"
#include "riada/variants.hpp"
#if defined(RIADA_HAVE_CUDA)
#include "riada/solver_cuda.hpp"
#endif

#ifndef RIADA_TARGET  // set by CMakeLists.txt
#define RIADA_TARGET "unknown"
#endif
#ifndef RIADA_COMPILER
#define RIADA_COMPILER "unknown"
#endif

namespace nb = nanobind;
using namespace nb::literals;
using riada::Index;
using riada::Real;

namespace {

using InReal2 = nb::ndarray<const Real, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using InReal1 = nb::ndarray<const Real, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using InD1 = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

// Hand a vector to NumPy without copying; the capsule frees it.
template <class T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T>&& v, std::initializer_list<size_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(heap->data(), shape, owner);
}

std::vector<Real> soa(const InReal2& a, int dim, const char* what) {
  if (a.shape(0) != static_cast<size_t>(dim))
    throw std::invalid_argument(std::string(what) + ": expected shape (dim, n) with dim = " + std::to_string(dim));
  return std::vector<Real>(a.data(), a.data() + a.size());
}

nb::dict diagnostics_dict(const riada::Diagnostics& d) {
  nb::dict r;
  r["t"] = d.t;
  r["dt"] = d.dt;
  r["cs"] = d.cs;
  r["steps"] = d.steps;
  r["e_kin"] = d.e_kin;
  r["e_pot"] = d.e_pot;
  r["e_elastic"] = d.e_elastic;
  r["max_v"] = d.max_v;
  r["rho_mean"] = d.rho_mean;
  r["rho_std"] = d.rho_std;
  r["n_fluid"] = d.n_fluid;
  r["n_boundary"] = d.n_boundary;
  r["n_out"] = d.n_out;
  r["n_behind_wall"] = d.n_behind_wall;
  r["n_crossed_ever"] = d.n_crossed_ever;
  r["vort_mean"] = d.vort_mean;
  r["vort_max"] = d.vort_max;
  r["e_injected"] = d.e_injected;
  r["e_withheld"] = d.e_withheld;
  r["e_viscous"] = d.e_viscous;
  r["e_lost"] = d.e_lost;
  r["e_wall"] = d.e_wall;
  r["wall_load"] = std::vector<double>(d.wall_load, d.wall_load + 6);
  r["status"] = static_cast<int>(d.status);
  r["message"] = d.message;
  return r;
}

// n values of a field at p in the backend's memory, as a NumPy array of `shape`: a
// writable view where that memory is the host's (the solver owns it), a read-only copy
// where it is a device's (writes go through Solver.set_field).
template <class Backend, class T>
nb::object field_array(T* p, std::initializer_list<size_t> shape, nb::handle owner) {
  size_t n = 1;
  for (size_t k : shape) n *= k;
  if constexpr (Backend::host_memory) {
    return nb::cast(nb::ndarray<nb::numpy, T>(p, shape, owner));
  } else {
    using U = std::remove_const_t<T>;
    auto* heap = new std::vector<U>(n);
    Backend::fetch(p, static_cast<std::int64_t>(n), heap->data());
    nb::capsule del(heap, [](void* q) noexcept { delete static_cast<std::vector<U>*>(q); });
    return nb::cast(nb::ndarray<nb::numpy, const U>(heap->data(), shape, del));
  }
}

// `blocks` blocks of n values of a field whose blocks lie `stride` apart (the fluid
// store's capacity), as a (blocks, n) NumPy array: a strided view on the host, a copy of
// each block from a device.
template <class Backend, class T>
nb::object block_array(T* p, size_t blocks, size_t n, size_t stride, nb::handle owner) {
  if constexpr (Backend::host_memory) {
    return nb::cast(nb::ndarray<nb::numpy, T>(p, {blocks, n}, owner, {static_cast<int64_t>(stride), int64_t(1)}));
  } else {
    using U = std::remove_const_t<T>;
    auto* heap = new std::vector<U>(blocks * n);
    for (size_t d = 0; d < blocks; ++d)
      Backend::fetch(p + d * stride, static_cast<std::int64_t>(n), heap->data() + d * n);
    nb::capsule del(heap, [](void* q) noexcept { delete static_cast<std::vector<U>*>(q); });
    return nb::cast(nb::ndarray<nb::numpy, const U>(heap->data(), {blocks, n}, del));
  }
}

template <int Dim, class Kernel, class Backend>
void bind_solver(nb::module_& m, const char* name) {
  using S = riada::Solver<Dim, Kernel, Backend>;
  constexpr size_t kNc = riada::physics::KernelCorrection<Dim>::ncomp;  // kernel_correction's packed B
  // views of the fluid fields are valid until the store's capacity changes (the next
  // engine call that adds particles): take them anew after each call
  auto view2 = [](S& s, Real* p) {
    return block_array<Backend>(p, Dim, static_cast<size_t>(s.n_fluid()), static_cast<size_t>(s.capacity()), nb::find(&s));
  };
  auto view1 = [](S& s, Real* p) { return field_array<Backend>(p, {static_cast<size_t>(s.n_fluid())}, nb::find(&s)); };
  nb::class_<S>(m, name)
      .def(
          "__init__",
          [](S* self, const riada::SolverParams& p, InReal2 pos, InReal2 vel, InReal1 rho, InReal2 wpos,
             InReal2 wnrm) {
            new (self) S(p, soa(pos, Dim, "fluid positions"), soa(vel, Dim, "fluid velocities"),
                         std::vector<Real>(rho.data(), rho.data() + rho.size()), soa(wpos, Dim, "wall positions"),
                         soa(wnrm, Dim, "wall normals"));
          },
          "params"_a, "pos"_a, "vel"_a, "rho"_a, "wall_pos"_a, "wall_normal"_a)
      .def_prop_ro_static("dim", [](nb::handle) { return Dim; })
      .def_prop_ro_static("kernel", [](nb::handle) { return std::string(Kernel::name); })
      .def_prop_ro_static("host_memory", [](nb::handle) { return Backend::host_memory; },
                          "True where the fields are zero-copy views (host backends), False where copies (device)")
      .def(
          "set_field",
          [](S& s, const std::string& field, nb::ndarray<nb::c_contig, nb::device::cpu> a) {
            // a field in the solver's current (cell-sorted) order, any backend's memory
            const size_t n = static_cast<size_t>(s.n_fluid()), st = static_cast<size_t>(s.capacity());
            // blocks of n values each, into blocks `st` apart
            auto put = [&](auto* dst, size_t blocks, auto tag) {
              using T = decltype(tag);
              if (a.size() != blocks * n || a.dtype() != nb::dtype<T>())
                throw std::invalid_argument("set_field('" + field + "'): expected " + std::to_string(blocks * n) +
                                            " values of the field's dtype, got " + std::to_string(a.size()));
              for (size_t d = 0; d < blocks; ++d)
                Backend::store(static_cast<const T*>(a.data()) + d * n, static_cast<std::int64_t>(n), dst + d * st);
            };
            if (field == "pos") put(s.pos(), Dim, Real{});
            else if (field == "vel") put(s.vel(), Dim, Real{});
            else if (field == "rho") put(s.rho(), 1, Real{});
            else if (field == "crossed_ever") put(s.crossed_ever(), 1, std::uint8_t{});
            else if (field == "zone" && s.zone()) put(s.zone(), 1, std::uint8_t{});
            else if (field == "vorticity" && s.vorticity()) put(s.vorticity(), 1, Real{});
            else if (field == "xsph_correction" && s.xsph_correction()) put(s.xsph_correction(), Dim, Real{});
            else if (field == "kernel_correction" && s.kernel_correction()) put(s.kernel_correction(), kNc, Real{});
            else throw std::invalid_argument("set_field: no field '" + field + "' in this solver");
          },
          "field"_a, "values"_a, "write a field (pos, vel, xsph_correction: (dim, n); kernel_correction: (dim (dim + 1) / 2, n); rho, "
          "crossed_ever, vorticity: (n,)); call sync() after")
      .def("step", &S::step, "n"_a, nb::call_guard<nb::gil_scoped_release>())
      .def("advance", &S::advance, "t_end"_a, "max_steps"_a, nb::call_guard<nb::gil_scoped_release>())
      .def("evaluate_rates", &S::evaluate_rates, nb::call_guard<nb::gil_scoped_release>())
      .def("count_pairs", &S::count_pairs, nb::call_guard<nb::gil_scoped_release>())
      .def("diagnostics", [](S& s) { return diagnostics_dict(s.diagnostics()); })
      .def_prop_ro("params", &S::params)
      .def("set_params", &S::set_params, "params"_a)
      .def("sync", &S::sync)
      .def_prop_ro("next_id", &S::next_id)
      .def("set_open_boundaries", &S::set_open_boundaries, "specs"_a, "zone"_a,
           "the open boundaries, and each particle's zone in the current order (0 fluid, k + 1 boundary k's buffer)")
      .def_prop_ro("n_open_boundaries", &S::n_open_boundaries)
      .def("zone", [](S& s) -> nb::object {
        if (!s.zone()) return nb::none();
        return nb::cast(field_array<Backend>(s.zone(), {static_cast<size_t>(s.n_fluid())}, nb::find(&s)));
      })
      .def("open_books", [](S& s) {
        const auto& b = s.open_books();
        nb::dict d;
        d["mass_in"] = b.mass_in, d["mass_out"] = b.mass_out, d["e_in"] = b.e_in, d["e_out"] = b.e_out;
        return d;
      })
      .def("set_open_books", [](S& s, std::vector<double> mass_in, std::vector<double> mass_out, std::vector<double> e_in,
                                std::vector<double> e_out) { s.set_open_books({mass_in, mass_out, e_in, e_out}); },
           "mass_in"_a, "mass_out"_a, "e_in"_a, "e_out"_a)
      .def("set_next_id", &S::set_next_id, "k"_a)
      .def_prop_ro("crossed_removed", &S::crossed_removed)
      .def("set_crossed_removed", &S::set_crossed_removed, "k"_a)
      .def("reserve", &S::reserve, "capacity"_a, "room for at least this many fluid particles (views taken before go stale)")
      .def(
          "add_particles",
          [](S& s, InReal2 pos, InReal2 vel, InReal1 rho) {
            s.add_particles(soa(pos, Dim, "positions"), soa(vel, Dim, "velocities"),
                            std::vector<Real>(rho.data(), rho.data() + rho.size()));
          },
          "pos"_a, "vel"_a, "rho"_a, nb::call_guard<nb::gil_scoped_release>(),
          "particles join with new ids: pos, vel (dim, m), rho (m,) or empty for rho0")
      .def(
          "remove_particles",
          [](S& s, nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu> gone) {
            return s.remove_particles(std::vector<std::uint8_t>(gone.data(), gone.data() + gone.size()));
          },
          "gone"_a, "the particles flagged (one byte each, current sorted order) leave; returns the count left")
      .def(
          "reset_particles",
          [](S& s, nb::ndarray<const Index, nb::ndim<1>, nb::c_contig, nb::device::cpu> id, InReal2 pos, InReal2 vel,
             InReal1 rho) {
            s.reset_particles(std::vector<Index>(id.data(), id.data() + id.size()), soa(pos, Dim, "positions"),
                              soa(vel, Dim, "velocities"), std::vector<Real>(rho.data(), rho.data() + rho.size()));
          },
          "id"_a, "pos"_a, "vel"_a, "rho"_a, "the particle set replaced by another (a checkpoint's), sorted in")
      .def_prop_ro("n_fluid", &S::n_fluid)
      .def_prop_ro("capacity", &S::capacity, "the fluid store's capacity (the fields' stride; >= n_fluid)")
      .def_prop_ro("n_boundary", &S::n_boundary)
      .def_prop_ro("n_active", &S::n_active)
      .def_prop_ro("time", &S::time)
      .def("set_time", &S::set_time, "t"_a)
      .def_prop_ro("steps", &S::steps)
      .def("set_steps", &S::set_steps, "n"_a)
      .def("_set_direct_gather", &S::set_direct_gather, "on"_a, "tests: use the direct pair walk instead of the CPU vector walk")
      .def_prop_ro("_gather_passes", [](S& s) { auto g = s.gather_passes(); return std::make_pair(g[0], g[1]); },
                   "tests: gather passes run so far by the (direct, vector) walk")
      .def_prop_ro("bytes_allocated", &S::bytes_allocated)
      .def_prop_ro("grid_shape", [](S& s) {
        std::vector<int> v(s.grid().n, s.grid().n + Dim);
        return v;
      })
      .def("pos", [view2](S& s) { return view2(s, s.pos()); })
      .def("vel", [view2](S& s) { return view2(s, s.vel()); })
      .def("rho", [view1](S& s) { return view1(s, s.rho()); })
      .def("drdt", [view2](S& s) { return view2(s, s.drdt()); })
      .def("dvdt", [view2](S& s) { return view2(s, s.dvdt()); })
      .def("drho", [view1](S& s) { return view1(s, s.drho()); })
      .def("dudt", [view1](S& s) -> nb::object {
        if (!s.dudt()) return nb::none();
        return nb::cast(view1(s, s.dudt()));
      })
      .def("vorticity", [view1](S& s) -> nb::object {
        if (!s.vorticity()) return nb::none();
        return nb::cast(view1(s, s.vorticity()));
      })
      .def("xsph_correction", [view2](S& s) -> nb::object {
        if (!s.xsph_correction()) return nb::none();
        return nb::cast(view2(s, s.xsph_correction()));
      }, "xsph_continuity: XSPH's correction dr/dt - v of the last gather, (dim, n); None otherwise")
      .def("kernel_correction", [](S& s) -> nb::object {
        if (!s.kernel_correction()) return nb::none();
        return nb::cast(block_array<Backend>(s.kernel_correction(), kNc, static_cast<size_t>(s.n_fluid()),
                                             static_cast<size_t>(s.capacity()), nb::find(&s)));
      }, "kernel_correction: the lagged correction matrix B of each particle, packed symmetric "
         "(2D xx, yy, xy; 3D xx, yy, zz, xy, xz, yz), (dim (dim + 1) / 2, n); None otherwise")
      .def_prop_ro("injected_energy", &S::injected_energy)
      .def("set_injected_energy", &S::set_injected_energy, "e"_a)
      .def_prop_ro("energy_bound", &S::energy_bound)
      .def("set_energy_bound", &S::set_energy_bound, "e"_a)
      .def_prop_ro("withheld_energy", &S::withheld_energy)
      .def("set_withheld_energy", &S::set_withheld_energy, "e"_a)
      .def_prop_ro("viscous_heat", &S::viscous_heat)
      .def("set_viscous_heat", &S::set_viscous_heat, "e"_a)
      .def_prop_ro("numerical_loss", &S::numerical_loss)
      .def("set_numerical_loss", &S::set_numerical_loss, "e"_a)
      .def_prop_ro("periodic_energy", &S::periodic_energy)
      .def("set_periodic_energy", &S::set_periodic_energy, "e"_a)
      .def(
          "set_probes",
          [](S& s, InReal2 pts, double interval, double S_min, std::vector<int> kinds, std::vector<double> radius,
             std::vector<double> wall_spacing, std::optional<InReal2> normals) {
            s.set_probes(soa(pts, Dim, "probe points"), interval, S_min, std::move(kinds), std::move(radius),
                         std::move(wall_spacing), normals ? soa(*normals, Dim, "probe normals") : std::vector<Real>{});
          },
          "points"_a, "interval"_a, "S_min"_a, "kinds"_a = std::vector<int>{}, "radius"_a = std::vector<double>{},
          "wall_spacing"_a = std::vector<double>{}, "normals"_a = nb::none())
      .def(
          "set_dummy_walls",
          [](S& s, InReal2 pos, InReal2 nrm, std::optional<InReal2> ghost) {
            s.set_dummy_walls(soa(pos, Dim, "dummy wall positions"), soa(nrm, Dim, "dummy wall normals"),
                              ghost ? soa(*ghost, Dim, "dummy ghost nodes") : std::vector<Real>{});
          },
          "pos"_a, "normal"_a, "ghost"_a = nb::none())
      .def_prop_ro("n_dummy", &S::n_dummy)
      .def_prop_ro("boundary", &S::boundary)
      .def("dummy_pos", [](S& s) {
        return field_array<Backend>(s.dummy_pos(), {static_cast<size_t>(Dim), static_cast<size_t>(s.n_dummy())},
                                    nb::find(&s));
      })
      .def("dummy_pressure", [](S& s) {
        return field_array<Backend>(s.dummy_pressure(), {static_cast<size_t>(s.n_dummy())}, nb::find(&s));
      })
      .def_prop_ro("n_probes", &S::n_probes)
      .def("probe_now", [](S& s) {
        auto p = s.probe_now();
        const size_t n = p.size();
        return to_numpy(std::move(p), {n});
      })
      .def("take_probe_samples", [](S& s) {
        auto p = s.take_probe_samples();
        const size_t cols = s.n_probes() + 1;
        const size_t rows = p.size() / cols;
        return to_numpy(std::move(p), {rows, cols});
      })
      .def("id", [](S& s) { return field_array<Backend>(s.id(), {static_cast<size_t>(s.n_fluid())}, nb::find(&s)); })
      .def("crossed_ever", [](S& s) {
        return field_array<Backend>(s.crossed_ever(), {static_cast<size_t>(s.n_fluid())}, nb::find(&s));
      })
      .def("wall_pos", [](S& s) {
        return field_array<Backend>(s.wall_pos(), {static_cast<size_t>(Dim), static_cast<size_t>(s.n_boundary())},
                                    nb::find(&s));
      })
      .def("wall_normal", [](S& s) {
        return to_numpy(s.wall_normal(), {static_cast<size_t>(Dim), static_cast<size_t>(s.n_boundary())});
      })
      .def("pressure", [](S& s) {
        auto p = s.pressure();
        const size_t n = p.size();
        return to_numpy(std::move(p), {n});
      });
}

// ---- testing helpers: the real formulas, vectorised over numpy arrays ----
template <class K>
nb::ndarray<nb::numpy, double> kernel_eval(InD1 r, double h, bool grad) {
  const K k = K::make(static_cast<Real>(h));
  std::vector<double> out(r.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const Real ri = static_cast<Real>(r.data()[i]);
    out[i] = grad ? k.f(ri) : k.w(ri);
  }
  const size_t n = out.size();
  return to_numpy(std::move(out), {n});
}

nb::ndarray<nb::numpy, double> kernel_dispatch(const std::string& kind, int dim, InD1 r, double h, bool grad) {
  using namespace riada::physics;
  if (kind == "wendland_c2" && dim == 2) return kernel_eval<WendlandC2<2>>(r, h, grad);
  if (kind == "wendland_c2" && dim == 3) return kernel_eval<WendlandC2<3>>(r, h, grad);
  if (kind == "cubic_spline" && dim == 2) return kernel_eval<CubicSpline<2>>(r, h, grad);
  if (kind == "cubic_spline" && dim == 3) return kernel_eval<CubicSpline<3>>(r, h, grad);
  throw std::invalid_argument("unknown kernel '" + kind + "' or dim " + std::to_string(dim));
}

// All pairs (i < j, original indices) closer than `radius`, found through the
// engine's own cell grid, counting sort and neighbour-run walk.
template <int Dim>
nb::ndarray<nb::numpy, Index> neighbor_pairs(InReal2 pos_in, std::vector<double> lo, std::vector<double> hi,
                                              double cell, double radius) {
  namespace nbr = riada::neighbors;
  const Index n = static_cast<Index>(pos_in.shape(1));
  const nbr::CellGrid<Dim> g = nbr::CellGrid<Dim>::make(lo.data(), hi.data(), cell);
  std::vector<Index> key(n), perm(n), slot(n), id(n), start(static_cast<size_t>(g.ncells) + 2);
  for (Index i = 0; i < n; ++i) {
    id[i] = i;
    key[i] = g.key(riada::particles::load<Dim>(pos_in.data(), n, i));
  }
  riada::backend::Serial::counting_sort(key.data(), n, g.ncells + 1, start.data(), perm.data(), slot.data(), id.data());
  std::vector<Real> pos(static_cast<size_t>(n) * Dim);
  for (int d = 0; d < Dim; ++d)
    for (Index i = 0; i < n; ++i) pos[d * n + i] = pos_in.data()[d * n + perm[i]];
  const Real r2max = static_cast<Real>(radius * radius);
  std::vector<Index> out;
  for (Index a = 0; a < start[g.ncells]; ++a) {
    const auto ra = riada::particles::load<Dim>(pos.data(), n, a);
    int c[Dim] = {};
    g.coords(ra, c);
    nbr::for_each_neighbor_run(g, start.data(), c, [&](Index b0, Index b1) {
      for (Index b = b0; b < b1; ++b) {
        if (perm[a] >= perm[b]) continue;
        if (riada::norm2(ra - riada::particles::load<Dim>(pos.data(), n, b)) < r2max) {
          out.push_back(perm[a]);
          out.push_back(perm[b]);
        }
      }
    });
  }
  const size_t m = out.size() / 2;
  return to_numpy(std::move(out), {m, 2});
}

}  // namespace

#ifndef RIADA_MODULE  // the extension's name, riada._core_<flavour> (CMakeLists.txt)
#define RIADA_MODULE _core_generic
#endif
#ifndef RIADA_FLAVOR
#define RIADA_FLAVOR "generic"
#endif
#ifndef RIADA_BUILD_KIND  // portable, local, native, generic or custom (CMakeLists.txt)
#define RIADA_BUILD_KIND "custom"
#endif
#ifndef RIADA_CUDA_STATUS
#define RIADA_CUDA_STATUS "not built"
#endif

NB_MODULE(RIADA_MODULE, m) {
  m.doc() = "riada C++ core: WCSPH engine (one submodule of Solver classes per backend); loaded as riada._core";
  m.attr("flavor") = RIADA_FLAVOR;  // the CPU flavour of this extension (riada/_core.py)
  m.attr("build_kind") = RIADA_BUILD_KIND;    // which flavours the build chose to compile
  m.attr("cuda_status") = RIADA_CUDA_STATUS;  // whether the CUDA backend was built, and if not why
  m.attr("real_dtype") = sizeof(Real) == 4 ? "float32" : "float64";
  // the build a result came from (run.json "build"): CPU target, widest vector ISA, compiler
  m.attr("target") = RIADA_TARGET;
#if defined(__AVX512F__)
  m.attr("simd") = "avx512";
#elif defined(__AVX2__)
  m.attr("simd") = "avx2";
#elif defined(__SSE2__)
  m.attr("simd") = "sse2";
#else
  m.attr("simd") = "scalar";
#endif
  // which packing the gather's distance filter was built with (backend/cpu/hit_filter.hpp)
#if defined(RIADA_HIT_FILTER_AVX512)
  m.attr("hit_filter") = "avx512";
#elif defined(RIADA_HIT_FILTER_AVX2)
  m.attr("hit_filter") = "avx2";
#else
  m.attr("hit_filter") = "generic";
#endif
  m.attr("compiler") = RIADA_COMPILER;
#if defined(_OPENMP)
  m.attr("openmp") = true;
#else
  m.attr("openmp") = false;
#endif
  m.def("max_threads", &riada::backend::max_threads);
  m.def("num_procs", &riada::backend::num_procs);
  m.def("set_threads", &riada::backend::set_threads, "n"_a);

  // the named options, from the same lists as the C++ enums (solver/params.hpp)
#define RIADA_BIND_ENUM(Name, LIST)                             \
  {                                                            \
    using E = riada::Name;                                     \
    nb::enum_<E> e(m, #Name);                                  \
    LIST(RIADA_BIND_VALUE)                                     \
  }
#define RIADA_BIND_VALUE(v) e.value(#v, E::v);
  RIADA_BIND_ENUM(DensityFilter, RIADA_DENSITY_FILTERS)
  RIADA_BIND_ENUM(Viscosity, RIADA_VISCOSITIES)
  RIADA_BIND_ENUM(Boundary, RIADA_BOUNDARIES)
  RIADA_BIND_ENUM(CorrectionKind, RIADA_CORRECTION_KINDS)
#undef RIADA_BIND_VALUE
#undef RIADA_BIND_ENUM
  nb::enum_<riada::Status>(m, "Status")
      .value("ok", riada::Status::ok)
      .value("non_finite", riada::Status::non_finite)
      .value("dt_collapse", riada::Status::dt_collapse);

  using OB = riada::OpenBoundarySpec;
  auto arr3 = [](double* a) { return std::vector<double>(a, a + 3); };
  auto set3 = [](double* a, const std::vector<double>& v, const char* what) {
    if (v.size() != 3) throw std::invalid_argument(std::string(what) + " needs 3 components");
    for (int i = 0; i < 3; ++i) a[i] = v[i];
  };
  nb::class_<OB>(m, "OpenBoundarySpec")
      .def(nb::init<>())
      .def_rw("inlet", &OB::inlet)
      .def_prop_rw("at", [arr3](OB& o) { return arr3(o.at); }, [set3](OB& o, std::vector<double> v) { set3(o.at, v, "at"); })
      .def_prop_rw("normal", [arr3](OB& o) { return arr3(o.normal); },
                   [set3](OB& o, std::vector<double> v) { set3(o.normal, v, "normal"); })
      .def_prop_rw("lo", [arr3](OB& o) { return arr3(o.lo); }, [set3](OB& o, std::vector<double> v) { set3(o.lo, v, "lo"); })
      .def_prop_rw("hi", [arr3](OB& o) { return arr3(o.hi); }, [set3](OB& o, std::vector<double> v) { set3(o.hi, v, "hi"); })
      .def_rw("depth", &OB::depth)
      .def_rw("imposed_velocity", &OB::imposed_velocity)
      .def_rw("imposed_density", &OB::imposed_density)
      .def_rw("level", &OB::level)
      .def_rw("t", &OB::t)
      .def_rw("U", &OB::U);

  using P = riada::SolverParams;
  nb::class_<P>(m, "SolverParams")
      .def(nb::init<>())
#define RIADA_BIND_PARAM(T, name) .def_rw(#name, &P::name)
      RIADA_PHYSICS_PARAMS(RIADA_BIND_PARAM) RIADA_RUN_PARAMS(RIADA_BIND_PARAM)
#undef RIADA_BIND_PARAM
      .def_prop_ro_static("physics_fields", [](nb::handle) {
#define RIADA_PARAM_NAME(T, name) #name,
        return std::vector<std::string>{RIADA_PHYSICS_PARAMS(RIADA_PARAM_NAME) "gravity"};
#undef RIADA_PARAM_NAME
      }, "the engine's physics parameters, named as the case file's physics keys (nested: joined by '_')")
      .def_prop_ro("h", &P::h)
      .def_prop_rw(
          "gravity", [](P& p) { return std::vector<double>(p.gravity, p.gravity + 3); },
          [](P& p, std::vector<double> v) {
            if (v.size() != 3) throw std::invalid_argument("gravity needs 3 components");
            for (int i = 0; i < 3; ++i) p.gravity[i] = v[i];
          })
      .def_prop_rw(
          "domain_lo", [](P& p) { return std::vector<double>(p.domain_lo, p.domain_lo + 3); },
          [](P& p, std::vector<double> v) {
            if (v.size() != 3) throw std::invalid_argument("domain_lo needs 3 components");
            for (int i = 0; i < 3; ++i) p.domain_lo[i] = v[i];
          })
      .def_prop_rw(
          "domain_hi", [](P& p) { return std::vector<double>(p.domain_hi, p.domain_hi + 3); },
          [](P& p, std::vector<double> v) {
            if (v.size() != 3) throw std::invalid_argument("domain_hi needs 3 components");
            for (int i = 0; i < 3; ++i) p.domain_hi[i] = v[i];
          })
      .def_rw("periodic", &P::periodic, "bit d set: axis d of the domain box wraps")
      .def_prop_rw(
          "periodic_shift",
          [](P& p) { return std::vector<double>(&p.periodic_shift[0][0], &p.periodic_shift[0][0] + 9); },
          [](P& p, std::vector<double> v) {
            if (v.size() != 9) throw std::invalid_argument("periodic_shift needs 3 x 3 components (row d: axis d's)");
            for (int i = 0; i < 9; ++i) (&p.periodic_shift[0][0])[i] = v[i];
          }, "row d: what crossing periodic axis d adds to the other coordinates (m)");

  // one submodule per backend, the same Solver classes in each (backend/concept.hpp)
  std::vector<std::string> backends;
#define RIADA_BIND(DIM, KERNEL, NAME, BACKEND) bind_solver<DIM, KERNEL, BACKEND>(sub, "Solver" #NAME);
#define RIADA_BIND_BACKEND(BACKEND, NAME)                                  \
  {                                                                         \
    nb::module_ sub = m.def_submodule(#NAME, "the " #NAME " backend");     \
    RIADA_FOR_EACH_VARIANT(RIADA_BIND, BACKEND)                             \
    backends.push_back(#NAME);                                              \
  }
  RIADA_FOR_EACH_BACKEND(RIADA_BIND_BACKEND)
  RIADA_FOR_EACH_DEVICE_BACKEND(RIADA_BIND_BACKEND)
  m.attr("backends") = backends;

  // the CUDA devices this process sees (riada info, run.json); empty without the backend,
  // a driver or a GPU
  m.def("cuda_devices", []() {
    std::vector<nb::dict> out;
#if defined(RIADA_HAVE_CUDA)
    for (const auto& d : riada::backend::cuda_devices()) {
      nb::dict r;
      r["index"] = d.index;
      r["name"] = d.name;
      r["memory_total"] = d.memory_total;
      r["memory_free"] = d.memory_free;
      r["compute_capability"] = std::to_string(d.major) + "." + std::to_string(d.minor);
      out.push_back(r);
    }
#endif
    return out;
  });
  // why the CUDA backend cannot run here, "" where it can
  m.def("cuda_unavailable", []() -> std::string {
#if defined(RIADA_HAVE_CUDA)
    return riada::backend::cuda_unavailable();
#else
    return std::string("this build has no CUDA backend: ") + RIADA_CUDA_STATUS;
#endif
  });
#if defined(RIADA_CUDA_ARCHS)
  m.attr("cuda_archs") = RIADA_CUDA_ARCHS;
#else
  m.attr("cuda_archs") = "";
#endif

  nb::module_ t = m.def_submodule("testing", "the engine's formulas exposed for the test suite");
  t.def("kernel_w", [](const std::string& k, int dim, InD1 r, double h) { return kernel_dispatch(k, dim, r, h, false); },
        "kind"_a, "dim"_a, "r"_a, "h"_a);
  t.def("kernel_f", [](const std::string& k, int dim, InD1 r, double h) { return kernel_dispatch(k, dim, r, h, true); },
        "kind"_a, "dim"_a, "r"_a, "h"_a);
  t.def("tait_pressure", [](double rho, double rho0, double cs, double gamma) {
    return double(riada::physics::TaitEOS::make(Real(rho0), Real(cs), Real(gamma)).pressure(Real(rho)));
  });
  t.def("tait_density", [](double p, double rho0, double cs, double gamma) {
    return double(riada::physics::TaitEOS::make(Real(rho0), Real(cs), Real(gamma)).density(Real(p)));
  });
  t.def("tait_density_keeping_pressure", [](double rho, double rho0, double cs_from, double cs_to, double gamma) {
    const auto from = riada::physics::TaitEOS::make(Real(rho0), Real(cs_from), Real(gamma));
    return double(riada::physics::TaitEOS::make(Real(rho0), Real(cs_to), Real(gamma)).density_keeping_pressure(Real(rho), from));
  });
  t.def("lj_factor", [](double r, double D, double r0, int p1, int p2) {
    return double(riada::physics::LennardJones::make(Real(D), Real(r0), p1, p2).factor(Real(r * r)));
  });
  t.def("monaghan_pi", [](double vr, double r2, double h, double alpha, double beta, double cbar, double rhobar) {
    return double(riada::physics::Monaghan1994::make(Real(h), Real(beta), Real(0.01)).pi_ab(Real(vr), Real(r2), Real(alpha),
                                                                                    Real(cbar), Real(rhobar)));
  });
  t.def("time_step", &riada::integrators::time_step, "h"_a, "cs"_a, "alpha_max"_a, "max_acc"_a, "C_cv"_a, "C_f"_a,
        "max_local_rate2"_a = 0.0);
  t.def("alpha_vor", [](double omega, double dp, double c_min, double c_max, double exponent, double alpha_low,
                        double slope) {
    return double(riada::physics::AlphaVorLopez2010::make(dp, c_min, c_max, exponent, alpha_low, slope).alpha(Real(omega)));
  }, "omega"_a, "dp"_a, "c_min"_a = 0.02, "c_max"_a = 0.03, "exponent"_a = -1.7, "alpha_low"_a = 0.001, "slope"_a = 3.0);
  t.def("ucorr_factor", [](const std::string& kind, double coef, double speed, double dudt, double dt, double rho) {
    riada::physics::CorrectionKind k = riada::physics::CorrectionKind::none;
    if (kind == "paper") k = riada::physics::CorrectionKind::paper;
    else if (kind == "energy") k = riada::physics::CorrectionKind::energy;
    else if (kind != "none") throw std::invalid_argument("kind: none, paper or energy (dissipation is not per particle)");
    return double(riada::physics::ThermoCorrection{k, Real(coef), Real(1e-6)}.factor(Real(speed), Real(dudt), Real(dt), Real(rho)));
  }, "kind"_a, "coef"_a, "speed"_a, "dudt"_a, "dt"_a, "rho"_a);
  t.def("lj_potential", [](double r, double D, double r0, int p1, int p2) {
    return riada::physics::LennardJones::make(Real(D), Real(r0), p1, p2).potential(Real(r * r));
  });
  t.def("lj_stiffness", [](double r, double D, double r0, int p1, int p2) {
    return double(riada::physics::LennardJones::make(Real(D), Real(r0), p1, p2).stiffness(Real(r * r)));
  });
  t.def("shifting_gradient",  // physics::ShiftingLind2012::used_gradient, 3D
        [](std::vector<double> grad_c, std::vector<double> grad_plain, double div_r, std::vector<double> wall_n,
           double fs, double isolated) {
          if (grad_c.size() != 3 || grad_plain.size() != 3 || wall_n.size() != 3)
            throw std::invalid_argument("shifting_gradient: 3-component vectors");
          auto v = [](const std::vector<double>& x) {
            riada::Vec<3> r;
            for (int d = 0; d < 3; ++d) r[d] = Real(x[d]);
            return r;
          };
          const riada::physics::ShiftingLind2012 s{Real(2), Real(0.2), Real(1), Real(fs), Real(isolated), Real(1)};
          const riada::Vec<3> g = s.used_gradient(v(grad_c), v(grad_plain), Real(div_r), v(wall_n));
          return std::vector<double>{g[0], g[1], g[2]};
        },
        "grad_c"_a, "grad_plain"_a, "div_r"_a, "wall_n"_a, "fs"_a = 2.75, "isolated"_a = 1.0);
  t.def("neighbor_pairs_2d", &neighbor_pairs<2>, "pos"_a, "lo"_a, "hi"_a, "cell"_a, "radius"_a);
  t.def("neighbor_pairs_3d", &neighbor_pairs<3>, "pos"_a, "lo"_a, "hi"_a, "cell"_a, "radius"_a);
}
