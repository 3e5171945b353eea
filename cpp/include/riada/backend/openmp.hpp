// OpenMP CPU backend: execution primitives, no physics. The memory and algorithm
// primitives are the host ones (backend/host_primitives.hpp): reductions and the
// counting sort are deterministic and independent of the thread count, so a run is
// reproducible bit for bit on any number of threads, and equal to the serial backend's.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "riada/backend/cpu/gather.hpp"
#include "riada/backend/host_primitives.hpp"
#include "riada/config.hpp"

namespace riada::backend {

inline int max_threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline int num_procs() {
#if defined(_OPENMP)
  return omp_get_num_procs();
#else
  return 1;
#endif
}

inline void set_threads(int n) {
#if defined(_OPENMP)
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

// Static partition of [0, n) into `parts` blocks; block t is [begin, end).
inline void block_range(std::int64_t n, int parts, int t, std::int64_t& begin, std::int64_t& end) {
  const std::int64_t q = n / parts, r = n % parts;
  begin = t * q + std::min<std::int64_t>(t, r);
  end = begin + q + (t < r ? 1 : 0);
}

struct OpenMP : HostPrimitives<OpenMP> {
  static constexpr const char* name = "openmp";
  using Walk = cpu::FilteredWalk;  // how a neighbour run is scanned (backend/cpu/hit_filter.hpp)

  // Uniform work per index.
  template <class F>
  static void parallel_for(std::int64_t n, F&& f) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }

  // Work that varies per index (neighbour loops near surfaces and walls).
  template <class F>
  static void parallel_for_dynamic(std::int64_t n, F&& f) {
#pragma omp parallel for schedule(dynamic, 256)
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }

  static Index exclusive_scan_impl(Index* counts, std::int64_t n) {
    const int nt = max_threads();
    std::vector<Index> block_sum(nt + 1, 0);
    int used = 1;
#pragma omp parallel num_threads(nt)
    {
#if defined(_OPENMP)
      const int t = omp_get_thread_num();
      const int parts = omp_get_num_threads();
#else
      const int t = 0, parts = 1;
#endif
      std::int64_t b, e;
      block_range(n, parts, t, b, e);
      Index s = 0;
      for (std::int64_t i = b; i < e; ++i) s += counts[i];
      block_sum[t + 1] = s;
#pragma omp barrier
#pragma omp single
      {
        used = parts;
        for (int k = 0; k < parts; ++k) block_sum[k + 1] += block_sum[k];
      }
      Index run = block_sum[t];
      for (std::int64_t i = b; i < e; ++i) {
        const Index c = counts[i];
        counts[i] = run;
        run += c;
      }
    }
    return block_sum[used];
  }

  // the fluid gather pass (interactions/fluid_rates.hpp) over particles [0, n)
  template <class Rates>
  static void gather_rates(const Rates& f, Index n, GatherWalk walk) {
    cpu::run_gather<OpenMP>(f, n, walk);
  }
};

}  // namespace riada::backend
