// Device code of the CUDA backend: the definitions of the launching members that
// backend/cuda/cuda.hpp declares. nvcc only (cpp/src/cuda/solver_cuda.cu).
#pragma once

#if !defined(__CUDACC__)
#error "backend/cuda/kernels.cuh is device code: compile it with nvcc"
#endif

#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>

#include "riada/backend/bin_sort.hpp"
#include "riada/backend/cuda/cuda.hpp"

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

// where a reduction leaves its result, kept between calls: a cudaMalloc/cudaFree per
// reduction would synchronise the device several times a step (cudaMalloc'd memory
// is aligned for any T)
template <class T>
T* result_slot() {
  static DeviceBuffer<unsigned char> s;
  if (s.size() < sizeof(T)) s.resize(sizeof(T));
  return reinterpret_cast<T*>(s.data());
}

}  // namespace cuda_detail

template <class F>
void Cuda::parallel_for(std::int64_t n, F f) {
  if (n <= 0) return;
  const std::int64_t blocks = (n + cuda_detail::kBlock - 1) / cuda_detail::kBlock;
  cuda_detail::for_each<<<static_cast<unsigned>(blocks), cuda_detail::kBlock>>>(n, f);
  cuda_check(cudaGetLastError(), "kernel launch");
}

template <class F>
void Cuda::parallel_for_dynamic(std::int64_t n, F f) {
  parallel_for(n, f);  // the GPU's scheduler balances the blocks
}

template <class T, class Map, class Combine>
T Cuda::reduce(std::int64_t n, T init, Map map, Combine combine) {
  if (n <= 0) return init;
  auto in = thrust::make_transform_iterator(thrust::counting_iterator<std::int64_t>(0), map);
  T* out = cuda_detail::result_slot<T>();
  std::size_t bytes = 0;
  cuda_check(cub::DeviceReduce::Reduce(nullptr, bytes, in, out, n, combine, init), "reduce (size)");
  auto& tmp = cuda_detail::scratch(bytes);
  cuda_check(cub::DeviceReduce::Reduce(tmp.data(), bytes, in, out, n, combine, init), "reduce");
  return load(out, 0);
}

inline Index Cuda::exclusive_scan(Index* counts, std::int64_t n) {
  if (n <= 0) return 0;
  const Index last = load(counts, n - 1);
  std::size_t bytes = 0;
  cuda_check(cub::DeviceScan::ExclusiveSum(nullptr, bytes, counts, n), "scan (size)");
  auto& tmp = cuda_detail::scratch(bytes);
  cuda_check(cub::DeviceScan::ExclusiveSum(tmp.data(), bytes, counts, n), "scan");
  return load(counts, n - 1) + last;
}

// slots by atomicAdd, bin starts by scan, scatter, then each bin ordered by `tie`
inline void Cuda::counting_sort(const Index* key, Index n, Index nbins, Index* bin_start, Index* perm, Index* slot,
                                const Index* tie) {
  fill(bin_start, static_cast<std::int64_t>(nbins) + 1, Index(0));
  parallel_for(n, [=] __device__(std::int64_t i) { slot[i] = atomicAdd(bin_start + key[i], Index(1)); });
  exclusive_scan(bin_start, static_cast<std::int64_t>(nbins) + 1);
  parallel_for(n, [=] __device__(std::int64_t i) { perm[bin_start[key[i]] + slot[i]] = static_cast<Index>(i); });
  parallel_for(nbins, [=] __device__(std::int64_t b) { sort_bin_by_tie(perm + bin_start[b], perm + bin_start[b + 1], tie); });
}

template <class T>
void Cuda::gather(const T* in, const Index* perm, Index n, T* out) {
  parallel_for(n, [=] __device__(std::int64_t i) { out[i] = in[perm[i]]; });
}

template <class T>
void Cuda::fill(T* p, std::int64_t n, T v) {
  parallel_for(n, [=] __device__(std::int64_t i) { p[i] = v; });
}

template <class Rates>
void Cuda::gather_rates(const Rates& f, Index n, GatherWalk) {
  parallel_for(n, [=] __device__(std::int64_t a) { f(static_cast<Index>(a)); });
}

}  // namespace riada::backend
