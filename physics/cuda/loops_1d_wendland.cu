// Device loop instantiations (loops.cuh): the step's pair loops in 1D with the Wendland kernels.
#include "loops.cuh"

namespace mote::device {

MOTE_DEVICE_WENDLAND_LOOPS(1)

}  // namespace mote::device
