// The solver on the CUDA backend: the same definitions as cpp/src/solver.cpp,
// instantiated for backend::Cuda (backend/cuda/cuda.hpp, kernels.cuh) and every variant.
//
// nvcc takes minutes over the whole file, so CMakeLists.txt (and benchmarks/gpu_check.sh)
// compile it as six translation units in parallel: RIADA_SOLVER_PART picks one of the
// three definition files, RIADA_CUDA_DIM one dimension. An explicit instantiation
// instantiates only the members defined in its translation unit ([temp.explicit]),
// so the six objects together hold every member once. Neither macro: the whole solver.
#include "riada/backend/cuda/kernels.cuh"
#include "riada/solver_cuda.hpp"
#if !defined(RIADA_SOLVER_PART) || RIADA_SOLVER_PART == 1
#include "../solver_sequence.hpp"
#endif
#if !defined(RIADA_SOLVER_PART) || RIADA_SOLVER_PART == 2
#include "../solver_stage.hpp"
#endif
#if !defined(RIADA_SOLVER_PART) || RIADA_SOLVER_PART == 3
#include "../solver_queries.hpp"
#include "../solver_particles.hpp"
#include "../solver_open.hpp"
#endif

#define RIADA_CUDA_IF_2(...) __VA_ARGS__
#define RIADA_CUDA_IF_3(...) __VA_ARGS__
#if defined(RIADA_CUDA_DIM) && RIADA_CUDA_DIM == 2
#undef RIADA_CUDA_IF_3
#define RIADA_CUDA_IF_3(...)
#elif defined(RIADA_CUDA_DIM) && RIADA_CUDA_DIM == 3
#undef RIADA_CUDA_IF_2
#define RIADA_CUDA_IF_2(...)
#endif
#define RIADA_CUDA_CAT(a, b) a##b
#define RIADA_CUDA_IF(DIM) RIADA_CUDA_CAT(RIADA_CUDA_IF_, DIM)

namespace riada {

#define RIADA_INSTANTIATE_CUDA(DIM, KERNEL, NAME) RIADA_CUDA_IF(DIM)(template class Solver<DIM, KERNEL, backend::Cuda>;)
RIADA_FOR_EACH_VARIANT(RIADA_INSTANTIATE_CUDA)

}  // namespace riada
