// Device loop instantiations (loops.cuh): the step's loops in 3D.
#include "loops.cuh"

namespace mote::device {

MOTE_DEVICE_STEP_LOOPS(3)

}  // namespace mote::device
