// The memory and algorithm primitives of a host backend (serial or OpenMP), written
// once over the backend's execution primitive `Exec::parallel_for(_dynamic)`:
// deterministic blocked reduce, exclusive scan, counting sort by cell, gather by
// permutation, fill and copy. No physics (DESIGN.md seams). Backends derive from
// HostPrimitives<Exec>, so Serial and OpenMP give the same bits.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

#include "riada/backend/bin_sort.hpp"
#include "riada/config.hpp"

namespace riada::backend {

// [0, n) is cut into fixed blocks of kReduceBlock indices (independent of the thread
// count), each block folded in index order, and the block results combined in block
// order: the result is bit-identical for any number of threads, on any host backend.
constexpr std::int64_t kReduceBlock = 4096;

template <class Exec>
struct HostPrimitives {
  static constexpr bool host_memory = true;
  template <class T>
  using Buffer = std::vector<T>;  // host memory; views are .data() and .size()

  template <class T, class Map, class Combine>
  static T reduce(std::int64_t n, T init, Map&& map, Combine&& combine) {
    const std::int64_t nblocks = (n + kReduceBlock - 1) / kReduceBlock;
    std::vector<T> partial(static_cast<std::size_t>(nblocks), init);
    T* part = partial.data();
    Exec::parallel_for(nblocks, [&](std::int64_t k) {
      const std::int64_t e = std::min(n, (k + 1) * kReduceBlock);
      T acc = init;
      for (std::int64_t i = k * kReduceBlock; i < e; ++i) acc = combine(acc, map(i));
      part[k] = acc;
    });
    T acc = init;
    for (const T& p : partial) acc = combine(acc, p);
    return acc;
  }

  // Exclusive prefix sum in place over counts[0..n); returns the total. Integer sums:
  // any blocking gives the same result (Exec::scan_blocks picks one).
  static Index exclusive_scan(Index* counts, std::int64_t n) { return Exec::exclusive_scan_impl(counts, n); }

  // Counting sort by key with atomics (the paper's "atomics instead of radix sort"):
  //   1. slot[i] = atomic fetch-add on the count of key[i] (rank inside its bin);
  //   2. exclusive scan of the counts gives bin_start;
  //   3. perm[bin_start[key[i]] + slot[i]] = i;
  //   4. each bin's (short) range is ordered by `tie` (the particle id), so the result
  //      depends only on keys and ids: not on the thread interleaving of step 1, and
  //      not on the order the particles came in (a restarted run sorts identically).
  // keys in [0, nbins); bin_start has nbins + 1 entries; perm maps new -> old.
  static void counting_sort(const Index* key, Index n, Index nbins, Index* bin_start, Index* perm, Index* slot,
                            const Index* tie) {
    Exec::parallel_for(nbins + 1, [&](std::int64_t b) { bin_start[b] = 0; });
    Exec::parallel_for(n, [&](std::int64_t i) {
      slot[i] = std::atomic_ref<Index>(bin_start[key[i]]).fetch_add(1, std::memory_order_relaxed);
    });
    exclusive_scan(bin_start, static_cast<std::int64_t>(nbins) + 1);
    Exec::parallel_for(n, [&](std::int64_t i) { perm[bin_start[key[i]] + slot[i]] = static_cast<Index>(i); });
    Exec::parallel_for_dynamic(nbins, [&](std::int64_t b) { sort_bin_by_tie(perm + bin_start[b], perm + bin_start[b + 1], tie); });
  }

  // out[i] = in[perm[i]]
  template <class T>
  static void gather(const T* in, const Index* perm, Index n, T* out) {
    Exec::parallel_for(n, [&](std::int64_t i) { out[i] = in[perm[i]]; });
  }

  template <class T>
  static void fill(T* p, std::int64_t n, T v) {
    Exec::parallel_for(n, [&](std::int64_t i) { p[i] = v; });
  }

  template <class T>
  static void copy(const T* in, std::int64_t n, T* out) {
    std::copy(in, in + n, out);
  }

  // Host data in and out of the backend's memory (set-up, output and checkpoint
  // times only: nothing in the step loop). Host memory is the backend's: no copies.
  template <class T>
  static Buffer<T> upload(std::vector<T>&& host) {
    return std::move(host);
  }
  template <class T>
  static std::vector<T> download(const Buffer<T>& buf) {
    return buf;
  }
  template <class T>
  static T load(const T* p, std::int64_t i) {  // one value, for messages and launch sizes
    return p[i];
  }
  template <class T>
  static void store(const T* host, std::int64_t n, T* p) {  // n host values into the backend's memory at p
    std::copy(host, host + n, p);
  }
  template <class T>
  static void fetch(const T* p, std::int64_t n, T* host) {  // n values of the backend's memory at p to the host
    std::copy(p, p + n, host);
  }
};

}  // namespace riada::backend
