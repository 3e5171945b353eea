// The solver on the CUDA backend, as the host compiler sees it: every variant is
// instantiated once, by nvcc, in cpp/src/cuda/solver_cuda.cu; other translation units
// (the Python bindings, cpp/tests/cuda_check.cu) only call it.
#pragma once

#include "riada/backend/cuda/cuda.hpp"
#include "riada/solver.hpp"
#include "riada/variants.hpp"

namespace riada {

#define RIADA_EXTERN_CUDA(DIM, KERNEL, NAME) extern template class Solver<DIM, KERNEL, backend::Cuda>;
RIADA_FOR_EACH_VARIANT(RIADA_EXTERN_CUDA)
#undef RIADA_EXTERN_CUDA

}  // namespace riada
