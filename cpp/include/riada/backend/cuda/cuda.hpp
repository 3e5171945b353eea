// CUDA backend (issue 19): the primitives of backend/concept.hpp as kernel launches
// and CCCL (CUB) algorithms on the default stream, over device memory
// (backend/cuda/device_buffer.hpp). The functors it launches are the shared ones of
// interactions/ and the solver's RIADA_LAMBDA loop bodies; the gather pass is the
// direct walk FluidRates::operator(), one thread per fluid particle (gather, no
// atomics).
//
// This header is plain C++ over the CUDA runtime API, so that a host compiler can see
// Solver<..., Cuda> (its layout, its inline members): the Python bindings are compiled
// by the host compiler and call the solver that cpp/src/cuda/solver_cuda.cu
// instantiates. The launching members are only declared here; their definitions are
// device code, in backend/cuda/kernels.cuh, which only nvcc includes.
//
// Status: compiles under nvcc 13.0 (CI); never run on a device yet (no GPU lent in
// sessions 11 and 12). The reductions come back to the host (dt, max |v|, energies): a
// few scalars per step.
#pragma once

#include <cuda_runtime_api.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "riada/backend/concept.hpp"
#include "riada/backend/cuda/device_buffer.hpp"
#include "riada/config.hpp"
#include "riada/neighbors/wall_walk.hpp"

namespace riada::backend {

struct Cuda {
  static constexpr const char* name = "cuda";
  static constexpr bool host_memory = false;  // views into Python are copies
  template <class T>
  using Buffer = DeviceBuffer<T>;
  using Walk = neighbors::DirectWalk;  // one candidate at a time: no vector filter on the device

  // ---- device code: defined in backend/cuda/kernels.cuh (nvcc) ----
  template <class F>
  static void parallel_for(std::int64_t n, F f);
  template <class F>
  static void parallel_for_dynamic(std::int64_t n, F f);
  // CUB's reduction of map(i): deterministic run to run on one device (a fixed tree
  // for a given n). map is called once per index (some maps also write, e.g. alpha).
  template <class T, class Map, class Combine>
  static T reduce(std::int64_t n, T init, Map map, Combine combine);
  static Index exclusive_scan(Index* counts, std::int64_t n);
  // Counting sort by key with atomics, as the host backends (backend/host_primitives.hpp)
  static void counting_sort(const Index* key, Index n, Index nbins, Index* bin_start, Index* perm, Index* slot,
                            const Index* tie);
  template <class T>
  static void gather(const T* in, const Index* perm, Index n, T* out);
  template <class T>
  static void fill(T* p, std::int64_t n, T v);
  // the gather pass: the direct walk, one thread per fluid particle (`walk` is the
  // host backends' choice; the device has one walk)
  template <class Rates>
  static void gather_rates(const Rates& f, Index n, GatherWalk walk);

  // ---- transfers: runtime API calls, host code ----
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
  template <class T>
  static void store(const T* host, std::int64_t n, T* p) {
    if (n > 0) cuda_check(cudaMemcpy(p, host, n * sizeof(T), cudaMemcpyHostToDevice), "store");
  }
  template <class T>
  static void fetch(const T* p, std::int64_t n, T* host) {
    if (n > 0) cuda_check(cudaMemcpy(host, p, n * sizeof(T), cudaMemcpyDeviceToHost), "fetch");
  }
};

static_assert(Backend<Cuda>);

// The devices the CUDA runtime sees here (none without a driver or a GPU: no error)
struct CudaDevice {
  int index;
  std::string name;
  std::size_t memory_total, memory_free;
  int major, minor;  // compute capability
};
std::vector<CudaDevice> cuda_devices();
// Why no device can be used, or "" when device 0 can (the runtime's own words)
std::string cuda_unavailable();

}  // namespace riada::backend
