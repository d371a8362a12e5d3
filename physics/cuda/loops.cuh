// The loop bodies the device backend runs: device::parallel_for instantiated for each functor
// type (device_for.hpp), split over translation units that nvcc compiles in parallel: loops.cu
// (the per-particle loops of any dimension and the extra kernels of the loop tests) and
// loops_1d.cu, loops_2d.cu, loops_3d.cu (the pair loops and per-dimension loops of the step,
// M4). A body added to the device path is added here.
#pragma once
#include "mote/backends/device_launch.cuh"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/eos.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/mhd/force.hpp"
#include "mote/physics/step_loops.hpp"

#define MOTE_DEVICE_LOOP(...) template void parallel_for<__VA_ARGS__>(std::size_t, const __VA_ARGS__&);

// the pair loops and per-dimension loops of the step
#define MOTE_DEVICE_STEP_LOOPS(D)                                   \
  MOTE_DEVICE_LOOP(DensityFunctor<D, M4Kernel>)                     \
  MOTE_DEVICE_LOOP(VelocityDerivsFunctor<D, M4Kernel>)              \
  MOTE_DEVICE_LOOP(HydroForceFunctor<D, M4Kernel, DustTerms::None>) \
  MOTE_DEVICE_LOOP(HydroForceFunctor<D, M4Kernel, DustTerms::Full>) \
  MOTE_DEVICE_LOOP(HydroForceFunctor<D, M4Kernel, DustTerms::HeavyFluid>) \
  MOTE_DEVICE_LOOP(HydroForceFunctor<D, M4Kernel, DustTerms::DiffuseEps>) \
  MOTE_DEVICE_LOOP(HydroForceFunctor<D, M4Kernel, DustTerms::DiffuseSqrt>) \
  MOTE_DEVICE_LOOP(MhdForceFunctor<D, M4Kernel>)                    \
  MOTE_DEVICE_LOOP(CurlBFunctor<D, M4Kernel>)                       \
  MOTE_DEVICE_LOOP(NonIdealFunctor<D, M4Kernel>)                    \
  MOTE_DEVICE_LOOP(loops::Drift<D>)                                 \
  MOTE_DEVICE_LOOP(loops::StoppingTime<D>)                          \
  MOTE_DEVICE_LOOP(loops::ExternalForce<D>)                         \
  MOTE_DEVICE_LOOP(loops::StepLimit<D>)                             \
  MOTE_DEVICE_LOOP(loops::Displacement<D>)                          \
  MOTE_DEVICE_LOOP(loops::ListSlack<D>)

