// Device loop instantiations (loops.cuh): the per-particle loops of any dimension, and the
// kernels beyond M4 that the loop tests compare (tests/test_device.cpp).
#include "loops.cuh"

namespace mote::device {

// per-particle loops of any dimension
MOTE_DEVICE_LOOP(EosFunctor)
MOTE_DEVICE_LOOP(loops::Axpy)
MOTE_DEVICE_LOOP(loops::Predict)
MOTE_DEVICE_LOOP(loops::Copy)
MOTE_DEVICE_LOOP(loops::DecayDeltav)
MOTE_DEVICE_LOOP(loops::ViscositySwitchUpdate)
MOTE_DEVICE_LOOP(loops::FastSpeed)
MOTE_DEVICE_LOOP(loops::MhdFactors)
MOTE_DEVICE_LOOP(loops::DustFraction)
MOTE_DEVICE_LOOP(loops::StatusValue)
MOTE_DEVICE_LOOP(loops::ListRadius)
MOTE_DEVICE_LOOP(loops::NonFinite)
MOTE_DEVICE_LOOP(loops::DiffusionStep)
MOTE_DEVICE_LOOP(loops::NonIdealCoefficients)
MOTE_DEVICE_LOOP(loops::NonIdealStep)
MOTE_DEVICE_LOOP(loops::StoppingTimeOverStep)

// the kernels the loop tests compare beyond M4 (tests/test_device.cpp)
MOTE_DEVICE_LOOP(DensityFunctor<3, M6Kernel>)
MOTE_DEVICE_LOOP(DensityFunctor<3, WendlandC4Kernel>)
MOTE_DEVICE_LOOP(HydroForceFunctor<3, M6Kernel, DustTerms::None>)

}  // namespace mote::device
