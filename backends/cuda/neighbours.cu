// The device neighbour list's loop bodies (device_list_passes.hpp) as kernels: device::parallel_for
// instantiated for each, for the build in backends/src/device_neighbours.cpp.
#include "mote/backends/device_launch.cuh"
#include "mote/backends/device_list_passes.hpp"

namespace mote::device {

#define MOTE_LIST_PASS(...) template void parallel_for<__VA_ARGS__>(std::size_t, const __VA_ARGS__&);
MOTE_LIST_PASS(list_passes::Zero)
MOTE_LIST_PASS(list_passes::CellRadius)
MOTE_LIST_PASS(list_passes::Compact)
#define MOTE_LIST_PASSES_D(D)                \
  MOTE_LIST_PASS(list_passes::Bin<D>)        \
  MOTE_LIST_PASS(list_passes::Count<D>)      \
  MOTE_LIST_PASS(list_passes::Fill<D>)        \
  MOTE_LIST_PASS(list_passes::FillPadded<D>)
MOTE_LIST_PASSES_D(1)
MOTE_LIST_PASSES_D(2)
MOTE_LIST_PASSES_D(3)

}  // namespace mote::device
