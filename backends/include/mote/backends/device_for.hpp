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
namespace detail {
// How the emulation runs a loop's iterations (MOTE_EMULATION_LOOPS, read at each launch; any
// other value throws std::invalid_argument naming the variable): "forward", in index order (unset:
// the default); "reverse", from the last index down; "threads", index i on thread i mod 4 (threads
// started for the loop and joined before it returns). A GPU runs a loop's iterations in no order
// and at once, so a body must read nothing that another iteration of the same loop writes, and
// write nothing that another reads or writes, but through atomics: "reverse" changes what such a
// body computes, and "threads" shows it to a race detector (scripts/device_race_check.sh).
enum class EmulatedLoops { forward, reverse, threads };
EmulatedLoops emulated_loops();
void run_interleaved(std::size_t n, void (*body)(const void* f, std::size_t i), const void* f);
}  // namespace detail

// The host emulation (backends/src/device_host.cpp): a loop on the host, in the order above.
template <class F>
void parallel_for(std::size_t n, const F& f) {
  if (n == 0) return;
  detail::note_loop();
  switch (detail::emulated_loops()) {
    case detail::EmulatedLoops::forward:
      for (std::size_t i = 0; i < n; ++i) f(i);
      break;
    case detail::EmulatedLoops::reverse:
      for (std::size_t i = n; i-- > 0;) f(i);
      break;
    case detail::EmulatedLoops::threads:
      detail::run_interleaved(n, [](const void* p, std::size_t i) { (*static_cast<const F*>(p))(i); }, &f);
      break;
  }
}
#elif MOTE_HAVE_DEVICE
template <class F>
void parallel_for(std::size_t n, const F& f);
#else
// A build without the device backend: the call says so, with the stub's reason (device::why()),
// and device::count() is 0 there.
template <class F>
void parallel_for(std::size_t, const F&) {
  throw std::runtime_error("device: parallel_for: Mote was " + why());
}
#endif

}  // namespace mote::device
