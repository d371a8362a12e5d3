// The host solver in 2D (host_solver.hpp): its own translation unit, compiled beside the other dimensions.
#include "host_solver.hpp"

namespace mote {
template std::unique_ptr<Solver> make_host_solver<2>(const SolverConfig&, const ExecutionSpace&);
}  // namespace mote
