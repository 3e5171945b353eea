// What the CUDA runtime sees on this machine (riada info, run.json, the clear error
// when a case asks for cuda where there is no device). Host code over the runtime API:
// a machine without a driver or a GPU gets an empty list, not an exception.
#include <cuda_runtime_api.h>

#include <string>

#include "riada/backend/cuda/cuda.hpp"

namespace riada::backend {

std::string cuda_unavailable() {
  int n = 0;
  const cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess) {
    cudaGetLastError();  // clear the error state for later calls
    std::string why = cudaGetErrorString(e);
    if (e == cudaErrorNoDevice) why = "no CUDA-capable device on this machine";
    if (e == cudaErrorInsufficientDriver)
      why = "no NVIDIA driver on this machine, or one older than CUDA runtime " + std::to_string(CUDART_VERSION / 1000) +
            "." + std::to_string(CUDART_VERSION % 1000 / 10);
    return "no usable CUDA device: " + why + " (" + cudaGetErrorName(e) + ")";
  }
  if (n == 0) return "the CUDA runtime found no device";
  return "";
}

std::vector<CudaDevice> cuda_devices() {
  std::vector<CudaDevice> out;
  if (!cuda_unavailable().empty()) return out;
  int n = 0;
  cudaGetDeviceCount(&n);
  for (int i = 0; i < n; ++i) {
    cudaDeviceProp prop{};
    if (cudaGetDeviceProperties(&prop, i) != cudaSuccess) continue;
    std::size_t free_b = 0, total_b = prop.totalGlobalMem;
    int current = 0;
    cudaGetDevice(&current);
    if (cudaSetDevice(i) == cudaSuccess) cudaMemGetInfo(&free_b, &total_b);
    cudaSetDevice(current);
    out.push_back({i, prop.name, total_b, free_b, prop.major, prop.minor});
  }
  return out;
}

}  // namespace riada::backend
