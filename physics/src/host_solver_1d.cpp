// The host solver in 1D (host_solver.hpp): its own translation unit, compiled beside the other dimensions.
#include "host_solver.hpp"

namespace mote {
template std::unique_ptr<Solver> make_host_solver<1>(const SolverConfig&, const ExecutionSpace&);
}  // namespace mote
