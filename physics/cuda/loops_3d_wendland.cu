// Device loop instantiations (loops.cuh): the step's pair loops in 3D with the Wendland kernels.
#include "loops.cuh"

namespace mote::device {

MOTE_DEVICE_WENDLAND_LOOPS(3)

}  // namespace mote::device
