// The definition of device::parallel_for (device translation units only): one thread per index,
// 256 threads a block, the body copied to the device as the kernel's argument.
#pragma once
#include <stdexcept>
#include <string>

#include "mote/backends/device.hpp"
#include "mote/backends/device_for.hpp"
#include "mote/backends/gpu_runtime.hpp"

namespace mote::device {

namespace detail {
template <class F>
__global__ void for_each_index(F f, std::size_t n) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i < n) f(i);
}
inline void check_launch(const char* what) {
  gpuError_t e = gpuGetLastError();
  if (e == gpuSuccess && device::sync_each_launch()) e = gpuDeviceSynchronize();
  if (e != gpuSuccess) throw std::runtime_error(std::string("device: ") + what + ": " + gpuGetErrorString(e));
}
}  // namespace detail

template <class F>
void parallel_for(std::size_t n, const F& f) {
  if (n == 0) return;
  constexpr unsigned block = 256;
  detail::note_loop();
  detail::for_each_index<<<static_cast<unsigned>((n + block - 1) / block), block>>>(f, n);
  detail::check_launch("parallel_for");
}

}  // namespace mote::device
