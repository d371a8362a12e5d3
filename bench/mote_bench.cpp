// mote-bench: throughput of the hydro solver (neighbour build, density with its h iteration, force,
// whole step) per backend, thread count, dimension, kernel and particle count, with a roofline-style
// pair rate and byte estimate and the memory per particle. Writes a table and a JSON record.
// A benchmark, not a test: it asserts nothing about timings (STYLE.md point 15).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "mote/backends/device.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/parallel.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/solver.hpp"
#include "mote/problems/problems.hpp"

#if __has_include("bench_git_hash.hpp")
#include "bench_git_hash.hpp"  // generated at build time by bench/git_hash.cmake
#endif
#ifndef MOTE_BENCH_GIT_HASH
#define MOTE_BENCH_GIT_HASH "unknown"
#endif
#ifndef MOTE_BENCH_FLAGS
#define MOTE_BENCH_FLAGS "unknown"
#endif
#ifndef MOTE_BENCH_BUILD_TYPE
#define MOTE_BENCH_BUILD_TYPE "unknown"
#endif
#ifndef MOTE_BENCH_VERSION
#define MOTE_BENCH_VERSION "unknown"
#endif

namespace {

using namespace mote;

// --- command line ----------------------------------------------------------------------------

struct Options {
  std::vector<Backend> backends{Backend::OpenMP};
  std::vector<int> threads;  // empty: every hardware thread
  std::vector<int> dims{3};
  std::vector<std::string> kernels{"M4"};
  std::vector<long long> sizes{32768};
  int steps = 5;
  int repeats = 3;
  double hfact = 0;  // 0: per-kernel default
  std::vector<std::string> overrides;  // --set key=value, passed to the scene
  std::string json = "bench.json";
  bool large = false, smoke = false, stream = true;
  bool mhd = false;  // the 3D Orszag-Tang slab with SPMHD instead of the hydro box
};

const char* usage =
    "usage: mote-bench [options]\n"
    "  --backend serial|threads|openmp|all   backends to run (default openmp; a list: serial,openmp)\n"
    "  --threads N[,M...]   thread counts for threads/openmp (default: all hardware threads)\n"
    "  --dim 1|2|3|all      dimension (default 3; 1D/2D use the periodic sound-wave slab)\n"
    "  --kernel NAME|all    M4 M5 M6 WendlandC2 WendlandC4 WendlandC6 (default M4; lists allowed)\n"
    "  --hfact X            smoothing-length factor (default 1.2, 1.0 for M5 and M6)\n"
    "  --n N[,M...]         approximate particle count (default 32768 = 32^3)\n"
    "  --large              3D sizes 1e4, 1e5, 48^3, 1e6, 1e7 (1e7 peaks at ~8 GB with M4, ~17 GB with M6)\n"
    "  --steps S            timed steps per repeat, after one warm-up step (default 5)\n"
    "  --repeats R          repeats; the median is reported (default 3)\n"
    "  --set key=value      extra scene override (repeatable), e.g. --set neighbours.skin=0.2\n"
    "  --json FILE          JSON output (default bench.json in the working directory)\n"
    "  --no-stream          skip the memory-bandwidth (triad) measurement\n"
    "  --mhd                SPMHD: the 3D Orszag-Tang slab (16 layers; cleaning, resistivity switch) instead of the box\n"
    "  --smoke              tiny run for ctest: N ~ 4000, 2 steps, 1 repeat, every backend, dims 1-3\n";

std::vector<std::string> split(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(s);
  while (std::getline(is, item, sep))
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw std::invalid_argument("empty list '" + s + "'");
  return out;
}

long long parse_count(const std::string& option, const std::string& s) {  // accepts 1e6 and 110592
  const double v = config::option_positive_real(option, s);
  if (!(v >= 1) || !(v < 9.2e18)) throw config::ConfigError(option + " '" + s + "': expected a count >= 1, e.g. 1e6");
  return std::llround(v);
}

Options parse(int argc, char** argv) {
  Options o;
  bool n_given = false, steps_given = false, repeats_given = false, backend_given = false,
       dim_given = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++k];
    };
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      std::exit(0);
    } else if (a == "--backend") {
      const std::string v = value();
      o.backends.clear();
      if (v == "all") {
        for (Backend b : enabled_backends())
          if (b != Backend::Cuda) o.backends.push_back(b);
      } else {
        for (const auto& s : split(v)) o.backends.push_back(parse_backend(s));
      }
      backend_given = true;
    } else if (a == "--threads") {
      o.threads.clear();
      for (const auto& s : split(value())) o.threads.push_back(int(config::option_whole_number("--threads", s)));
    } else if (a == "--dim") {
      const std::string v = value();
      o.dims.clear();
      if (v == "all") {
        o.dims = {1, 2, 3};
      } else {
        for (const auto& s : split(v)) {
          const int d = int(config::option_whole_number("--dim", s));
          if (d > 3) throw std::invalid_argument("--dim takes 1, 2, 3 or all");
          o.dims.push_back(d);
        }
      }
      dim_given = true;
    } else if (a == "--kernel") {
      const std::string v = value();
      o.kernels.clear();
      if (v == "all") {
        o.kernels = {"M4", "M5", "M6", "WendlandC2", "WendlandC4", "WendlandC6"};
      } else {
        for (const auto& s : split(v)) {
          parse_kernel(s);  // throws on an unknown name
          o.kernels.push_back(s);
        }
      }
    } else if (a == "--hfact") {
      o.hfact = config::option_positive_real("--hfact", value());
    } else if (a == "--n") {
      o.sizes.clear();
      for (const auto& s : split(value())) o.sizes.push_back(parse_count("--n", s));
      n_given = true;
    } else if (a == "--large") {
      o.large = true;
    } else if (a == "--steps") {
      o.steps = int(config::option_whole_number("--steps", value()));
      steps_given = true;
    } else if (a == "--repeats") {
      o.repeats = int(config::option_whole_number("--repeats", value()));
      repeats_given = true;
    } else if (a == "--set") {
      o.overrides.push_back(value());
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--no-stream") {
      o.stream = false;
    } else if (a == "--smoke") {
      o.smoke = true;
    } else if (a == "--mhd") {
      o.mhd = true;
    } else {
      throw std::invalid_argument("unknown option '" + a + "'\n" + usage);
    }
  }
  if (o.large && !n_given) o.sizes = {10000, 100000, 110592, 1000000, 10000000};
  if (o.smoke) {
    if (!n_given) o.sizes = {4000};
    if (!steps_given) o.steps = 2;
    if (!repeats_given) o.repeats = 1;
    if (!backend_given) {
      o.backends.clear();
      for (Backend b : enabled_backends())
        if (b != Backend::Cuda) o.backends.push_back(b);
    }
    if (!dim_given) o.dims = {1, 2, 3};
    o.stream = false;
  }
  return o;
}

