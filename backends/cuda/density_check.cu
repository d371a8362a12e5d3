// Compile-only proof that Mote's loop bodies are device-clean: the density functor (Newton-Raphson
// h iteration over a CSR neighbour list, every kernel) and the hydro force functor are compiled for
// the GPU by nvcc, and so are the MHD loops (ideal SPMHD, the current pass, the non-ideal terms;
// the device step runs the first only). Nothing here runs. It compiles under hipcc too.
#include "mote/backends/gpu_runtime.hpp"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/mhd/force.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {

template <class F>
__global__ void for_each_particle(F f, std::size_t n) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i < n) f(i);
}

// Explicit instantiations: one launch per kernel and dimension.
template <int D, class K>
void launch_density(const DensityFunctor<D, K>& f, std::size_t n) {
  for_each_particle<<<static_cast<unsigned>((n + 127) / 128), 128>>>(f, n);
}
template <int D, class K>
void launch_force(const HydroForceFunctor<D, K>& f, std::size_t n) {
  for_each_particle<<<static_cast<unsigned>((n + 127) / 128), 128>>>(f, n);
}

template void launch_density<1, M4Kernel>(const DensityFunctor<1, M4Kernel>&, std::size_t);
template void launch_density<2, M5Kernel>(const DensityFunctor<2, M5Kernel>&, std::size_t);
template void launch_density<3, M4Kernel>(const DensityFunctor<3, M4Kernel>&, std::size_t);
template void launch_density<3, M6Kernel>(const DensityFunctor<3, M6Kernel>&, std::size_t);
template void launch_density<3, WendlandC2Kernel>(const DensityFunctor<3, WendlandC2Kernel>&, std::size_t);
template void launch_density<3, WendlandC4Kernel>(const DensityFunctor<3, WendlandC4Kernel>&, std::size_t);
template void launch_density<3, WendlandC6Kernel>(const DensityFunctor<3, WendlandC6Kernel>&, std::size_t);
template void launch_force<3, M4Kernel>(const HydroForceFunctor<3, M4Kernel>&, std::size_t);

template <class F>
void launch(const F& f, std::size_t n) {
  for_each_particle<<<static_cast<unsigned>((n + 127) / 128), 128>>>(f, n);
}
template void launch<MhdForceFunctor<3, M4Kernel>>(const MhdForceFunctor<3, M4Kernel>&, std::size_t);
template void launch<MhdForceFunctor<2, M6Kernel>>(const MhdForceFunctor<2, M6Kernel>&, std::size_t);
template void launch<CurlBFunctor<3, M4Kernel>>(const CurlBFunctor<3, M4Kernel>&, std::size_t);
template void launch<NonIdealFunctor<3, M4Kernel>>(const NonIdealFunctor<3, M4Kernel>&, std::size_t);

}  // namespace mote
