// riada build configuration: the host/device qualifier, the floating-point type
// and the small fixed-size vector every formula is written in.
#pragma once

#include <cmath>
#include <cstdint>

#if defined(__CUDACC__)
#define RIADA_HD __host__ __device__ inline
#define RIADA_LAMBDA [=] __host__ __device__  // a loop body any backend can launch (needs --extended-lambda)
#else
#define RIADA_HD inline
#define RIADA_LAMBDA [=]  // a loop body any backend can launch: captures views by value
#endif

namespace riada {

// The one place where the precision of the whole engine is chosen
// (CMake option RIADA_DOUBLE).
#if defined(RIADA_DOUBLE)
using Real = double;
#else
using Real = float;
#endif

using Index = std::uint32_t;

template <int Dim>
struct Vec {
  static_assert(Dim == 2 || Dim == 3, "riada supports 2D and 3D");
  Real c[Dim];

  RIADA_HD Real& operator[](int d) { return c[d]; }
  RIADA_HD const Real& operator[](int d) const { return c[d]; }

  RIADA_HD static Vec zero() {
    Vec v;
    for (int d = 0; d < Dim; ++d) v.c[d] = Real(0);
    return v;
  }
  RIADA_HD Vec& operator+=(const Vec& o) {
    for (int d = 0; d < Dim; ++d) c[d] += o.c[d];
    return *this;
  }
  RIADA_HD Vec& operator-=(const Vec& o) {
    for (int d = 0; d < Dim; ++d) c[d] -= o.c[d];
    return *this;
  }
  RIADA_HD Vec& operator*=(Real s) {
    for (int d = 0; d < Dim; ++d) c[d] *= s;
    return *this;
  }
};

template <int Dim>
RIADA_HD Vec<Dim> operator+(Vec<Dim> a, const Vec<Dim>& b) { return a += b; }
template <int Dim>
RIADA_HD Vec<Dim> operator-(Vec<Dim> a, const Vec<Dim>& b) { return a -= b; }
template <int Dim>
RIADA_HD Vec<Dim> operator*(Vec<Dim> a, Real s) { return a *= s; }
template <int Dim>
RIADA_HD Vec<Dim> operator*(Real s, Vec<Dim> a) { return a *= s; }

template <int Dim>
RIADA_HD Real dot(const Vec<Dim>& a, const Vec<Dim>& b) {
  Real s = Real(0);
  for (int d = 0; d < Dim; ++d) s += a.c[d] * b.c[d];
  return s;
}
template <int Dim>
RIADA_HD Real norm2(const Vec<Dim>& a) { return dot(a, a); }

}  // namespace riada
