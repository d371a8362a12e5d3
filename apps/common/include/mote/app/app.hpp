// The shared driver of Mote's apps: scene keys common to every hydro run, the run loop (snapshots at
// fixed output times, .ev log, progress line, non-finite stop, restart) and the helpers the thin
// per-problem apps use to set up particles and report errors against exact solutions.
#pragma once
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "mote/config/config.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/physics/solver.hpp"

namespace mote::app {

// Keys shared by every hydro scene: [run], [kernel], [hydro], [visc], [timestep], [neighbours],
// [external]. Apps add their own [setup] keys.
struct CommonDefaults {
  double tmax = 0.2, dtout = 0.1;
  double gamma = 5.0 / 3.0;
  double alpha = 1.0, alpha_u = 1.0;
  std::string eos = "adiabatic";
  std::string kernel = "M4";
  double tol_h = 1e-6;
  std::string dust_method = "none";
  std::string drag = "constant_ts";
  double accretion_radius = 0;
  bool mhd = false;          // mhd.enabled
  double mhd_sigma = 0.3;    // mhd.sigma (TP2012: 0.2-0.3 in 2D, 0.8-1.2 in 3D)
};
void add_common_keys(config::Schema& schema, const CommonDefaults& defaults);
// Solver configuration from a validated scene (dim and the box are given by the app's set-up).
SolverConfig solver_config_from_scene(const config::Scene& scene, int dim);

struct AppSpec {
  std::string name;         // e.g. "mote-sod"
  std::string description;  // one line for --help
  CommonDefaults defaults;
  std::function<void(config::Schema&)> add_keys;
  // Solver configuration for the scene: dimension, box and boundaries (EOS etc. from common keys).
  std::function<SolverConfig(const config::Scene&)> configure;
  // Fills the particle set of a fresh solver (positions, velocities, masses, h, u, itype, id).
  std::function<void(Solver&, const config::Scene&)> setup;
  // Compares the final state with the exact solution: writes CSV (+ PNG) in out_dir, prints norms.
  // Returns a process exit status (0 on success).
  std::function<int(Solver&, const config::Scene&, const std::string& out_dir)> analyse;
};

// Exit statuses of run_app, and so of every app; --help lists them. A script sweeping scenes tells
// a scene its dust method cannot run (kExitRefused: use the method the message names) from a typo
// in a key (kExitBadInput) and from a run that blew up (kExitNonFinite).
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;      // anything unforeseen (a bug, out of memory, a device error)
inline constexpr int kExitBadInput = 2;   // scene file, key, value, command line, restart file or I/O
inline constexpr int kExitNonFinite = 3;  // a field went NaN or infinite; earlier snapshots are kept
inline constexpr int kExitRefused = 4;    // the dust method cannot run this scene (DustValidityError)

// The statuses above as --help lists them, one a line.
void print_exit_statuses(std::ostream& os);

// The whole app: parse the command line, load and validate the scene, set up or restart, run to
// run.tmax writing snapshots and the .ev log, then analyse. Returns the exit status (above).
int run_app(const AppSpec& spec, int argc, const char* const* argv);

// A scene run in memory, without files (tests and studies): set up, initialise, step to run.tmax.
struct InMemoryRun {
  config::Scene scene;
  std::unique_ptr<Solver> solver;
  double wall_seconds = 0;  // of the steps
};
config::Schema make_schema(const AppSpec& spec);
InMemoryRun run_in_memory(const AppSpec& spec, const std::vector<std::string>& overrides,
                          const ExecutionSpace& ex);

// --- set-up helpers -------------------------------------------------------------------------
// Cubic lattice of points with spacing dx filling [lo, hi) per dimension (cell-centred).
std::vector<std::vector<double>> cubic_lattice(int dim, const std::vector<double>& lo,
                                               const std::vector<double>& hi, double dx);
// Appends particles at the given points with the given mass, h from hfact and dx, type 1 (gas).
void add_particles(Solver& s, const std::vector<std::vector<double>>& points, double mass, double h);
// Two-fluid dust: a cubic lattice of dust particles (type 7) filling [lo, hi) offset by half a
// spacing in every dimension, wrapped back into the periodic box.
void add_dust_lattice(Solver& s, const std::vector<double>& lo, const std::vector<double>& hi, double dx,
                      double mass, double h);

// --- output helpers -------------------------------------------------------------------------
// Runs /usr/bin/python3 scripts/plot_profile.py CSV PNG; prints a note (not an error) if missing.
void plot_profile(const std::string& csv, const std::string& png, const std::string& title,
                  const std::string& xcol = "x");
std::string source_dir();  // the Mote source tree (compiled in), for scripts
std::string number_text(double x);  // a value for a message: shortest form, as a user would type it (12 digits)
// Makes the output folder DIR (and its parents); throws io::IoError naming --out where it
// cannot (a file of that name, no permission).
void make_output_folder(const std::string& dir);
// Writes a file whole or not at all: to PATH.tmp, renamed to PATH once complete. Throws
// io::IoError naming the path when it cannot (and leaves no PATH.tmp).
void write_text(const std::string& path, const std::string& text);
// Writes a CSV: '#' comment lines, a header of column names, then rows (as write_text does).
void write_csv(const std::string& path, const std::vector<std::string>& comments,
               const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows);

}  // namespace mote::app
