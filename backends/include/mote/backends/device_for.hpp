// parallel_for on the device, as seen from host code: f(i) for i in [0, n) on the GPU, f holding
// device pointers. Defined in device_launch.cuh and instantiated, per loop-body type, in the
// device translation units (physics/cuda/loops.cu lists Mote's), so a body the device build
// does not know fails at link time rather than at run time. Returns after the loop has run.
#pragma once
#include <cstddef>

namespace mote::device {

template <class F>
void parallel_for(std::size_t n, const F& f);

}  // namespace mote::device