// --- machine and process ---------------------------------------------------------------------

std::string cpu_model() {
  std::ifstream is("/proc/cpuinfo");
  std::string line;
  while (std::getline(is, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return line.substr(line.find_first_not_of(" \t", c + 1));
    }
  }
  return "unknown";
}

// A "VmHWM:   1234 kB" style line of /proc/self/status, in bytes (0 where unavailable).
std::size_t proc_status_bytes(const char* key) {
  std::ifstream is("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(is, line)) {
    if (line.rfind(k, 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(k.size()))) * 1024;
  }
  return 0;
}

// Returns freed heap to the system and resets the peak resident set (Linux: "5" > clear_refs), so
// each configuration's VmHWM is its own. Returns false where the reset is not available.
bool reset_peak_rss() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  std::ofstream os("/proc/self/clear_refs");
  if (!os) return false;
  os << "5";
  os.flush();
  return static_cast<bool>(os);
}

// Triad a = b + s c over arrays far larger than the last-level cache: the memory-bandwidth
// ceiling of the roofline. Bytes counted: 3 arrays x 8 bytes per element (no write-allocate).
double triad_gbps(const ExecutionSpace& ex) {
  const std::size_t n = std::size_t(1) << 22;  // 3 x 32 MiB
  std::vector<double> a(n), b(n), c(n);
  double* pa = a.data();
  double* pb = b.data();
  double* pc = c.data();
  parallel_for(ex, "stream::init", n, [=](std::size_t i) {
    pa[i] = 0;
    pb[i] = 1;
    pc[i] = 2;
  });
  double best = 1e30;
  for (int rep = 0; rep < 10; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    parallel_for(ex, "stream::triad", n, [=](std::size_t i) { pa[i] = pb[i] + 3.0 * pc[i]; });
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 3.0 * 8.0 * double(n) / best / 1e9;
}

// --- the benchmark of one configuration --------------------------------------------------------

struct Config {
  Backend backend;
  int threads;
  int dim;
  std::string kernel;
  long long n_requested;
  bool mhd = false;
};

struct Result {
  Config cfg;
  std::size_t n = 0;
  int steps = 0, repeats = 0;
  long long rebuilds = 0;         // natural rebuilds during the timed steps (all repeats)
  double hfact = 0;
  double seconds_per_step = 0;    // medians over repeats from here on
  double updates_per_s = 0, density_per_s = 0, force_per_s = 0;
  double neighbour_build_seconds = 0, neighbour_build_per_s = 0;
  double build_fraction_rebuild_step = 0;  // build time / time of a step that rebuilds
  double neigh_fraction_amortised = 0;     // neigh::* (checks + natural rebuilds) / step time
  double pairs_per_particle = 0;
  double pairs_density_per_s = 0, pairs_force_per_s = 0;
  double bytes_per_particle_step_est = 0, achieved_gbps_est = 0;
  double bytes_per_particle_fields = 0, bytes_per_particle_list = 0;
  std::size_t peak_rss_bytes = 0, rss_before_bytes = 0;
  double bytes_per_particle_process = 0;
  // the device backend: the bytes its arrays hold after the warm-up step, and their peaks during
  // the natural steps and during the steps with a forced rebuild (device::memory_use)
  std::size_t device_bytes = 0, device_peak_steps_bytes = 0, device_peak_rebuild_bytes = 0;
  bool device_pooled = false, device_sync = true;
  double device_allocations_per_step = 0, device_allocations_rebuild = 0;  // device arrays allocated
  double device_to_host_bytes_per_step = 0;  // copied back in the natural steps
  // loops and reductions launched (device::launches), in the natural steps and in a rebuilding one
  double device_loops_per_step = 0, device_reductions_per_step = 0;
  double device_loops_rebuild = 0, device_reductions_rebuild = 0;
  std::map<std::string, double> phase_seconds_per_step;  // profiler labels, natural steps
  std::map<std::string, double> build_phase_seconds;     // neigh::* labels of one rebuild
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double default_hfact(const std::string& kernel) {
  return (kernel == "M5" || kernel == "M6") ? 1.0 : 1.2;
}

// Profiler labels of a neighbour-list rebuild (neigh::check is the per-step validity test).
bool is_build_label(const std::string& label) {
  return label.rfind("neigh::", 0) == 0 && label != "neigh::check";
}

double sum_labels(const Profiler& p, bool (*pred)(const std::string&)) {
  double s = 0;
  for (const auto& [label, e] : p.entries())
    if (pred(label)) s += e.seconds;
  return s;
}

// Estimated compulsory memory traffic per particle per step, in bytes: every launch streams the
// per-particle fields it reads and writes once (neighbour fields are assumed to come from cache,
// which the Morton ordering makes likely), and each of the three pair passes (density, div v,
// force) streams the CSR list once. Counts follow physics/src/hydro_solver.cpp; a model, not a
// measurement (perf/likwid counters would give the real figure).
double bytes_per_particle_step(int D, double pairs_per_particle) {
  const double reals =
      (D + 3) + 3          // density: x, m, rlist, h in; h, rho, omega out
      + (2 * D + 4) + 1    // div v: x, v, m, h, rho, omega in; div v out
      + (2 * D + 8) + (D + 2)  // force: x, v, m, h, rho, omega, P, cs, u, alpha in; a, du/dt, vsig out
      + 2 + 2              // EOS: rho, u in; P, cs out
      + 2 * ((2 * D + 2) + (D + 1))  // two kicks: v, a, u, du/dt in; v, u out
      + (2 * D + 2) + (D + 1)        // drift: x, v, h, div v in; x, h out
      + (2 * D + 2) + (D + 1)        // predictor: v, a, u, du/dt in; v, u predicted out
      + 2                  // div v copy
      + (2 * D) + (2 * D + 2)  // list check: displacement, then with h and rlist
      + (D + 2);           // time step: h, vsig, a
  const double list = 3 * (sizeof(std::uint64_t) + pairs_per_particle * sizeof(LocalIndex));
  return reals * sizeof(Real) + list;
}

// --hfact, or the kernel's default
double hfact_of(const Config& c, const Options& o) { return o.hfact > 0 ? o.hfact : default_hfact(c.kernel); }

struct BenchScene {
  app::AppSpec spec;
  config::Scene scene;
};

// The scene of one configuration: the problem, its size and kernel, then the --set overrides.
// Throws config::ConfigError naming the key where an override is wrong.
BenchScene bench_scene(const Config& c, double hfact, const std::vector<std::string>& extra) {
  std::vector<std::string> ov;
  app::AppSpec spec;
  if (c.mhd) {
    // Orszag-Tang in a periodic slab of 16 layers (Phantom's reference: 113,664 particles)
    if (c.dim != 3) throw std::invalid_argument("--mhd runs the 3D slab (--dim 3)");
    spec = problems::orszagtang_spec();
    const long long nx = std::max(8LL, std::llround(std::sqrt(double(c.n_requested) / 16)));
    ov.push_back("setup.nx=" + std::to_string(nx));
    ov.push_back("setup.nz=16");
  } else if (c.dim == 3) {
    spec = problems::box_spec();
    const long long nx = std::max(4LL, std::llround(std::cbrt(double(c.n_requested))));
    ov.push_back("setup.nx=" + std::to_string(nx));
  } else {
    // nx x 8 slab in 2D, nx in 1D; the same dissipation and h tolerance as the 3D box, so that the
    // dimensions compare like with like.
    spec = problems::soundwave_spec();
    const long long per = c.dim == 2 ? 8 : 1;
    const long long nx = std::max(8LL, std::llround(double(c.n_requested) / double(per)));
    ov.push_back("setup.dim=" + std::to_string(c.dim));
    ov.push_back("setup.nx=" + std::to_string(nx));
    ov.push_back("visc.alpha=1");
    ov.push_back("visc.alpha_u=1");
    ov.push_back("hydro.tol_h=1e-6");
  }
  std::ostringstream hf;
  hf << std::setprecision(17) << hfact;
  ov.push_back("kernel.type=" + c.kernel);
  ov.push_back("hydro.hfact=" + hf.str());
  ov.insert(ov.end(), extra.begin(), extra.end());
  config::Scene sc = config::Scene::load(app::make_schema(spec), "", ov);
  return {std::move(spec), std::move(sc)};
}

std::unique_ptr<Solver> make_bench_solver(const Config& c, double hfact,
                                          const std::vector<std::string>& extra,
                                          const ExecutionSpace& ex) {
  const BenchScene b = bench_scene(c, hfact, extra);
  auto s = make_solver(b.spec.configure(b.scene), ex);
  b.spec.setup(*s, b.scene);
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Result run_config(const Config& c, const Options& o) {
  Result r;
  r.cfg = c;
  r.steps = o.steps;
  r.repeats = o.repeats;
  r.hfact = hfact_of(c, o);
  reset_peak_rss();
  r.rss_before_bytes = proc_status_bytes("VmRSS");
  {
    const ExecutionSpace ex = ExecutionSpace::create(c.backend, c.threads);
    auto s = make_bench_solver(c, r.hfact, o.overrides, ex);
    r.n = std::as_const(*s).particles().size();
    const double N = double(r.n);
    s->initialise();
    // warm-up: one step with a list build, so every loop the timed steps and the forced rebuild
    // run has run once (on a GPU: loaded, and the pool grown) whichever list initialise() left
    s->force_rebuild();
    s->step();
    Profiler& prof = *ex.profiler();
    const bool on_device = c.backend == Backend::Cuda;
    if (on_device) {
      r.device_bytes = device::memory_use().bytes;
      r.device_pooled = device::pooled();
      r.device_sync = device::sync_each_launch();
    }

    std::vector<double> step_s, dens_s, force_s, build_s, build_frac, neigh_frac;
    // list entries of the timed steps' lists (the forced rebuild below starts again from the
    // configured skin, so the list left at the end need not be the one the timed steps used)
    double pairs_timed = 0;
    std::map<std::string, std::vector<double>> phases, build_phases;
    for (int rep = 0; rep < o.repeats; ++rep) {
      // Natural steps: the list is rebuilt only when the skin is used up.
      prof.clear();
      if (on_device) device::reset_memory_peak();
      const std::size_t allocs0 = device::memory_use().allocations, down0 = device::transfers().to_host_bytes;
      const device::Launches l0 = device::launches();
      const long long rb0 = s->nrebuilds();
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < o.steps; ++k) {
        s->step();
        pairs_timed += double(s->neighbour_pairs());
      }
      const double wall = seconds_since(t0);
      r.rebuilds += s->nrebuilds() - rb0;
      step_s.push_back(wall / o.steps);
      dens_s.push_back(prof.seconds("hydro::density") / o.steps);
      // the force phase: hydro (or hydro + one-fluid dust) loop plus the two-fluid drag loop, and
      // the MHD terms (riding on the hydro loop, or alone)
      force_s.push_back((prof.seconds("hydro::force") + prof.seconds("hydro+dust::force") + prof.seconds("dust::drag") +
                         prof.seconds("hydro+mhd::force") + prof.seconds("mhd::force")) /
                        o.steps);
      neigh_frac.push_back(sum_labels(prof, [](const std::string& l) { return l.rfind("neigh::", 0) == 0; }) / wall);
      for (const auto& [label, e] : prof.entries()) phases[label].push_back(e.seconds / o.steps);
      // One step with a forced rebuild: the cost of building the list.
      if (on_device) {
        r.device_peak_steps_bytes = std::max(r.device_peak_steps_bytes, device::memory_use().peak_bytes);
        r.device_allocations_per_step += double(device::memory_use().allocations - allocs0) / (double(o.steps) * o.repeats);
        r.device_to_host_bytes_per_step += double(device::transfers().to_host_bytes - down0) / (double(o.steps) * o.repeats);
        const device::Launches l = device::launches();
        r.device_loops_per_step += double(l.loops - l0.loops) / (double(o.steps) * o.repeats);
        r.device_reductions_per_step += double(l.reductions - l0.reductions) / (double(o.steps) * o.repeats);
      }
      prof.clear();
      if (on_device) device::reset_memory_peak();
      const long long rb1 = s->nrebuilds();
      const std::size_t allocs1 = device::memory_use().allocations;
      const device::Launches l1 = device::launches();
      s->force_rebuild();
      const auto t1 = std::chrono::steady_clock::now();
      s->step();
      const double wall1 = seconds_since(t1);
      if (on_device) {
        r.device_peak_rebuild_bytes = std::max(r.device_peak_rebuild_bytes, device::memory_use().peak_bytes);
        r.device_allocations_rebuild += double(device::memory_use().allocations - allocs1) / o.repeats;
        const device::Launches l = device::launches();
        r.device_loops_rebuild += double(l.loops - l1.loops) / o.repeats;
        r.device_reductions_rebuild += double(l.reductions - l1.reductions) / o.repeats;
      }
      const long long nb = std::max(1LL, s->nrebuilds() - rb1);
      const double tb = sum_labels(prof, is_build_label) / double(nb);
      build_s.push_back(tb);
      for (const auto& [label, e] : prof.entries())
        if (is_build_label(label)) build_phases[label].push_back(e.seconds / double(nb));
      build_frac.push_back(tb * double(nb) / wall1);
    }
    s->check_finite();
    r.seconds_per_step = median(step_s);
    r.updates_per_s = N / r.seconds_per_step;
    const double td = median(dens_s), tf = median(force_s);
    r.density_per_s = td > 0 ? N / td : 0;
    r.force_per_s = tf > 0 ? N / tf : 0;
    r.neighbour_build_seconds = median(build_s);
    r.neighbour_build_per_s = r.neighbour_build_seconds > 0 ? N / r.neighbour_build_seconds : 0;
    r.build_fraction_rebuild_step = median(build_frac);
    r.neigh_fraction_amortised = median(neigh_frac);
    for (auto& [label, v] : phases) {
      while (v.size() < std::size_t(o.repeats)) v.push_back(0);  // label absent in some repeats
      r.phase_seconds_per_step[label] = median(v);
    }
    for (auto& [label, v] : build_phases) {
      while (v.size() < std::size_t(o.repeats)) v.push_back(0);
      r.build_phase_seconds[label] = median(v);
    }
    const double pairs = pairs_timed / double(std::max(1, o.steps * o.repeats));
    r.pairs_per_particle = pairs / N;
    r.pairs_density_per_s = td > 0 ? pairs / td : 0;
    r.pairs_force_per_s = tf > 0 ? pairs / tf : 0;
    r.bytes_per_particle_step_est = bytes_per_particle_step(c.dim, r.pairs_per_particle);
    r.achieved_gbps_est = r.bytes_per_particle_step_est * r.updates_per_s / 1e9;
    // The list's CSR arrays and the particles binned by cell (cell starts are few and left out).
    const double list_bytes = (N + 1) * sizeof(std::uint64_t) + pairs * sizeof(LocalIndex) + N * sizeof(LocalIndex);
    r.bytes_per_particle_list = list_bytes / N;
    r.bytes_per_particle_fields = double(std::as_const(*s).particles().bytes()) / N + r.bytes_per_particle_list;
    r.peak_rss_bytes = proc_status_bytes("VmHWM");
  }
  r.bytes_per_particle_process =
      r.peak_rss_bytes > r.rss_before_bytes ? double(r.peak_rss_bytes - r.rss_before_bytes) / double(r.n) : 0;
  return r;
}

// --- output ------------------------------------------------------------------------------------

std::string json_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

std::string num(double v) {  // JSON has no NaN or infinity
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

void write_json(std::ostream& os, const Options& o, const std::vector<Result>& results,
                const std::vector<std::pair<int, double>>& triad, bool rss_reset) {
  os << "{\n";
  os << "  \"mote_version\": \"" << MOTE_BENCH_VERSION << "\",\n";
  os << "  \"git_hash\": \"" << json_escape(MOTE_BENCH_GIT_HASH) << "\",\n";
  os << "  \"compiler\": \"" << json_escape(__VERSION__) << "\",\n";
  os << "  \"build_type\": \"" << json_escape(MOTE_BENCH_BUILD_TYPE) << "\",\n";
  os << "  \"flags\": \"" << json_escape(MOTE_BENCH_FLAGS) << "\",\n";
  os << "  \"precision\": \"" << (sizeof(Real) == sizeof(double) ? "double" : "float") << "\",\n";
  os << "  \"machine\": {\"hardware_threads\": " << hardware_threads() << ", \"cpu\": \""
     << json_escape(cpu_model()) << "\", \"stream_triad_gbps\": {";
  for (std::size_t k = 0; k < triad.size(); ++k)
    os << (k ? ", " : "") << "\"" << triad[k].first << "\": " << num(triad[k].second);
  os << "}},\n";
  os << "  \"options\": {\"steps\": " << o.steps << ", \"repeats\": " << o.repeats
     << ", \"smoke\": " << (o.smoke ? "true" : "false") << ", \"peak_rss_reset_per_config\": "
     << (rss_reset ? "true" : "false") << ", \"overrides\": [";
  for (std::size_t k = 0; k < o.overrides.size(); ++k)
    os << (k ? ", " : "") << "\"" << json_escape(o.overrides[k]) << "\"";
  os << "]},\n";
  os << "  \"results\": [";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    os << (k ? "," : "") << "\n    {";
    os << "\"backend\": \"" << backend_name(r.cfg.backend) << "\", \"threads\": " << r.cfg.threads
       << ", \"dim\": " << r.cfg.dim << ", \"kernel\": \"" << r.cfg.kernel << "\", \"hfact\": " << num(r.hfact)
       << ", \"n\": " << r.n << ", \"steps\": " << r.steps << ", \"repeats\": " << r.repeats
       << ", \"rebuilds\": " << r.rebuilds
       << ", \"rebuilds_per_step\": " << num(double(r.rebuilds) / (double(r.steps) * r.repeats)) << ",\n     \"seconds_per_step\": " << num(r.seconds_per_step)
       << ", \"updates_per_s\": " << num(r.updates_per_s) << ", \"density_per_s\": " << num(r.density_per_s)
       << ", \"force_per_s\": " << num(r.force_per_s)
       << ",\n     \"neighbour_build_seconds\": " << num(r.neighbour_build_seconds)
       << ", \"neighbour_build_per_s\": " << num(r.neighbour_build_per_s)
       << ", \"build_fraction_rebuild_step\": " << num(r.build_fraction_rebuild_step)
       << ", \"neigh_fraction_amortised\": " << num(r.neigh_fraction_amortised)
       << ",\n     \"pairs_per_particle\": " << num(r.pairs_per_particle)
       << ", \"pairs_density_per_s\": " << num(r.pairs_density_per_s)
       << ", \"pairs_force_per_s\": " << num(r.pairs_force_per_s)
       << ", \"bytes_per_particle_step_est\": " << num(r.bytes_per_particle_step_est)
       << ", \"achieved_gbps_est\": " << num(r.achieved_gbps_est)
       << ",\n     \"bytes_per_particle_fields\": " << num(r.bytes_per_particle_fields)
       << ", \"bytes_per_particle_list\": " << num(r.bytes_per_particle_list)
       << ", \"peak_rss_bytes\": " << r.peak_rss_bytes << ", \"rss_before_bytes\": " << r.rss_before_bytes
       << ", \"bytes_per_particle_process\": " << num(r.bytes_per_particle_process);
    if (r.cfg.backend == Backend::Cuda)
      os << ",\n     \"device_pool\": " << (r.device_pooled ? "true" : "false")
         << ", \"device_sync_each_launch\": " << (r.device_sync ? "true" : "false") << ", \"device_bytes\": " << r.device_bytes
         << ", \"device_peak_steps_bytes\": " << r.device_peak_steps_bytes
         << ", \"device_peak_rebuild_bytes\": " << r.device_peak_rebuild_bytes
         << ", \"device_bytes_per_particle\": " << num(double(r.device_bytes) / double(r.n))
         << ", \"device_peak_bytes_per_particle\": "
         << num(double(std::max(r.device_peak_steps_bytes, r.device_peak_rebuild_bytes)) / double(r.n))
         << ", \"device_allocations_per_step\": " << num(r.device_allocations_per_step)
         << ", \"device_allocations_rebuild_step\": " << num(r.device_allocations_rebuild)
         << ", \"device_to_host_bytes_per_step\": " << num(r.device_to_host_bytes_per_step)
         << ", \"device_loops_per_step\": " << num(r.device_loops_per_step)
         << ", \"device_reductions_per_step\": " << num(r.device_reductions_per_step)
         << ", \"device_loops_rebuild_step\": " << num(r.device_loops_rebuild)
         << ", \"device_reductions_rebuild_step\": " << num(r.device_reductions_rebuild);
    os
       << ",\n     \"phase_seconds_per_step\": {";
    bool first = true;
    for (const auto& [label, sec] : r.phase_seconds_per_step) {
      os << (first ? "" : ", ") << "\"" << json_escape(label) << "\": " << num(sec);
      first = false;
    }
    os << "},\n     \"build_phase_seconds\": {";
    first = true;
    for (const auto& [label, sec] : r.build_phase_seconds) {
      os << (first ? "" : ", ") << "\"" << json_escape(label) << "\": " << num(sec);
      first = false;
    }
    os << "}}";
  }
  os << "\n  ]\n}\n";
}

void print_header(std::ostream& os) {
  os << std::left << std::setw(8) << "backend" << std::right << std::setw(4) << "thr" << std::setw(4) << "dim"
     << std::setw(11) << "kernel" << std::setw(10) << "N" << std::setw(4) << "rb" << std::setw(10) << "s/step"
     << std::setw(10) << "upd/s" << std::setw(10) << "dens/s" << std::setw(10) << "force/s" << std::setw(10)
     << "nbuild/s" << std::setw(7) << "build%" << std::setw(10) << "prs_d/s" << std::setw(10) << "prs_f/s"
     << std::setw(7) << "B/p/st" << std::setw(8) << "GB/s" << std::setw(9) << "peakMB" << std::setw(8)
     << "B/p rss" << std::setw(8) << "B/p fld" << "\n";
}

void print_row(std::ostream& os, const Result& r) {
  auto sci = [](double v) {
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
  };
  os << std::left << std::setw(8) << backend_name(r.cfg.backend) << std::right << std::setw(4) << r.cfg.threads
     << std::setw(4) << r.cfg.dim << std::setw(11) << r.cfg.kernel << std::setw(10) << r.n << std::setw(4)
     << r.rebuilds << std::setw(10) << sci(r.seconds_per_step) << std::setw(10) << sci(r.updates_per_s)
     << std::setw(10) << sci(r.density_per_s) << std::setw(10) << sci(r.force_per_s) << std::setw(10)
     << sci(r.neighbour_build_per_s) << std::setw(7) << std::fixed << std::setprecision(1)
     << 100 * r.build_fraction_rebuild_step << std::defaultfloat << std::setw(10) << sci(r.pairs_density_per_s)
     << std::setw(10) << sci(r.pairs_force_per_s) << std::setw(7) << std::llround(r.bytes_per_particle_step_est)
     << std::setw(8) << sci(r.achieved_gbps_est) << std::setw(9) << std::llround(r.peak_rss_bytes / 1048576.0)
     << std::setw(8) << std::llround(r.bytes_per_particle_process) << std::setw(8)
     << std::llround(r.bytes_per_particle_fields) << "\n";
}

void print_phases(std::ostream& os, const Result& r, const std::map<std::string, double>& phases,
                  const char* what) {
  std::vector<std::pair<double, std::string>> v;
  double total = 0;
  for (const auto& [label, sec] : phases) {
    v.emplace_back(sec, label);
    total += sec;
  }
  std::sort(v.rbegin(), v.rend());
  os << "  " << what << " (" << backend_name(r.cfg.backend) << " x" << r.cfg.threads << ", " << r.cfg.dim << "D "
     << r.cfg.kernel << ", N=" << r.n << "), ms and share of the labelled time:";
  int k = 0;
  for (const auto& [sec, label] : v) {
    if (k++ % 3 == 0) os << "\n   ";
    std::ostringstream cell;
    cell << label << " " << std::fixed << std::setprecision(2) << 1e3 * sec << " (" << std::setprecision(1)
         << (total > 0 ? 100 * sec / total : 0) << "%)";
    os << " " << std::left << std::setw(34) << cell.str() << std::right;
  }
  os << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "mote-bench: " << e.what() << "\n";
    return 2;
  }
  if (o.threads.empty()) o.threads = {hardware_threads()};
  for (long long n : o.sizes)
    if (n >= 5000000)
      std::cerr << "mote-bench: warning: N = " << n << " needs about " << std::llround(n * 0.8e-6)
                << " GB of memory at its peak (about 0.8 kB per particle with M4, 1.7 kB with M6)\n";

  std::vector<Config> configs;
  for (Backend b : o.backends) {
    const std::vector<int> thr = b == Backend::Serial ? std::vector<int>{1} : o.threads;
    for (int t : thr)
      for (int d : o.dims)
        for (const auto& k : o.kernels)
          for (long long n : o.sizes) configs.push_back({b, t, d, k, n, o.mhd});
  }
  // every configuration's scene loads before the first measurement: a wrong --set key or value
  // (or --mhd with another dimension) is bad input, refused at once, not a failure after minutes
  try {
    for (const Config& c : configs) {
      const BenchScene b = bench_scene(c, hfact_of(c, o), o.overrides);
      b.spec.configure(b.scene);  // what the keys allow but the problem cannot run (alpha_min > alpha_max)
    }
  } catch (const std::exception& e) {
    std::cerr << "mote-bench: " << e.what() << "\n";
    return 2;
  }

  std::cout << "mote-bench " << MOTE_BENCH_VERSION << " (" << MOTE_BENCH_GIT_HASH << "), " << cpu_model() << ", "
            << hardware_threads() << " hardware threads, " << (sizeof(Real) == 8 ? "double" : "float")
            << ", " << o.steps << " steps x " << o.repeats << " repeats (median)\n";
  std::vector<std::pair<int, double>> triad;
  if (o.stream) {
    std::vector<int> tt{1};
    if (hardware_threads() > 1) tt.push_back(hardware_threads());
    const Backend tb = backend_enabled(Backend::OpenMP) ? Backend::OpenMP : Backend::Serial;
    for (int t : tt) {
      if (tb == Backend::Serial && t > 1) continue;
      triad.emplace_back(t, triad_gbps(ExecutionSpace::create(tb, t)));
      std::cout << "triad bandwidth, " << t << " thread(s): " << std::setprecision(3) << triad.back().second
                << " GB/s\n";
    }
  }
  const bool rss_reset = reset_peak_rss();
  if (!rss_reset) std::cout << "note: peak RSS cannot be reset here; peakMB is the process peak so far\n";

  std::vector<Result> results;
  print_header(std::cout);
  for (const Config& c : configs) {
    try {
      results.push_back(run_config(c, o));
      print_row(std::cout, results.back());
    } catch (const std::exception& e) {
      std::cerr << "mote-bench: " << backend_name(c.backend) << " x" << c.threads << " " << c.dim << "D "
                << c.kernel << " N=" << c.n_requested << ": " << e.what() << "\n";
      return 1;
    }
    std::cout.flush();
  }
  for (const Result& r : results) {
    print_phases(std::cout, r, r.phase_seconds_per_step, "step phases");
    print_phases(std::cout, r, r.build_phase_seconds, "one list build");
    if (r.cfg.backend == Backend::Cuda) {
      const double N = double(r.n), mb = 1048576.0;
      std::cout << "  device memory (N=" << r.n << ", " << (r.device_pooled ? "pooled" : "not pooled")
                << "): held after a step " << std::llround(r.device_bytes / mb) << " MiB ("
                << std::llround(r.device_bytes / N) << " B/particle); peak in the steps "
                << std::llround(r.device_peak_steps_bytes / N) << " B/particle, in a rebuilding step "
                << std::llround(r.device_peak_rebuild_bytes / N) << " B/particle; arrays allocated "
                << num(r.device_allocations_per_step) << " a step, " << num(r.device_allocations_rebuild)
                << " in a rebuilding step; " << num(r.device_to_host_bytes_per_step) << " bytes back to the host a step\n"
                << "  device launches: " << num(r.device_loops_per_step) << " loops and "
                << num(r.device_reductions_per_step) << " reductions a step, " << num(r.device_loops_rebuild)
                << " and " << num(r.device_reductions_rebuild) << " in a rebuilding step\n";
    }
  }
  std::cout << "columns: rb natural rebuilds in the timed steps; build% list build / a rebuilding step;\n"
               "  prs_d/s, prs_f/s neighbour-list entries per second in density and force; B/p/st modelled\n"
               "  bytes per particle per step and GB/s that figure times upd/s; B/p rss (peak RSS - RSS\n"
               "  before set-up) / N; B/p fld (particle fields + neighbour list) / N\n";

  std::ofstream js(o.json);
  if (!js) {
    std::cerr << "mote-bench: cannot write '" << o.json << "'\n";
    return 1;
  }
  write_json(js, o, results, triad, rss_reset);
  std::cout << "wrote " << o.json << "\n";
  return 0;
}
