// The device API emulated on the host (CMake option MOTE_DEVICE_EMULATION, with the CUDA backend
// off): "device" memory is host memory, device::parallel_for a loop on the host (device_for.hpp:
// in index order, reversed, or over threads for a race detector), and
// the patterns (sort, scan, reductions) and the Morton reordering the host's own (the CUDA versions
// are tested against those on a GPU, tests/test_device.cpp). The device neighbour list is the
// device's own algorithm (backends/src/device_neighbours.cpp) over these patterns, so it is tested
// against the host's list here too. What it checks where no GPU is: the device step's logic
// (physics/src/device_solver.cpp) — which loop runs on which arrays, in which order, and when the
// fields travel — with the same tests a GPU runs. It measures nothing.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "mote/backends/device.hpp"
#include "mote/backends/device_fields.hpp"
#include "mote/backends/device_for.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/neighbours.hpp"

namespace mote::device {

bool built() { return true; }
int count() { return 1; }
std::string why() {
  return "host emulation of the device backend (MOTE_DEVICE_EMULATION): device arrays in host memory, loops on the host";
}

// Exactly the bytes asked for, aligned as a GPU's allocator aligns: no rounding up, so that an
// AddressSanitizer build (scripts/memory_ub_check.sh) reports a loop that reads or writes
// even one element past an array's end, where a rounded block would have hidden it.
void* allocate(std::size_t bytes) {
  void* p = nullptr;
  if (posix_memalign(&p, 256, bytes ? bytes : 1) != 0) throw std::runtime_error("device (emulated): allocate " + std::to_string(bytes) + " bytes: out of memory");
  detail::note_allocated(bytes);
  return p;
}
void release(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  std::free(p);
  detail::note_released(bytes);
}
bool pooled() { return false; }
bool sync_each_launch() { return true; }
void to_device(void* dst, const void* src, std::size_t bytes) {
  if (bytes) std::memcpy(dst, src, bytes);
  detail::note_copied(bytes, false);
}
void to_host(void* dst, const void* src, std::size_t bytes) {
  if (bytes) std::memcpy(dst, src, bytes);
  detail::note_copied(bytes, true);
}
void synchronize() {}

namespace detail {
EmulatedLoops emulated_loops() {  // read at every launch, so a test can change it
  const char* v = std::getenv("MOTE_EMULATION_LOOPS");
  if (!v || !*v || !std::strcmp(v, "forward")) return EmulatedLoops::forward;
  if (!std::strcmp(v, "reverse")) return EmulatedLoops::reverse;
  if (!std::strcmp(v, "threads")) return EmulatedLoops::threads;
  throw std::invalid_argument(
      std::string("environment variable MOTE_EMULATION_LOOPS: expected forward, reverse or threads, got '") + v + "'");
}
void run_interleaved(std::size_t n, void (*body)(const void* f, std::size_t i), const void* f) {
  constexpr std::size_t nthreads = 4;  // neighbours in the Morton order fall on different threads
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < nthreads && t < n; ++t)
    pool.emplace_back([=] {
      for (std::size_t i = t; i < n; i += nthreads) body(f, i);
    });
  for (std::size_t i = 0; i < n; i += nthreads) body(f, i);
  for (auto& th : pool) th.join();
}
}  // namespace detail

void sort_pairs(std::uint64_t* keys, std::uint32_t* values, std::size_t n) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t(0));
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<std::uint64_t> k(n);
  std::vector<std::uint32_t> v(n);
  for (std::size_t i = 0; i < n; ++i) k[i] = keys[idx[i]], v[i] = values[idx[i]];
  std::copy(k.begin(), k.end(), keys);
  std::copy(v.begin(), v.end(), values);
}
void exclusive_scan(const std::uint32_t* in, std::uint64_t* out, std::size_t n) {
  std::uint64_t s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = s;
    s += in[i];
  }
  out[n] = s;
}
void sort_segments(const std::uint32_t* in, std::uint32_t* out, std::size_t nseg, const std::uint64_t* off) {
  std::copy(in, in + off[nseg], out);
  for (std::size_t s = 0; s < nseg; ++s) std::sort(out + off[s], out + off[s + 1]);
}
double reduce_sum(const double* v, std::size_t n) {
  detail::note_reduction();
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += v[i];
  return s;
}
double reduce_max(const double* v, std::size_t n) {
  detail::note_reduction();
  double s = -1.0 / 0.0;
  for (std::size_t i = 0; i < n; ++i) s = v[i] > s ? v[i] : s;
  return s;
}
std::uint32_t reduce_max(const std::uint32_t* v, std::size_t n) {
  if (n) detail::note_reduction();  // as the device's, which launches nothing for no counts
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s = v[i] > s ? v[i] : s;
  return s;
}
double reduce_min(const double* v, std::size_t n) {
  detail::note_reduction();
  double s = 1.0 / 0.0;
  for (std::size_t i = 0; i < n; ++i) s = v[i] < s ? v[i] : s;
  return s;
}

namespace {
template <class T>
void permute_array(Array<T>& a, const LocalIndex* order, std::size_t n) {
  Array<T> out(n);
  for (std::size_t i = 0; i < n; ++i) out.data()[i] = a.data()[order[i]];
  a = std::move(out);
}
}  // namespace
void gather_into(Array<Real>& a, const LocalIndex* order, std::size_t m) { permute_array(a, order, m); }
void gather_into(Array<std::int8_t>& a, const LocalIndex* order, std::size_t m) { permute_array(a, order, m); }
void gather_into(Array<std::int64_t>& a, const LocalIndex* order, std::size_t m) { permute_array(a, order, m); }

template <int D>
Array<LocalIndex> morton_order(const Real* const x[D], std::size_t n, const CellGrid<D>& grid, const std::int8_t* group) {
  const std::vector<LocalIndex> o = mote::NeighbourList<D>::morton_order(ExecutionSpace::serial(), x, n, grid, group);
  return Array<LocalIndex>(o);
}
template Array<LocalIndex> morton_order<1>(const Real* const[1], std::size_t, const CellGrid<1>&, const std::int8_t*);
template Array<LocalIndex> morton_order<2>(const Real* const[2], std::size_t, const CellGrid<2>&, const std::int8_t*);
template Array<LocalIndex> morton_order<3>(const Real* const[3], std::size_t, const CellGrid<3>&, const std::int8_t*);

}  // namespace mote::device
