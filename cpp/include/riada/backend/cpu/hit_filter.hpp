// CPU distance filter of the gather pass (host code only: backend/cpu/): from a contiguous run [b0, b0 + len) of
// sorted particles, append to hit[] the indices b != a with |r_a - r_b|^2 < supp2.
// The run's coordinates are read as contiguous vectors. With AVX-512 (a build with
// -march=native on a CPU that has it) the passing indices are packed by
// vpcompressd, 16 candidates per instruction; with AVX2 + FMA (and no AVX-512), 8 at
// a time by a permutation from a 256-entry table (vpermd, the "left-pack"); elsewhere
// a vector distance loop and a branch-free scalar packing. The vector paths form
// d2 = fma(dz, dz, fma(dy, dy, dx * dx)), as the generic loop does where the compiler
// contracts it (an FMA target, GCC's default -ffp-contract=fast), and the hits come
// out in index order: on one target the hit list, and the sums over it, do not depend
// on the path (the znver3 states of tests/regression, stored from the generic path,
// hold bit for bit on the AVX2 one).
// hit[] needs room for len + 16 more entries past nh.
#pragma once

#include <cstddef>
#include <cstdint>

#include "riada/config.hpp"

#if defined(__AVX512F__) && !defined(RIADA_DOUBLE) && !defined(__CUDACC__)
#include <immintrin.h>
#define RIADA_HIT_FILTER_AVX512 1
#elif defined(__AVX2__) && defined(__FMA__) && !defined(RIADA_DOUBLE) && !defined(__CUDACC__)
#include <immintrin.h>
#define RIADA_HIT_FILTER_AVX2 1
#endif

namespace riada::backend::cpu {

constexpr int kFilterChunk = 64;  // candidates per distance loop (generic path)

#if defined(RIADA_HIT_FILTER_AVX2)
// For each 8-bit mask m, the lanes whose bit is set, in increasing order, then zeros:
// the permutation that packs an 8-lane vector's passing lanes to the front
struct PackTable {
  std::uint8_t lane[256][8];
};
constexpr PackTable make_pack_table() {
  PackTable t{};
  for (int m = 0; m < 256; ++m)
    for (int b = 0, k = 0; b < 8; ++b)
      if ((m >> b) & 1) t.lane[m][k++] = static_cast<std::uint8_t>(b);
  return t;
}
inline constexpr PackTable kPackTable = make_pack_table();
#endif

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
#elif defined(RIADA_HIT_FILTER_AVX2)
  __m256 xa[Dim];
  const Real* x[Dim];
  for (int d = 0; d < Dim; ++d) {
    xa[d] = _mm256_set1_ps(ra[d]);
    x[d] = pos + static_cast<std::size_t>(d) * n + b0;
  }
  const __m256 s2 = _mm256_set1_ps(supp2);
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i self = _mm256_set1_epi32(static_cast<int>(a));
  for (int k = 0; k < len; k += 8) {
    const int rest = len - k;
    const __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(rest), iota);  // lanes k + j < len
    __m256 d2 = _mm256_setzero_ps();
    for (int d = 0; d < Dim; ++d) {
      const __m256 xb = rest >= 8 ? _mm256_loadu_ps(x[d] + k) : _mm256_maskload_ps(x[d] + k, live);
      const __m256 dx = _mm256_sub_ps(xa[d], xb);
      d2 = _mm256_fmadd_ps(dx, dx, d2);
    }
    const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(b0) + k), iota);
    const __m256i keep = _mm256_andnot_si256(_mm256_cmpeq_epi32(idx, self),
                                             _mm256_and_si256(live, _mm256_castps_si256(_mm256_cmp_ps(d2, s2, _CMP_LT_OQ))));
    const int m = _mm256_movemask_ps(_mm256_castsi256_ps(keep));
    const __m256i lanes = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kPackTable.lane[m])));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(hit + nh), _mm256_permutevar8x32_epi32(idx, lanes));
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
