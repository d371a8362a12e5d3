// The loop bodies the device backend runs: device::parallel_for instantiated for each functor
// type (device_for.hpp). A body added to the device path is added here.
#include "mote/backends/device_launch.cuh"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/mhd/force.hpp"

namespace mote::device {

#define MOTE_DEVICE_LOOP(...) template void parallel_for<__VA_ARGS__>(std::size_t, const __VA_ARGS__&);

MOTE_DEVICE_LOOP(DensityFunctor<1, M4Kernel>)
MOTE_DEVICE_LOOP(DensityFunctor<3, M4Kernel>)
MOTE_DEVICE_LOOP(DensityFunctor<3, M6Kernel>)
MOTE_DEVICE_LOOP(DensityFunctor<3, WendlandC4Kernel>)
MOTE_DEVICE_LOOP(VelocityDerivsFunctor<3, M4Kernel>)
MOTE_DEVICE_LOOP(HydroForceFunctor<1, M4Kernel, DustTerms::None>)
MOTE_DEVICE_LOOP(HydroForceFunctor<3, M4Kernel, DustTerms::None>)
MOTE_DEVICE_LOOP(HydroForceFunctor<3, M6Kernel, DustTerms::None>)
MOTE_DEVICE_LOOP(HydroForceFunctor<3, M4Kernel, DustTerms::Full>)
MOTE_DEVICE_LOOP(MhdForceFunctor<3, M4Kernel>)

#undef MOTE_DEVICE_LOOP

}  // namespace mote::device
