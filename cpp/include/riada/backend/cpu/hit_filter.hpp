// CPU distance filter of the gather pass (host code only: backend/cpu/): from a contiguous run [b0, b0 + len) of
// sorted particles, append to hit[] the indices b != a with |r_a - r_b|^2 < supp2.
// The run's coordinates are read as contiguous vectors. With AVX-512 (a build with
// -march=native on a CPU that has it) the passing indices are packed by
// vpcompressd, 16 candidates per instruction; elsewhere a vector distance loop and a
// branch-free scalar packing. Either way the hits come out in index order, so the
// sums over them do not depend on which path was built.
// hit[] needs room for len + 16 more entries past nh.
#pragma once

#include <cstddef>

#include "riada/config.hpp"

#if defined(__AVX512F__) && !defined(RIADA_DOUBLE) && !defined(__CUDACC__)
#include <immintrin.h>
#define RIADA_HIT_FILTER_AVX512 1
#endif

namespace riada::backend::cpu {

constexpr int kFilterChunk = 64;  // candidates per distance loop (generic path)

template <int Dim>
inline int filter_hits(const Real* pos, std::size_t n, Index b0, int len, const Real* ra, Real supp2, Index a,
                       Index* hit, int nh) {
#if defined(RIADA_HIT_FILTER_AVX512)
  __m512 xa[Dim];
  const Real* x[Dim];
  for (int d = 0; d < Dim; ++d) {
    xa[d] = _mm512_set1_ps(ra[d]);
    x[d] = pos + static_cast<std::size_t>(d) * n + b0;
  }
  const __m512 s2 = _mm512_set1_ps(supp2);
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i self = _mm512_set1_epi32(static_cast<int>(a));
  for (int k = 0; k < len; k += 16) {
    const int rest = len - k;
    const __mmask16 live = rest >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << rest) - 1u);
    __m512 d2 = _mm512_setzero_ps();
    for (int d = 0; d < Dim; ++d) {
      const __m512 dx = _mm512_sub_ps(xa[d], _mm512_maskz_loadu_ps(live, x[d] + k));
      d2 = _mm512_fmadd_ps(dx, dx, d2);
    }
    const __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(b0) + k), iota);
    __mmask16 m = _mm512_mask_cmp_ps_mask(live, d2, s2, _CMP_LT_OQ);
    m = _mm512_mask_cmpneq_epi32_mask(m, idx, self);
    _mm512_storeu_si512(reinterpret_cast<void*>(hit + nh), _mm512_maskz_compress_epi32(m, idx));
    nh += __builtin_popcount(static_cast<unsigned>(m));
  }
  return nh;
#else
  for (int s = 0; s < len; s += kFilterChunk) {
    const int m = len - s < kFilterChunk ? len - s : kFilterChunk;
    Real d2[kFilterChunk];
    for (int k = 0; k < m; ++k) d2[k] = Real(0);
    for (int d = 0; d < Dim; ++d) {
      const Real* x = pos + static_cast<std::size_t>(d) * n + b0 + s;
      const Real xa = ra[d];
#pragma omp simd
      for (int k = 0; k < m; ++k) d2[k] += (xa - x[k]) * (xa - x[k]);
    }
    for (int k = 0; k < m; ++k) {  // branch-free packing
      const Index b = b0 + static_cast<Index>(s + k);
      hit[nh] = b;
      nh += (d2[k] < supp2) & (b != a);
    }
  }
  return nh;
#endif
}

}  // namespace riada::backend::cpu
