// What a backend is (DESIGN.md "Seams", docs/theory/architecture.md): an execution
// policy with the primitives the solver's stage loop is written in, and nothing else:
//   Buffer<T>                              its memory (host: std::vector)
//   parallel_for(n, f), parallel_for_dynamic(n, f)     f(i) for i in [0, n)
//   reduce(n, init, map, combine)          deterministic: the same bits on every run
//   exclusive_scan(counts, n)              in place, returns the total
//   counting_sort(key, n, nbins, bin_start, perm, slot, tie)   by cell, ties by id
//   gather(in, perm, n, out), fill(p, n, v), copy(in, n, out)
//   upload(std::vector&&), download(buffer), load(p, i), store(host, n, p),
//   fetch(p, n, host)
//                                          host data in and out, at set-up, output
//                                          and checkpoint times only
//   host_memory                            true where a Buffer's data() is host memory
//                                          (the Python views are zero-copy there)
//   gather_rates(rates, n, walk)           the fluid gather pass: how the backend walks
//                                          the pairs of interactions/fluid_rates.hpp
//   Walk                                   how a run of sorted candidates is scanned
//                                          (neighbors/wall_walk.hpp)
// The solver (cpp/src/) is templated on it; the functors it launches capture views
// (pointers and sizes), never containers. Backends: Serial, OpenMP (host), Cuda
// (backend/cuda/, device memory).
// This follows the execution-policy shape of SPHinXsys (par_host / par_device) and
// Kokkos (execution space + parallel_for/reduce/scan over functors), not Warp's
// kernel-per-function style: the physics functors stay plain RIADA_HD structs.
#pragma once

#include <concepts>
#include <cstdint>
#include <utility>
#include <vector>

#include "riada/config.hpp"

namespace riada::backend {

// Which traversal of the fluid gather a host backend runs: the CPU vector walk, or
// the direct pair-by-pair walk (the device-code path; tests compare the two).
enum class GatherWalk : int { vector = 0, direct = 1 };

namespace detail {
struct NoOp {
  void operator()(std::int64_t) const {}
};
}  // namespace detail

template <class B>
concept Backend = requires(Index* idx, const Index* cidx, Real* r, const Real* cr, std::int64_t n) {
  { B::name } -> std::convertible_to<const char*>;
  { B::host_memory } -> std::convertible_to<bool>;
  typename B::template Buffer<Real>;
  typename B::Walk;
  B::parallel_for(n, detail::NoOp{});
  B::parallel_for_dynamic(n, detail::NoOp{});
  { B::exclusive_scan(idx, n) } -> std::same_as<Index>;
  B::counting_sort(cidx, Index(0), Index(0), idx, idx, idx, cidx);
  B::gather(cr, cidx, Index(0), r);
  B::fill(r, n, Real(0));
  B::copy(cr, n, r);
  { B::upload(std::vector<Real>{}) } -> std::same_as<typename B::template Buffer<Real>>;
  { B::download(std::declval<const typename B::template Buffer<Real>&>()) } -> std::same_as<std::vector<Real>>;
  { B::load(cr, n) } -> std::same_as<Real>;
  B::store(cr, n, r);
  B::fetch(cr, n, r);
};

}  // namespace riada::backend
