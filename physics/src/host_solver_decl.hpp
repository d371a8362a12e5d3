// make_host_solver<D>: the host solver (HydroSolver<D>, host_solver.hpp) for D = 1, 2, 3, each
// instantiated in its own translation unit (host_solver_<D>d.cpp).
#pragma once
#include <memory>

#include "mote/core/execution_space.hpp"
#include "mote/physics/solver.hpp"

namespace mote {
template <int D>
std::unique_ptr<Solver> make_host_solver(const SolverConfig& config, const ExecutionSpace& ex);
}  // namespace mote
