// Device loop instantiations (loops.cuh): the per-particle loops of any dimension (the pair loops
// of every kernel are in loops_<D>d.cu and loops_<D>d_wendland.cu).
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
MOTE_DEVICE_LOOP(loops::ListApproach)
MOTE_DEVICE_LOOP(loops::Value)
MOTE_DEVICE_LOOP(loops::ListRadius)
MOTE_DEVICE_LOOP(loops::NonFinite)
MOTE_DEVICE_LOOP(loops::DiffusionStep)
MOTE_DEVICE_LOOP(loops::NonIdealCoefficients)
MOTE_DEVICE_LOOP(loops::NonIdealStep)
MOTE_DEVICE_LOOP(loops::StoppingTimeOverStep)
MOTE_DEVICE_LOOP(loops::GasFlag)

}  // namespace mote::device
