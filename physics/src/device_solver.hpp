// The device solver (device_solver.cpp): make_solver hands it scenes run with backend cuda.
#pragma once
#include <memory>

#include "mote/physics/solver.hpp"

namespace mote {

// The skin of the next neighbour list, shared by the host and device solvers: the configured skin,
// or skin_fast where pairs approach by more than half of it per step (the list is then rebuilt
// every step whatever the skin; hydro_solver.cpp, adapt_skin, says why).
inline constexpr Real skin_fast = Real(0.03);
inline Real next_skin(Real per_step, Real configured) {
  return 2 * per_step > configured ? (skin_fast < configured ? skin_fast : configured) : configured;
}

// Throws std::invalid_argument naming what a scene needs that the device step does not cover,
// and std::runtime_error where no device is usable.
std::unique_ptr<Solver> make_device_solver(const SolverConfig& config, const ExecutionSpace& ex);

}  // namespace mote
