// The parallel patterns of Mote's kernel layer: parallel_for, parallel_reduce and parallel_scan over
// an index range, run on the backend of an ExecutionSpace. Every launch carries a label and is timed.
// Reductions and scans work on fixed-size blocks combined in block order, so their results are
// bit-identical for every backend and thread count.
#pragma once
#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "mote/backends/build_config.hpp"
#include "mote/backends/serial.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/profiler.hpp"
#include "mote/core/types.hpp"
#if MOTE_HAVE_OPENMP
#include "mote/backends/openmp.hpp"
#endif
#if MOTE_HAVE_THREADS
#include "mote/backends/thread_pool.hpp"
#endif

namespace mote {

// Reduction operations: identity and join (Kokkos-like reducers).
template <class T>
struct Sum {
  using value_type = T;
  static T identity() { return T(0); }
  static void join(T& a, const T& b) { a += b; }
};
template <class T>
struct Min {
  using value_type = T;
  static T identity() { return std::numeric_limits<T>::max(); }
  static void join(T& a, const T& b) { a = b < a ? b : a; }
};
template <class T>
struct Max {
  using value_type = T;
  static T identity() { return std::numeric_limits<T>::lowest(); }
  static void join(T& a, const T& b) { a = a < b ? b : a; }
};

namespace detail {

// Block size of reductions and scans: fixed, so partial sums never depend on the thread count.
inline constexpr std::size_t reduce_block = 1024;

// Runs body(chunk) for chunk in [0, nchunks) on the space's backend.
template <class Body>
void run_chunks(const ExecutionSpace& ex, std::size_t nchunks, const Body& body) {
  switch (ex.backend()) {
#if MOTE_HAVE_THREADS
    case Backend::Threads:
      ex.pool()->run(nchunks, body);
      return;
#endif
#if MOTE_HAVE_OPENMP
    case Backend::OpenMP:
      backends::OpenMPRunner::run(nchunks, ex.concurrency(), body);
      return;
#endif
    default:
      backends::SerialRunner::run(nchunks, body);
      return;
  }
}

inline std::size_t for_chunk(const ExecutionSpace& ex, std::size_t n) {
  if (ex.concurrency() <= 1) return n == 0 ? 1 : n;
  std::size_t c = n / (static_cast<std::size_t>(ex.concurrency()) * 16);
  return std::max<std::size_t>(c, 32);
}

}  // namespace detail

// f(i) for i in [0, n).
template <class F>
void parallel_for(const ExecutionSpace& ex, const char* label, std::size_t n, const F& f) {
  ScopedTimer timer(ex.profiler(), label);
  if (n == 0) return;
  const std::size_t chunk = detail::for_chunk(ex, n);
  const std::size_t nchunks = (n + chunk - 1) / chunk;
  detail::run_chunks(ex, nchunks, [&](std::size_t c) {
    const std::size_t b = c * chunk, e = std::min(n, b + chunk);
    for (std::size_t i = b; i < e; ++i) f(i);
  });
}

// Reduces f(i, acc) over [0, n) with the reducer Op (Sum, Min, Max) and returns the result.
template <class Op, class F>
typename Op::value_type parallel_reduce(const ExecutionSpace& ex, const char* label, std::size_t n,
                                        const F& f, Op = Op{}) {
  using T = typename Op::value_type;
  ScopedTimer timer(ex.profiler(), label);
  const std::size_t nb = (n + detail::reduce_block - 1) / detail::reduce_block;
  std::vector<T> partial(nb, Op::identity());
  detail::run_chunks(ex, nb, [&](std::size_t blk) {
    T acc = Op::identity();
    const std::size_t b = blk * detail::reduce_block, e = std::min(n, b + detail::reduce_block);
    for (std::size_t i = b; i < e; ++i) f(i, acc);
    partial[blk] = acc;
  });
  T result = Op::identity();
  for (const T& p : partial) Op::join(result, p);
  return result;
}

// Exclusive prefix scan in the Kokkos form: f(i, partial, final) adds element i's contribution to
// partial; when final is true, partial holds the exclusive prefix before that addition.
// Returns the total.
template <class T, class F>
T parallel_scan(const ExecutionSpace& ex, const char* label, std::size_t n, const F& f) {
  ScopedTimer timer(ex.profiler(), label);
  const std::size_t nb = (n + detail::reduce_block - 1) / detail::reduce_block;
  std::vector<T> offset(nb + 1, T(0));
  detail::run_chunks(ex, nb, [&](std::size_t blk) {
    T acc = T(0);
    const std::size_t b = blk * detail::reduce_block, e = std::min(n, b + detail::reduce_block);
    for (std::size_t i = b; i < e; ++i) f(i, acc, false);
    offset[blk + 1] = acc;
  });
  for (std::size_t blk = 0; blk < nb; ++blk) offset[blk + 1] += offset[blk];
  detail::run_chunks(ex, nb, [&](std::size_t blk) {
    T acc = offset[blk];
    const std::size_t b = blk * detail::reduce_block, e = std::min(n, b + detail::reduce_block);
    for (std::size_t i = b; i < e; ++i) f(i, acc, true);
  });
  return offset[nb];
}

}  // namespace mote
