// Device patterns beyond parallel_for (device.hpp): radix sort of (key, value) pairs, the
// segmented sort of the neighbour lists and the exclusive scan through CUB (rocPRIM under HIP; gpu_runtime.hpp), and reductions in a fixed tree
// of fixed size, so a sum comes out with the same bits on every run and every device.
#include <climits>
#include <stdexcept>
#include <string>

#include "mote/backends/device.hpp"
#include "mote/backends/device_launch.cuh"

namespace mote::device {

namespace {
void check(gpuError_t e, const char* what) {
  if (e != gpuSuccess) throw std::runtime_error(std::string("device: ") + what + ": " + gpuGetErrorString(e));
}

// CUB's and rocPRIM's sort and scan take a 32-bit count (gpu_runtime.hpp): a larger one is refused
// rather than cut short (a list's cells can number 4 n + 64, past 2^31 from n = 5.4e8).
int count32(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(std::string("device: ") + what + ": " + std::to_string(n) +
                             " items exceed the 32-bit count of the GPU library's sort and scan");
  return static_cast<int>(n);
}

__global__ void widen(const std::uint32_t* in, std::uint64_t* out, std::size_t n) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i < n) out[i] = in[i];
  if (i == n) out[i] = 0;
}

// Reduction tree: nblocks x nthreads partial results (each thread a fixed strided subset), then
// one block over the partials; the shape is fixed, so the order of every addition is.
constexpr unsigned nblocks = 1024, nthreads = 256;
enum class Op { Sum, Max, Min };
template <Op op>
__device__ double join(double a, double b) {
  if (op == Op::Max) return b > a ? b : a;
  if (op == Op::Min) return b < a ? b : a;
  return a + b;
}
template <Op op, class T>
__global__ void reduce_stage(const T* v, std::size_t n, double* out) {
  __shared__ double s[nthreads];
  double acc = op == Op::Max ? -1.0 / 0.0 : (op == Op::Min ? 1.0 / 0.0 : 0.0);
  for (std::size_t i = blockIdx.x * static_cast<std::size_t>(nthreads) + threadIdx.x; i < n;
       i += static_cast<std::size_t>(gridDim.x) * nthreads)
    acc = join<op>(acc, static_cast<double>(v[i]));
  s[threadIdx.x] = acc;
  __syncthreads();
  for (unsigned w = nthreads / 2; w > 0; w /= 2) {
    if (threadIdx.x < w) s[threadIdx.x] = join<op>(s[threadIdx.x], s[threadIdx.x + w]);
    __syncthreads();
  }
  if (threadIdx.x == 0) out[blockIdx.x] = s[0];
}
template <Op op, class T>
double reduce(const T* v, std::size_t n) {
  detail::note_reduction();
  Array<double> part(nblocks), total(1);
  reduce_stage<op, T><<<nblocks, nthreads>>>(v, n, part.data());
  reduce_stage<op, double><<<1, nthreads>>>(part.data(), nblocks, total.data());
  detail::check_launch("reduce");
  double r = 0;
  total.download(&r, 1);
  return r;
}
}  // namespace

void sort_pairs(std::uint64_t* keys, std::uint32_t* values, std::size_t n) {
  if (n < 2) return;
  const int ni = count32(n, "sort");
  Array<std::uint64_t> k2(n);
  Array<std::uint32_t> v2(n);
  std::uint64_t* kcur = keys;
  std::uint32_t* vcur = values;
  std::size_t tmp = 0;
  check(gpulib::sort_pairs(nullptr, tmp, kcur, k2.data(), vcur, v2.data(), ni), "sort (size)");
  Array<unsigned char> scratch(tmp);
  kcur = keys;
  vcur = values;
  check(gpulib::sort_pairs(scratch.data(), tmp, kcur, k2.data(), vcur, v2.data(), ni), "sort");
  if (kcur != keys) {
    check(gpuMemcpy(keys, kcur, n * sizeof(std::uint64_t), gpuMemcpyDeviceToDevice), "sort (keys back)");
    check(gpuMemcpy(values, vcur, n * sizeof(std::uint32_t), gpuMemcpyDeviceToDevice), "sort (values back)");
  }
  detail::check_launch("sort");
}

void exclusive_scan(const std::uint32_t* in, std::uint64_t* out, std::size_t n) {
  const int ni = count32(n + 1, "scan");
  Array<std::uint64_t> wide(n + 1);
  widen<<<static_cast<unsigned>((n + 1 + 255) / 256), 256>>>(in, wide.data(), n);
  std::size_t tmp = 0;
  check(gpulib::exclusive_sum(nullptr, tmp, wide.data(), out, ni), "scan (size)");
  Array<unsigned char> scratch(tmp);
  check(gpulib::exclusive_sum(scratch.data(), tmp, wide.data(), out, ni), "scan");
  detail::check_launch("scan");
}

void sort_segments(const std::uint32_t* in, std::uint32_t* out, std::size_t nseg, const std::uint64_t* off) {
  std::uint64_t total = 0;
  to_host(&total, off + nseg, sizeof(total));
  if (total == 0) return;
#if defined(__HIPCC__)
  if (total > UINT_MAX || nseg > UINT_MAX)
    throw std::runtime_error("device: segmented sort: " + std::to_string(total) + " entries in " + std::to_string(nseg) +
                             " lists exceed rocPRIM's 32-bit counts");
#endif
  const auto ni = static_cast<std::int64_t>(total), ns = static_cast<std::int64_t>(nseg);
  std::size_t bytes = 0;
  check(gpulib::segmented_sort_keys(nullptr, bytes, in, out, ni, ns, off, off + 1), "segmented sort (size)");
  Array<unsigned char> scratch(bytes);
  check(gpulib::segmented_sort_keys(scratch.data(), bytes, in, out, ni, ns, off, off + 1), "segmented sort");
  detail::check_launch("segmented sort");
}

double reduce_sum(const double* v, std::size_t n) { return reduce<Op::Sum>(v, n); }
double reduce_max(const double* v, std::size_t n) { return reduce<Op::Max>(v, n); }
double reduce_min(const double* v, std::size_t n) { return reduce<Op::Min>(v, n); }
std::uint32_t reduce_max(const std::uint32_t* v, std::size_t n) {
  return n ? static_cast<std::uint32_t>(reduce<Op::Max>(v, n)) : 0;  // counts are exact in a double
}

}  // namespace mote::device
