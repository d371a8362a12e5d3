// make_solver: the host solver of the scene's dimension (host_solver.hpp, one translation unit per
// dimension) or, for backend cuda, the device solver (device_solver.cpp).
#include <memory>
#include <stdexcept>

#include "device_solver.hpp"
#include "host_solver_decl.hpp"
#include "mote/physics/solver.hpp"

namespace mote {

std::unique_ptr<Solver> make_solver(const SolverConfig& config, const ExecutionSpace& ex) {
  const int d = config.hydro.dim;
  if (static_cast<int>(config.box_lo.size()) < d || static_cast<int>(config.box_hi.size()) < d ||
      static_cast<int>(config.periodic.size()) < d)
    throw std::invalid_argument("make_solver: box needs one entry per dimension");
  if (ex.backend() == Backend::Cuda) return make_device_solver(config, ex);
  switch (d) {
    case 1: return make_host_solver<1>(config, ex);
    case 2: return make_host_solver<2>(config, ex);
    case 3: return make_host_solver<3>(config, ex);
  }
  throw std::invalid_argument("dimension must be 1, 2 or 3");
}

}  // namespace mote
