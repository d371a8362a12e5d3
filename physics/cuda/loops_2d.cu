// Device loop instantiations (loops.cuh): the step's loops in 2D.
#include "loops.cuh"

namespace mote::device {

MOTE_DEVICE_STEP_LOOPS(2)

}  // namespace mote::device
