// OpenMP CPU backend: execution and memory primitives, no physics.
// Reductions and the counting sort are deterministic and independent of the
// thread count, so a run is reproducible bit for bit on any number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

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

// Uniform work per index.
template <class F>
void parallel_for(std::int64_t n, F&& f) {
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) f(i);
}

// Work that varies per index (neighbour loops near surfaces and walls).
template <class F>
void parallel_for_dynamic(std::int64_t n, F&& f) {
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t i = 0; i < n; ++i) f(i);
}

// Deterministic reduction: [0, n) is cut into fixed blocks of kReduceBlock indices
// (independent of the thread count), each block folded in index order, and the
// block results combined in block order. The result is bit-identical for any
// number of threads.
constexpr std::int64_t kReduceBlock = 4096;

template <class T, class Map, class Combine>
T reduce(std::int64_t n, T init, Map&& map, Combine&& combine) {
  const std::int64_t nblocks = (n + kReduceBlock - 1) / kReduceBlock;
  std::vector<T> partial(static_cast<std::size_t>(nblocks), init);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < nblocks; ++k) {
    const std::int64_t e = std::min(n, (k + 1) * kReduceBlock);
    T acc = init;
    for (std::int64_t i = k * kReduceBlock; i < e; ++i) acc = combine(acc, map(i));
    partial[static_cast<std::size_t>(k)] = acc;
  }
  T acc = init;
  for (const T& p : partial) acc = combine(acc, p);
  return acc;
}

// Exclusive prefix sum in place over counts[0..n); returns the total.
inline Index exclusive_scan(Index* counts, std::int64_t n) {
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

// Counting sort by key with atomics (the paper's "atomics instead of radix sort"):
//   1. slot[i] = atomic fetch-add on the count of key[i] (rank inside its bin);
//   2. exclusive scan of the counts gives bin_start;
//   3. perm[bin_start[key[i]] + slot[i]] = i;
//   4. each bin's (short) range is ordered by `tie` (the particle id), so the result
//      depends only on keys and ids: not on the thread interleaving of step 1, and
//      not on the order the particles came in (a restarted run sorts identically).
// keys in [0, nbins); bin_start has nbins + 1 entries; perm maps new -> old.
inline void counting_sort(const Index* key, Index n, Index nbins, Index* bin_start, Index* perm,
                          Index* slot, const Index* tie) {
  parallel_for(nbins + 1, [&](std::int64_t b) { bin_start[b] = 0; });
  parallel_for(n, [&](std::int64_t i) {
    slot[i] = std::atomic_ref<Index>(bin_start[key[i]]).fetch_add(1, std::memory_order_relaxed);
  });
  exclusive_scan(bin_start, static_cast<std::int64_t>(nbins) + 1);
  parallel_for(n, [&](std::int64_t i) { perm[bin_start[key[i]] + slot[i]] = static_cast<Index>(i); });
  parallel_for_dynamic(nbins, [&](std::int64_t b) {
    Index* first = perm + bin_start[b];
    Index* last = perm + bin_start[b + 1];
    for (Index* p = first + 1; p < last; ++p) {  // insertion sort: bins hold tens of particles
      const Index v = *p;
      const Index tv = tie[v];
      Index* q = p;
      while (q > first && tie[*(q - 1)] > tv) {
        *q = *(q - 1);
        --q;
      }
      *q = v;
    }
  });
}

// out[i] = in[perm[i]]
template <class T>
void gather(const T* in, const Index* perm, Index n, T* out) {
  parallel_for(n, [&](std::int64_t i) { out[i] = in[perm[i]]; });
}

}  // namespace riada::backend
