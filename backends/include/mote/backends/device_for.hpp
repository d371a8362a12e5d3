// parallel_for on the device, as seen from host code: f(i) for i in [0, n) on the GPU, f holding
// device pointers. Defined in device_launch.cuh and instantiated, per loop-body type, in the
// device translation units (physics/cuda/loops.cu lists Mote's), so a body the device build
// does not know fails at link time rather than at run time. Returns after the loop has run
// (unless MOTE_DEVICE_SYNC=0, device.hpp); later device work sees its writes either way.
#pragma once
#include <cstddef>
#include <stdexcept>

#include "mote/backends/build_config.hpp"
#include "mote/backends/device.hpp"

namespace mote::device {

#if MOTE_DEVICE_EMULATION
// The host emulation (backends/src/device_host.cpp): a serial loop.
template <class F>
void parallel_for(std::size_t n, const F& f) {
  if (n == 0) return;
  detail::note_loop();
  for (std::size_t i = 0; i < n; ++i) f(i);
}
#elif MOTE_HAVE_DEVICE
template <class F>
void parallel_for(std::size_t n, const F& f);
#else
// A build without the device backend: the call says so (device::count() is 0 there).
template <class F>
void parallel_for(std::size_t, const F&) {
  throw std::runtime_error("device: parallel_for: Mote was built without the device backend (MOTE_ENABLE_CUDA=OFF)");
}
#endif

}  // namespace mote::device
