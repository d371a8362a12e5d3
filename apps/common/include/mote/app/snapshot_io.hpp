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
// and what differs when the snapshot is not a state of this scene (dimension, box, dust
// representation or variable, magnetic field) or lacks an array a restart needs.
void restore_snapshot(Solver& solver, const io::Snapshot& snap, const std::string& path);

// The dust a snapshot was written with (its header): method ("none" without dust), the one-fluid
// variable in dustevol ("eps" or "sqrt_rho_eps"; "" when not recorded and not known) and the
// two-fluid drag integration ("explicit", "implicit"; "" when not recorded).
struct SnapshotDust {
  std::string method, variable, drag_integration;
};
SnapshotDust snapshot_dust(const io::Snapshot& snap);
// The variable a one-fluid method evolves in dustevol: "sqrt_rho_eps" for tva with
// dust.variable = sqrt_rho_eps, else "eps".
std::string evolved_dust_variable(const DustParams& dp);

}  // namespace mote::app
