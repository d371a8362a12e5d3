// Basic scalar types and portability macros shared by every layer of Mote.
// Real is the working precision of particle fields (double unless built with MOTE_USE_FLOAT).
#pragma once
#include <cstddef>
#include <cstdint>

#if defined(__CUDACC__) || defined(__HIPCC__)
#define MOTE_HOST_DEVICE __host__ __device__
#define MOTE_INLINE __host__ __device__ inline
#elif defined(__GNUC__)
#define MOTE_HOST_DEVICE
// Pair-loop helpers must inline into the loops (GCC otherwise keeps the SIMD kernel helpers out
// of line, which cost 13 % of the instructions of a step).
#define MOTE_INLINE inline __attribute__((always_inline))
#else
#define MOTE_HOST_DEVICE
#define MOTE_INLINE inline
#endif

namespace mote {

#ifdef MOTE_USE_FLOAT
using Real = float;
#else
using Real = double;
#endif

using Index = std::int64_t;   // particle counts and offsets
using LocalIndex = std::uint32_t;  // neighbour indices inside one domain

}  // namespace mote
