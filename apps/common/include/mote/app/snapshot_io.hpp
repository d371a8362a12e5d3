// Conversion between the solver's particle set and the generic io::Snapshot, with Phantom's header
// names (time, gamma, hfact, massoftype, npartoftype, udist/umass/utime, ...). Positions and
// velocities are written with three components whatever the dimension, as Phantom does.
#pragma once
#include <string>

#include "mote/io/io.hpp"
#include "mote/physics/solver.hpp"

namespace mote::app {

io::Snapshot make_snapshot(const Solver& solver, const std::string& scene_toml);
// Replaces the solver's particles and clock by the snapshot's; throws io::IoError naming the file
// and the missing array when the snapshot lacks what a restart needs.
void restore_snapshot(Solver& solver, const io::Snapshot& snap, const std::string& path);

}  // namespace mote::app
