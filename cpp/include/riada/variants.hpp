// The compile-time variants of the engine, listed once: dimension x kernel.
// Everything else (viscosity model, density treatment, XSPH, U_corr) is a runtime switch.
#pragma once

#include "riada/physics/kernels.hpp"

#define RIADA_FOR_EACH_VARIANT(X)                   \
  X(2, riada::physics::WendlandC2<2>, 2D_wendland_c2)  \
  X(3, riada::physics::WendlandC2<3>, 3D_wendland_c2)  \
  X(2, riada::physics::CubicSpline<2>, 2D_cubic_spline) \
  X(3, riada::physics::CubicSpline<3>, 3D_cubic_spline)
