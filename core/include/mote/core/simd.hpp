// SIMD types of the CPU pair loops: std::experimental::simd (GCC 12) at the native width of the
// build machine for Real, and the few helpers the physics formulas need so that one templated
// formula serves both the scalar path and the SIMD path. Host only: never included under nvcc.
#pragma once
#if defined(__CUDACC__) || defined(__HIPCC__)
#error "mote/core/simd.hpp is a CPU header"
#endif
// GCC 12's AVX-512 intrinsics header self-initialises a dummy operand (`__m512d __Y = __Y;` in
// _mm512_sqrt_pd and others), which -Wmaybe-uninitialized reports at every inlined use on
// AVX-512 machines (GCC bug 105593, fixed in GCC 13). The diagnostic state follows the location
// of the warning, inside the header, so it is silenced for the header's text alone: the
// intrinsics are included here, first, between push and pop.
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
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

}  // namespace mote
