// CUDA backend (issue 19): the primitives of backend/concept.hpp as kernel launches
// and CCCL (CUB) algorithms on the default stream, over device memory
// (backend/cuda/device_buffer.hpp). The functors it launches are the shared ones of
// interactions/ and the solver's RIADA_LAMBDA loop bodies; the gather pass is the
// direct walk FluidRates::operator(), one thread per fluid particle (gather, no
// atomics). nvcc only: built by cpp/src/cuda/solver_cuda.cu.
//
// Status: compiles under nvcc 13.0 (CI); never run on a device yet (no GPU lent in
// session 11). The reductions come back to the host (dt, max |v|, energies): a few
// scalars per step.
#pragma once

#if !defined(__CUDACC__)
#error "backend/cuda/cuda.hpp is device code: compile it with nvcc"
#endif

#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>

#include <cstdint>
#include <vector>

#include "riada/backend/bin_sort.hpp"
#include "riada/backend/concept.hpp"
#include "riada/backend/cuda/device_buffer.hpp"
#include "riada/config.hpp"
#include "riada/neighbors/wall_walk.hpp"

namespace riada::backend {

namespace cuda_detail {

constexpr int kBlock = 256;

template <class F>
__global__ void for_each(std::int64_t n, F f) {
  const std::int64_t i = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}

// scratch for CUB's temporary storage, kept between calls
inline DeviceBuffer<unsigned char>& scratch(std::size_t bytes) {
  static DeviceBuffer<unsigned char> s;
  if (s.size() < bytes) s.resize(bytes);
  return s;
}

}  // namespace cuda_detail

struct Cuda {
  static constexpr const char* name = "cuda";
  template <class T>
  using Buffer = DeviceBuffer<T>;
  using Walk = neighbors::DirectWalk;  // one candidate at a time: no vector filter on the device

  template <class F>
  static void parallel_for(std::int64_t n, F f) {
    if (n <= 0) return;
    const std::int64_t blocks = (n + cuda_detail::kBlock - 1) / cuda_detail::kBlock;
    cuda_detail::for_each<<<static_cast<unsigned>(blocks), cuda_detail::kBlock>>>(n, f);
    cuda_check(cudaGetLastError(), "kernel launch");
  }
  template <class F>
  static void parallel_for_dynamic(std::int64_t n, F f) {
    parallel_for(n, f);  // the GPU's scheduler balances the blocks
  }

  // CUB's reduction of map(i): deterministic run to run on one device (a fixed tree
  // for a given n). map is called once per index (some maps also write, e.g. alpha).
  template <class T, class Map, class Combine>
  static T reduce(std::int64_t n, T init, Map map, Combine combine) {
    if (n <= 0) return init;
    auto in = thrust::make_transform_iterator(thrust::counting_iterator<std::int64_t>(0), map);
    DeviceBuffer<T> out(1);
    std::size_t bytes = 0;
    cuda_check(cub::DeviceReduce::Reduce(nullptr, bytes, in, out.data(), n, combine, init), "reduce (size)");
    auto& tmp = cuda_detail::scratch(bytes);
    cuda_check(cub::DeviceReduce::Reduce(tmp.data(), bytes, in, out.data(), n, combine, init), "reduce");
    return load(out.data(), 0);
  }

  static Index exclusive_scan(Index* counts, std::int64_t n) {
    if (n <= 0) return 0;
    const Index last = load(counts, n - 1);
    std::size_t bytes = 0;
    cuda_check(cub::DeviceScan::ExclusiveSum(nullptr, bytes, counts, n), "scan (size)");
    auto& tmp = cuda_detail::scratch(bytes);
    cuda_check(cub::DeviceScan::ExclusiveSum(tmp.data(), bytes, counts, n), "scan");
    return load(counts, n - 1) + last;
  }

  // Counting sort by key with atomics, as the host backends (backend/host_primitives.hpp):
  // slots by atomicAdd, bin starts by scan, scatter, then each bin ordered by `tie`.
  static void counting_sort(const Index* key, Index n, Index nbins, Index* bin_start, Index* perm, Index* slot,
                            const Index* tie) {
    fill(bin_start, static_cast<std::int64_t>(nbins) + 1, Index(0));
    parallel_for(n, [=] __device__(std::int64_t i) { slot[i] = atomicAdd(bin_start + key[i], Index(1)); });
    exclusive_scan(bin_start, static_cast<std::int64_t>(nbins) + 1);
    parallel_for(n, [=] __device__(std::int64_t i) { perm[bin_start[key[i]] + slot[i]] = static_cast<Index>(i); });
    parallel_for(nbins, [=] __device__(std::int64_t b) { sort_bin_by_tie(perm + bin_start[b], perm + bin_start[b + 1], tie); });
  }

  template <class T>
  static void gather(const T* in, const Index* perm, Index n, T* out) {
    parallel_for(n, [=] __device__(std::int64_t i) { out[i] = in[perm[i]]; });
  }
  template <class T>
  static void fill(T* p, std::int64_t n, T v) {
    parallel_for(n, [=] __device__(std::int64_t i) { p[i] = v; });
  }
  template <class T>
  static void copy(const T* in, std::int64_t n, T* out) {
    if (n > 0) cuda_check(cudaMemcpy(out, in, n * sizeof(T), cudaMemcpyDeviceToDevice), "copy");
  }

  template <class T>
  static Buffer<T> upload(std::vector<T>&& host) {
    return Buffer<T>(host);
  }
  template <class T>
  static std::vector<T> download(const Buffer<T>& buf) {
    std::vector<T> host(buf.size());
    if (!host.empty())
      cuda_check(cudaMemcpy(host.data(), buf.data(), host.size() * sizeof(T), cudaMemcpyDeviceToHost), "download");
    return host;
  }
  template <class T>
  static T load(const T* p, std::int64_t i) {
    T v;
    cuda_check(cudaMemcpy(&v, p + i, sizeof(T), cudaMemcpyDeviceToHost), "load");
    return v;
  }

  // the gather pass: the direct walk, one thread per fluid particle (`walk` is the
  // host backends' choice; the device has one walk)
  template <class Rates>
  static void gather_rates(const Rates& f, Index n, GatherWalk) {
    parallel_for(n, [=] __device__(std::int64_t a) { f(static_cast<Index>(a)); });
  }
};

static_assert(Backend<Cuda>);

}  // namespace riada::backend
