// Compile-only check: every formula header (RIADA_HD) and the gather functor build
// under nvcc as device code, without any backend. CI compiles this when nvcc is on the
// machine; the solver on the CUDA backend is cpp/src/cuda/solver_cuda.cu.
#include "riada/config.hpp"
#include "riada/integrators/time_step.hpp"
#include "riada/integrators/tvd_rk3_shu_osher1988.hpp"
#include "riada/interactions/dummy_pressure.hpp"
#include "riada/interactions/fluid_rates.hpp"
#include "riada/interactions/wall_loads.hpp"
#include "riada/neighbors/cell_grid.hpp"
#include "riada/particles/fields.hpp"
#include "riada/physics/density.hpp"
#include "riada/physics/eos.hpp"
#include "riada/physics/kernels.hpp"
#include "riada/physics/viscosity.hpp"
#include "riada/physics/walls.hpp"
#include "riada/physics/xsph.hpp"

namespace nvcc_check {

template <int Dim, class Kernel>
__global__ void gather(riada::interactions::FluidRates<Dim, Kernel> f, riada::Index n) {
  const riada::Index a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a < n) f(a);
}

// dummy walls (Adami et al. 2012): the p_w pass and their wall loads
template <int Dim, class Kernel>
__global__ void dummy_pressure(riada::interactions::DummyPressure<Dim, Kernel> dw, riada::Index n) {
  const riada::Index w = blockIdx.x * blockDim.x + threadIdx.x;
  if (w < n) dw(w);
}

template <int Dim, class Kernel>
__global__ void dummy_loads(riada::interactions::DummyWallLoads<Dim, Kernel> dl, double* out, riada::Index n) {
  const riada::Index a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a < n) out[a] = dl(a).f[0];
}

__global__ void formulas(float* out) {
  using namespace riada;
  const auto eos = physics::TaitEOS::make(1000.f, 7.f, 7.f);
  const auto lj = physics::LennardJones::make(5.f, 0.0199f, 4, 2);
  const auto visc = physics::Monaghan1994::make(0.026f, 0.f, 0.01f);
  const auto clip = physics::SigmaClip::make(1000.0, 2.0, 2.0);
  const auto stage = integrators::TvdRk3Stage::of(1);
  out[0] = eos.pressure(1001.f) + eos.density(10.f) + lj.factor(1e-4f) + visc.pi_ab(-1.f, 1e-4f, 0.01f, 7.f, 1000.f) +
           clip.apply(1010.f) + stage.update(1.f, 2.f, 3.f, 1e-3f) +
           float(integrators::time_step(0.026, 7.0, 0.01, 9.81, 1.0, 0.3));
}

}  // namespace nvcc_check

template __global__ void nvcc_check::gather<2, riada::physics::WendlandC2<2>>(riada::interactions::FluidRates<2, riada::physics::WendlandC2<2>>, riada::Index);
template __global__ void nvcc_check::gather<3, riada::physics::WendlandC2<3>>(riada::interactions::FluidRates<3, riada::physics::WendlandC2<3>>, riada::Index);
template __global__ void nvcc_check::gather<2, riada::physics::CubicSpline<2>>(riada::interactions::FluidRates<2, riada::physics::CubicSpline<2>>, riada::Index);
template __global__ void nvcc_check::gather<3, riada::physics::CubicSpline<3>>(riada::interactions::FluidRates<3, riada::physics::CubicSpline<3>>, riada::Index);
template __global__ void nvcc_check::dummy_pressure<3, riada::physics::WendlandC2<3>>(riada::interactions::DummyPressure<3, riada::physics::WendlandC2<3>>, riada::Index);
template __global__ void nvcc_check::dummy_loads<3, riada::physics::WendlandC2<3>>(riada::interactions::DummyWallLoads<3, riada::physics::WendlandC2<3>>, double*, riada::Index);
