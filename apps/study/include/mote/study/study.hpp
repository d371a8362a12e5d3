// The speed/accuracy study (mote-study): one scene with an exact solution, run over candidate
// configurations (dust method, kernel, precision, resolution); for each the error against the exact
// solution and the cost (wall and CPU seconds of the steps, particle updates per second). From those
// the Pareto front of error against cost, the cheapest configuration meeting a tolerance, and where
// dust.method = auto lands at each resolution.
//
// Float candidates run in a float build of mote-study (its --worker mode), which the driver builds
// on first use; everything else runs in this process. Results are cached per configuration.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "mote/app/app.hpp"
#include "mote/core/execution_space.hpp"

namespace mote::study {

// One candidate configuration.
struct Config {
  std::string method;     // heavy | tva | tva_eps | one_fluid | two_fluid | two_fluid_implicit
  std::string kernel;     // M4 | M6 | WendlandC4 ...
  std::string precision;  // double | float
  int nx = 0;             // the scene's setup.nx
  std::string label() const;                   // "tva/M6/double/64"
  std::vector<std::string> overrides() const;  // scene overrides for method, kernel and nx
  static Config parse(const std::string& label);  // inverse of label(); throws std::invalid_argument
};

struct Result {
  Config config;
  std::string status = "ok";  // ok | refused | skipped | failed | unavailable
  std::string note;           // why, when not ok
  double error = 0;           // the study's error measure
  double wall_s = 0, cpu_s = 0;  // of the steps
  long long npart = 0, nsteps = 0;
  double updates_per_s = 0;   // npart * nsteps / wall_s
  bool pareto = false;        // on the front of (wall_s, error) among the ok results
  bool ok() const { return status == "ok"; }
};

struct Study {
  std::string name;   // e.g. "dustywave_K100"
  std::string title;  // one line
  app::AppSpec spec;
  std::vector<std::string> scene;  // fixed overrides of the app's scene
  std::string error_name;          // what error() measures
  std::function<double(const Solver&, const config::Scene&)> error;
  // Scenes without an exact solution: a profile of the final state on fixed points, compared with
  // the same profile of a converged reference run (`reference`, run by the driver in double);
  // error = sum |p - p_ref| / sum |p_ref|. Used when `error` is empty.
  std::function<std::vector<double>(const Solver&, const config::Scene&)> profile;
  Config reference;
  std::vector<double> reference_profile;  // filled by make_reference() (or read from a file)
  // The candidate axes; the defaults are those of most shipped studies.
  std::vector<std::string> methods = {"two_fluid", "two_fluid_implicit", "one_fluid", "tva", "heavy"};
  std::vector<std::string> kernels = {"M4", "M6", "WendlandC4"};
  std::vector<std::string> precisions = {"double", "float"};
  std::vector<int> sizes;
  double tolerance = 0;            // default tolerance on error()
  long long max_steps = 100000;    // a candidate needing more steps (from its first dt) is skipped
  // A smaller version of the same study (for tests and --quick): fewer sizes and kernels.
  std::vector<int> quick_sizes;
  std::vector<std::string> quick_kernels = {"M4"};
};

// The shipped studies: dustywave at K = 0.01, 1, 100, 1000, dustyshock at K = 1000, dustydiffuse
// (exact solutions) and dustysettle (a reference run).
const std::vector<Study>& shipped_studies();
const Study& find_study(const std::string& name);  // throws std::invalid_argument naming the choices

// Checks the candidates before anything runs or is written: each method is one of the labels
// Config::overrides knows, each precision is double or float, the study's scene with each
// configuration's overrides (method, kernel, size) and extra loads (known keys, values of the
// right type, in bounds, methods and kernels that exist), and the problem configures it
// (spec.configure) with one dust method or another. Throws config::ConfigError naming the
// configuration and the key. A method the problem does not offer, or that the keys rule out, is
// left to run_config, which reports it as "unavailable".
void check_candidates(const Study& study, const std::vector<Config>& cs, const std::vector<std::string>& extra);

// Runs one configuration in this process (its precision must be this build's); never throws for
// a candidate that is refused, too expensive or fails: that goes in Result::status and note.
// extra: further scene overrides (from the command line). A run is repeated at least `repeats`
// times and, when short, until 0.5 s of steps have been timed (at most 7 runs); the fastest is kept.
Result run_config(const Study& study, const Config& c, const ExecutionSpace& ex,
                  const std::vector<std::string>& extra = {}, int repeats = 1);

// Keeps the faster of r and a rerun `again` of the same configuration: the lower wall time (with
// its updates_per_s) and the lower CPU time, each on its own. Runs are bit-reproducible on every
// backend and thread count, so the rerun must give r's status, steps and error exactly; one that
// does not turns r into "failed", with a note giving both, and returns false.
bool keep_fastest(Result& r, const Result& again);

// Runs configurations in `rounds` interleaved rounds: the first runs each (run_config with
// `repeats`), each later one runs the ok ones again in the same order and keep_fastest keeps the
// faster. A slow spell of the machine then slows one round of every configuration instead of
// every run of one, so it does not skew their comparison.
std::vector<Result> run_rounds(const Study& study, const std::vector<Config>& cs, const ExecutionSpace& ex,
                               const std::vector<std::string>& extra = {}, int repeats = 1, int rounds = 3);

// The reference run of a study with a profile (in this process): its profile. Throws
// std::runtime_error naming the reference when it does not run.
std::vector<double> make_reference(const Study& study, const ExecutionSpace& ex,
                                   const std::vector<std::string>& extra = {});

// This build's precision: "double" or "float".
std::string build_precision();

// Marks Result::pareto: ok results not dominated in (cost, error), cost = wall_s or cpu_s.
void mark_pareto(std::vector<Result>& results, bool use_cpu = false);

// The cheapest ok result with error <= tol; -1 when none.
int cheapest_meeting(const std::vector<Result>& results, double tol, bool use_cpu = false);

// Where dust.method = auto lands at one resolution: the method it chose (mapped to the study's
// labels), the matching result, and the cheapest ok result with an error no larger than the auto
// result's, ratio = cost(auto) / cost(that): `best` among the choices auto has (dust methods at
// the scene's kernel, precision and tva variable, any resolution), `best_any` among all results.
struct AutoPoint {
  int nx = 0;
  std::string method;  // the study's label for the choice
  std::string report;  // the choice's start-up report
  int result = -1;     // index of the auto configuration in results (-1: not among them)
  int best = -1;       // index of the cheapest result at least as accurate, among auto's choices
  double ratio = 0;
  int best_any = -1;   // the same among all results
  double ratio_any = 0;
};
std::string auto_method(const Study& study, int nx, const std::string& kernel, const ExecutionSpace& ex,
                        const std::vector<std::string>& extra, std::string* report = nullptr);
AutoPoint locate_auto(const Study& study, const std::vector<Result>& results, int nx, const std::string& kernel,
                      const std::string& precision, const ExecutionSpace& ex, const std::vector<std::string>& extra,
                      bool use_cpu = false);

// Cache: one CSV line per configuration, keyed by the label, a digest of the study's scene and
// the command-line overrides, and the binary that ran it (path, size and modification time).
std::string cache_key(const Study& study, const Config& c, const std::vector<std::string>& extra,
                      const std::string& binary);
std::string result_to_line(const Result& r);            // the fields after the key
bool result_from_line(const std::string& line, Result& r);  // inverse; false on a malformed line

}  // namespace mote::study
