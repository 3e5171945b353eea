// Device memory of the CUDA backend: the subset of std::vector the solver's parts use
// (size, empty, capacity, data, resize, assign), owning one cudaMalloc block. New
// elements are zero, as in a std::vector of numbers. No host access to elements:
// data in and out goes through Cuda::upload/download/load (backend/cuda/cuda.hpp).
#pragma once

#include <cuda_runtime_api.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace riada::backend {

inline void cuda_check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw std::runtime_error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(e));
}

template <class T>
class DeviceBuffer {
 public:
  using value_type = T;

  DeviceBuffer() = default;
  explicit DeviceBuffer(std::size_t n) { resize(n); }
  DeviceBuffer(std::size_t n, const T& v) { assign(n, v); }
  explicit DeviceBuffer(const std::vector<T>& host) {  // upload
    resize(host.size());
    if (!host.empty())
      cuda_check(cudaMemcpy(p_, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice), "upload");
  }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept : p_(std::exchange(o.p_, nullptr)), n_(std::exchange(o.n_, 0)),
                                            cap_(std::exchange(o.cap_, 0)) {}
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    if (this != &o) {
      release();
      p_ = std::exchange(o.p_, nullptr), n_ = std::exchange(o.n_, 0), cap_ = std::exchange(o.cap_, 0);
    }
    return *this;
  }
  ~DeviceBuffer() { release(); }

  std::size_t size() const { return n_; }
  std::size_t capacity() const { return cap_; }
  bool empty() const { return n_ == 0; }
  T* data() { return p_; }
  const T* data() const { return p_; }

  void resize(std::size_t n) {
    if (n > cap_) {
      T* p = nullptr;
      cuda_check(cudaMalloc(reinterpret_cast<void**>(&p), n * sizeof(T)), "cudaMalloc");
      if (n_ > 0) cuda_check(cudaMemcpy(p, p_, n_ * sizeof(T), cudaMemcpyDeviceToDevice), "resize copy");
      release();
      p_ = p, cap_ = n;
    }
    if (n > n_) cuda_check(cudaMemset(p_ + n_, 0, (n - n_) * sizeof(T)), "resize zero");
    n_ = n;
  }
  // set-up time only: the values go up from the host
  void assign(std::size_t n, const T& v) {
    resize(n);
    if (n == 0) return;
    const std::vector<T> host(n, v);
    cuda_check(cudaMemcpy(p_, host.data(), n * sizeof(T), cudaMemcpyHostToDevice), "assign");
  }

 private:
  void release() noexcept {
    if (p_) cudaFree(p_);
    p_ = nullptr, n_ = 0, cap_ = 0;
  }
  T* p_ = nullptr;
  std::size_t n_ = 0, cap_ = 0;
};

}  // namespace riada::backend
