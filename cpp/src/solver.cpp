// The solver's definitions, instantiated for every variant and host backend
// (variants.hpp). The device backend instantiates the same files in
// cpp/src/cuda/solver_cuda.cu.
#include "riada/solver.hpp"
#include "riada/variants.hpp"
#include "solver_sequence.hpp"
#include "solver_stage.hpp"
#include "solver_queries.hpp"
#include "solver_particles.hpp"
#include "solver_open.hpp"

namespace riada {

#define RIADA_INSTANTIATE(DIM, KERNEL, NAME, BACKEND) template class Solver<DIM, KERNEL, BACKEND>;
#define RIADA_INSTANTIATE_BACKEND(BACKEND, NAME) RIADA_FOR_EACH_VARIANT(RIADA_INSTANTIATE, BACKEND)
RIADA_FOR_EACH_BACKEND(RIADA_INSTANTIATE_BACKEND)

}  // namespace riada
