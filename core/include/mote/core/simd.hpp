// SIMD types of the CPU pair loops: std::experimental::simd (GCC 12) at the native width of the
// build machine for Real, and the few helpers the physics formulas need so that one templated
// formula serves both the scalar path and the SIMD path. Host only: never included under nvcc.
#pragma once
#if defined(__CUDACC__) || defined(__HIPCC__)
#error "mote/core/simd.hpp is a CPU header"
#endif
// GCC 12's AVX-512 intrinsics header self-initialises a dummy operand (`__m512d __Y = __Y;` in
// _mm512_sqrt_pd, _mm512_unpacklo_pd and others), which -Wmaybe-uninitialized or -Wuninitialized
// reports at every inlined use on AVX-512 machines (GCC bug 105593, fixed in GCC 13). The
// diagnostic state follows the location of the warning, inside the header, so both are silenced
// for the header's text alone: the intrinsics are included here, first, between push and pop.
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
#include <cstddef>
#include <experimental/simd>

#include "mote/core/types.hpp"

namespace mote {
namespace stdx = std::experimental;

using RealV = stdx::native_simd<Real>;
inline constexpr int simd_width = static_cast<int>(RealV::size());

namespace detail {
// max(x, 0), lane by lane.
template <class T, class Abi>
MOTE_INLINE stdx::simd<T, Abi> pos0(const stdx::simd<T, Abi>& x) {
  return stdx::max(x, stdx::simd<T, Abi>(T(0)));
}
}  // namespace detail

MOTE_INLINE RealV load_aligned(const Real* p) { return RealV(p, stdx::vector_aligned); }

// Gathers 8 neighbour records into slot-major rows: out[j * ld + l] = rec[l][j] for slots
// j < nrows (at most 8) and the 8 records l, with 8 unaligned loads, a 3-stage 8x8 transpose in
// registers and aligned stores (out and ld keep every row 64-byte aligned). Pure data movement,
// so the pair loops get the same bits as by copying slot by slot. AVX-512 double builds only
// (MOTE_HAVE_TRANSPOSE8); the pair loops copy slot by slot otherwise.
#if defined(__AVX512F__) && !defined(MOTE_USE_FLOAT)
#define MOTE_HAVE_TRANSPOSE8 1
MOTE_INLINE void transpose8_rows(const Real* const rec[8], int nrows, Real* out, std::size_t ld) {
  __m512d t[8], u[8];
  for (int l = 0; l < 8; l += 2) {
    const __m512d r0 = _mm512_loadu_pd(rec[l]), r1 = _mm512_loadu_pd(rec[l + 1]);
    t[l] = _mm512_unpacklo_pd(r0, r1);      // r0[0] r1[0] r0[2] r1[2] ...
    t[l + 1] = _mm512_unpackhi_pd(r0, r1);  // r0[1] r1[1] r0[3] r1[3] ...
  }
  const __m512i lo2 = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi2 = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  for (int q = 0; q < 2; ++q) {  // records 4q .. 4q + 3
    const int b = 4 * q;
    u[b + 0] = _mm512_permutex2var_pd(t[b], lo2, t[b + 2]);      // slots 0, 4
    u[b + 2] = _mm512_permutex2var_pd(t[b], hi2, t[b + 2]);      // slots 2, 6
    u[b + 1] = _mm512_permutex2var_pd(t[b + 1], lo2, t[b + 3]);  // slots 1, 5
    u[b + 3] = _mm512_permutex2var_pd(t[b + 1], hi2, t[b + 3]);  // slots 3, 7
  }
  const __m512i lo4 = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), hi4 = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  for (int j = 0; j < 4; ++j) {
    if (j < nrows) _mm512_store_pd(out + j * ld, _mm512_permutex2var_pd(u[j], lo4, u[j + 4]));
    if (j + 4 < nrows) _mm512_store_pd(out + (j + 4) * ld, _mm512_permutex2var_pd(u[j], hi4, u[j + 4]));
  }
}

// The four slots of eight 4-slot records (rec[l][0 .. 3], any alignment) as four registers:
// lane l of out[s] is rec[l][s]. Eight 256-bit loads and eight shuffles, where four hardware
// gathers would touch four cache lines per record; pure data movement again.
MOTE_INLINE void transpose8x4(const Real* const rec[8], __m512d out[4]) {
  __m512d z[4];  // z[l]: record l in the low half, record l + 4 in the high half
  for (int l = 0; l < 4; ++l)
    z[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(rec[l])), _mm256_loadu_pd(rec[l + 4]), 1);
  const __m512d t0 = _mm512_unpacklo_pd(z[0], z[1]);  // r0[0] r1[0] r0[2] r1[2] | r4[0] r5[0] r4[2] r5[2]
  const __m512d t1 = _mm512_unpackhi_pd(z[0], z[1]);  // the same for slots 1 and 3
  const __m512d t2 = _mm512_unpacklo_pd(z[2], z[3]);  // r2[0] r3[0] r2[2] r3[2] | r6[0] r7[0] r6[2] r7[2]
  const __m512d t3 = _mm512_unpackhi_pd(z[2], z[3]);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  out[0] = _mm512_permutex2var_pd(t0, lo, t2);
  out[2] = _mm512_permutex2var_pd(t0, hi, t2);
  out[1] = _mm512_permutex2var_pd(t1, lo, t3);
  out[3] = _mm512_permutex2var_pd(t1, hi, t3);
}
#elif defined(__AVX__) && !defined(MOTE_USE_FLOAT)
// The AVX(2) counterparts at 4 lanes: 4x4 blocks of records transposed in registers by two
// unpacks and two lane swaps, where GCC otherwise copies slot by slot with one scalar load and
// insert per value. Pure data movement, the same bits as the slot copies.
#define MOTE_HAVE_TRANSPOSE4 1
// The four slots s0 .. s0 + 3 of the four records rec[l] (any alignment; the slots must lie
// within each record) as four registers: lane l of out[s] is rec[l][s0 + s].
MOTE_INLINE void transpose4x4(const Real* const rec[4], int s0, __m256d out[4]) {
  const __m256d r0 = _mm256_loadu_pd(rec[0] + s0), r1 = _mm256_loadu_pd(rec[1] + s0);
  const __m256d r2 = _mm256_loadu_pd(rec[2] + s0), r3 = _mm256_loadu_pd(rec[3] + s0);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // r0[0] r1[0] r0[2] r1[2]
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // r0[1] r1[1] r0[3] r1[3]
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);  // r2[0] r3[0] r2[2] r3[2]
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);  // r2[1] r3[1] r2[3] r3[3]
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Gathers 4 neighbour records into slot-major rows: out[j * ld + l] = rec[l][j] for the slots
// j < nrows and the 4 records l; the records are read in blocks of 4 slots, so each must hold
// nrows rounded up to 4 slots. out and ld keep every row 32-byte aligned.
MOTE_INLINE void transpose4_rows(const Real* const rec[4], int nrows, Real* out, std::size_t ld) {
  for (int j0 = 0; j0 < nrows; j0 += 4) {
    __m256d t[4];
    transpose4x4(rec, j0, t);
    for (int s = 0; s < 4 && j0 + s < nrows; ++s) _mm256_store_pd(out + (j0 + s) * ld, t[s]);
  }
}
#endif

}  // namespace mote
