// Serial backend: the host primitives on one thread, in index order. The reference
// the other backends are compared with (same bits as OpenMP: backend/host_primitives.hpp).
#pragma once

#include <cstdint>

#include "riada/backend/cpu/gather.hpp"
#include "riada/backend/host_primitives.hpp"

namespace riada::backend {

struct Serial : HostPrimitives<Serial> {
  static constexpr const char* name = "serial";
  using Walk = cpu::FilteredWalk;  // how a neighbour run is scanned (backend/cpu/hit_filter.hpp)

  template <class F>
  static void parallel_for(std::int64_t n, F&& f) {
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }
  template <class F>
  static void parallel_for_dynamic(std::int64_t n, F&& f) {
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }
  static Index exclusive_scan_impl(Index* counts, std::int64_t n) {
    Index run = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      const Index c = counts[i];
      counts[i] = run;
      run += c;
    }
    return run;
  }
  // the fluid gather pass (interactions/fluid_rates.hpp) over particles [0, n)
  template <class Rates>
  static void gather_rates(const Rates& f, Index n, GatherWalk walk) {
    cpu::run_gather<Serial>(f, n, walk);
  }
};

}  // namespace riada::backend
