// Device loop instantiations (loops.cuh): the step's loops in 1D.
#include "loops.cuh"

namespace mote::device {

MOTE_DEVICE_STEP_LOOPS(1)

}  // namespace mote::device
