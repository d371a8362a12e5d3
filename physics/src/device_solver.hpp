// The device solver (device_solver.cpp): make_solver hands it scenes run with backend cuda.
#pragma once
#include <memory>

#include "mote/physics/solver.hpp"

namespace mote {

// Throws std::invalid_argument naming what a scene needs that the device step does not cover,
// and std::runtime_error where no device is usable.
std::unique_ptr<Solver> make_device_solver(const SolverConfig& config, const ExecutionSpace& ex);

}  // namespace mote
