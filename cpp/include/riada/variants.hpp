// The compile-time variants of the engine, listed once: dimension x kernel, and the
// backends each is built for. Everything else (viscosity model, density treatment,
// XSPH, U_corr, wall model) is a runtime switch.
#pragma once

#include "riada/backend/openmp.hpp"
#include "riada/backend/serial.hpp"
#include "riada/physics/kernels.hpp"

// X(dim, kernel, name [, extra...]): the extra arguments are passed on to X
#define RIADA_FOR_EACH_VARIANT(X, ...)                                            \
  X(2, riada::physics::WendlandC2<2>, 2D_wendland_c2 __VA_OPT__(, ) __VA_ARGS__)  \
  X(3, riada::physics::WendlandC2<3>, 3D_wendland_c2 __VA_OPT__(, ) __VA_ARGS__)  \
  X(2, riada::physics::CubicSpline<2>, 2D_cubic_spline __VA_OPT__(, ) __VA_ARGS__) \
  X(3, riada::physics::CubicSpline<3>, 3D_cubic_spline __VA_OPT__(, ) __VA_ARGS__)

// X(backend type, name): the host backends (backend/concept.hpp), instantiated by the
// host compiler in cpp/src/solver.cpp; the Python module has one submodule of Solver
// classes per name (riada._core.<name>)
#define RIADA_FOR_EACH_BACKEND(X) X(riada::backend::OpenMP, openmp) X(riada::backend::Serial, serial)
// The device backends of this build: instantiated by nvcc (cpp/src/cuda/solver_cuda.cu,
// CMake option RIADA_CUDA), seen by the host compiler through riada/solver_cuda.hpp
#if defined(RIADA_HAVE_CUDA)
#define RIADA_FOR_EACH_DEVICE_BACKEND(X) X(riada::backend::Cuda, cuda)
#else
#define RIADA_FOR_EACH_DEVICE_BACKEND(X)
#endif
