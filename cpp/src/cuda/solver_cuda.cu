// The solver on the CUDA backend: the same definitions as cpp/src/solver.cpp,
// instantiated for backend::Cuda (backend/cuda/cuda.hpp) and every variant.
#include "riada/backend/cuda/cuda.hpp"
#include "riada/solver.hpp"
#include "riada/variants.hpp"
#include "../solver_sequence.hpp"
#include "../solver_stage.hpp"
#include "../solver_queries.hpp"

namespace riada {

#define RIADA_INSTANTIATE_CUDA(DIM, KERNEL, NAME) template class Solver<DIM, KERNEL, backend::Cuda>;
RIADA_FOR_EACH_VARIANT(RIADA_INSTANTIATE_CUDA)

}  // namespace riada
