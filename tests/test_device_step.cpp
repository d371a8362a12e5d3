// The whole step on the device (backend cuda, physics/src/device_solver.cpp) against the CPU
// (serial): Sod (1D hydro), the dusty wave with the full one fluid, terminal-velocity dust and
// two-fluid dust (explicit and implicit drag; 1D), the dust diffusion blob (3D, terminal
// velocity), the Orszag-Tang vortex (2D MHD, ideal and Ohmic), the
// non-ideal standing Alfven wave (1.5D: Ohmic, Hall, ambipolar super-time-stepped), every kernel,
// and the dusty disc with accretion (3D, heavy fluid and two-fluid), set up from their scenes, one
// step (and a few), every restart and output field compared particle by particle (matched by id,
// as the rebuild reorders both) to 1e-12 of the field's largest magnitude over its components
// (double; looser where a test says why). Label device: skipped, with the runtime's reason, where
// no GPU is usable.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "device_harness.hpp"
#include "harness.hpp"
#include "mote/app/app.hpp"
#include "mote/app/dust_auto.hpp"
#include "mote/app/snapshot_io.hpp"
#include "mote/backends/device.hpp"
#include "mote/backends/device_for.hpp"
#include "mote/physics/step_loops.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

// Largest relative difference over the restart and output fields (each component scaled by its
// largest magnitude on the CPU), with the positions of both runs matched by particle id.
double max_difference(Solver& cpu, Solver& gpu, std::string& worst) {
  const ParticleSet& a = std::as_const(cpu).particles();
  const ParticleSet& b = std::as_const(gpu).particles();
  EXPECT_EQ(a.size(), b.size());
  const std::size_t n = std::min(a.size(), b.size());
  std::vector<std::size_t> ia(n), ib(n);
  for (std::size_t i = 0; i < n; ++i) ia[i] = ib[i] = i;
  std::sort(ia.begin(), ia.end(), [&](std::size_t p, std::size_t q) { return a.id[p] < a.id[q]; });
  std::sort(ib.begin(), ib.end(), [&](std::size_t p, std::size_t q) { return b.id[p] < b.id[q]; });
  double diff = 0;
  for (std::size_t k = 0; k < a.nfields(); ++k) {
    const FieldRef f = a.handle(static_cast<int>(k));
    const FieldInfo& info = a.info(f);
    if (!info.output && !info.restart) continue;
    double scale = 0;  // over every component: a component zero but for rounding (B_x in 1.5D) is not scaled alone
    for (int c = 0; c < f.ncomp; ++c)
      for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::fabs(double(a.data(f, c)[i])));
    if (scale == 0) scale = 1;
    for (int c = 0; c < f.ncomp; ++c) {
      const Real* pa = a.data(f, c);
      const Real* pb = b.data(f, c);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(a.id[ia[i]], b.id[ib[i]]);
        const double d = std::fabs(double(pa[ia[i]]) - double(pb[ib[i]])) / scale;
        if (d > diff) {
          diff = d;
          worst = info.name + "[" + std::to_string(c) + "] of particle " + std::to_string(a.id[ia[i]]);
        }
      }
    }
  }
  return diff;
}

// The diagnostics of the device run against the CPU's, each within tol of its scale: the energies
// of the total energy's largest part, momenta and angular momentum of sum m |v| (times the
// largest |x| for the angular momentum), the others of their own size. The device computes them
// on its fields (collect_diagnostics), before anything brings the fields back: at most the
// reductions' results cross to the host.
void expect_same_diagnostics(const Diagnostics& dc, const Diagnostics& dg, double xmax, double tol, const char* form) {
  const double escale = std::max({std::fabs(dc.ekin), std::fabs(dc.etherm), std::fabs(dc.epot), std::fabs(dc.emag),
                                  std::fabs(dc.ekin_gas), std::fabs(dc.ekin_dust), 1e-300});
  const double pscale = std::max(dc.mom_scale, 1e-300);
  auto near = [&](const char* what, double a, double b, double scale) {
    EXPECT_LE(std::fabs(a - b), tol * scale) << form << ": " << what << " " << b << " on the device, " << a << " on the CPU";
  };
  auto own = [](double a) { return std::max(std::fabs(a), 1e-300); };
  near("time", dc.time, dg.time, own(dc.time));
  near("dt", dc.dt, dg.dt, own(dc.dt));
  for (auto [what, a, b] : {std::tuple{"ekin", dc.ekin, dg.ekin}, {"etherm", dc.etherm, dg.etherm}, {"epot", dc.epot, dg.epot},
                            {"etot", dc.etot, dg.etot}, {"emag", dc.emag, dg.emag}, {"epsi", dc.epsi, dg.epsi},
                            {"ekin_gas", dc.ekin_gas, dg.ekin_gas}, {"ekin_dust", dc.ekin_dust, dg.ekin_dust}})
    near(what, a, b, escale);
  for (int d = 0; d < 3; ++d) near("momentum", dc.mom[d], dg.mom[d], pscale);
  near("|momentum|", dc.totmom, dg.totmom, pscale);
  near("sum m |v|", dc.mom_scale, dg.mom_scale, pscale);
  near("angular momentum", dc.angmom, dg.angmom, pscale * std::max(xmax, 1.0));
  for (auto [what, a, b] : {std::tuple{"rhomax", dc.rhomax, dg.rhomax}, {"rhomean", dc.rhomean, dg.rhomean},
                            {"alphamax", dc.alphamax, dg.alphamax}, {"mass", dc.mass, dg.mass},
                            {"dust_mass", dc.dust_mass, dg.dust_mass}, {"eps_min", dc.eps_min, dg.eps_min},
                            {"eps_max", dc.eps_max, dg.eps_max}, {"divb_mean", dc.divb_mean, dg.divb_mean},
                            {"divb_max", dc.divb_max, dg.divb_max}})
    near(what, a, b, own(a));
}

// The device run against the CPU's: step count, time, dt, evaluations, list builds and the
// list's pairs, the diagnostics (computed on the device), every field.
void expect_same_run(const app::AppSpec& spec, Solver& cpu, Solver& gpu, int steps, double tol, const char* form) {
  {
    const std::size_t before = device::transfers().to_host_bytes;
    const Diagnostics dg = gpu.diagnostics();
    EXPECT_LT(device::transfers().to_host_bytes - before, 1024u) << form << ": the diagnostics brought fields back";
    const ParticleSet& ps = cpu.particles();
    double xmax = 0;
    for (int d = 0; d < cpu.dim(); ++d)
      for (std::size_t i = 0; i < ps.size(); ++i) xmax = std::max(xmax, std::fabs(double(ps.data(cpu.fields().x, d)[i])));
    expect_same_diagnostics(cpu.diagnostics(), dg, xmax, tol, form);
  }
  EXPECT_EQ(cpu.nsteps(), steps);
  EXPECT_EQ(gpu.nsteps(), steps) << form;
  EXPECT_NEAR(gpu.time(), cpu.time(), tol * cpu.time()) << form;
  EXPECT_NEAR(gpu.dt(), cpu.dt(), tol * cpu.dt()) << form;
  EXPECT_EQ(gpu.nderivs(), cpu.nderivs()) << form;
  EXPECT_EQ(gpu.sts_substeps(), cpu.sts_substeps()) << form;
  EXPECT_EQ(gpu.nrebuilds(), cpu.nrebuilds()) << form << ": list builds";
  EXPECT_EQ(gpu.neighbour_pairs(), cpu.neighbour_pairs()) << form << ": pairs in the list";
  std::string worst;
  const double d = max_difference(cpu, gpu, worst);
  std::printf("%s, %d step(s), %s: largest difference %.3g (%s); %lld list build(s), %zu pairs\n", spec.name.c_str(),
              steps, form, d, worst.c_str(), gpu.nrebuilds(), gpu.neighbour_pairs());
  EXPECT_LE(d, tol) << form << ": " << worst;
}

// The CPU run, then the device run twice: the force loop from the field arrays (the default) and
// from packed neighbour records (MOTE_DEVICE_FORCE_RECORDS=1), each against the CPU. Returns the
// CPU run and the default device run, for checks of their own.
auto expect_same_steps(const app::AppSpec& spec, std::vector<std::string> overrides, int steps, double tol) {
  overrides.push_back("run.nmax=" + std::to_string(steps));
  auto cpu = app::run_in_memory(spec, overrides, ExecutionSpace::serial());
  auto gpu = [&] {
    ScopedEnv arrays("MOTE_DEVICE_FORCE_RECORDS", "0");
    return app::run_in_memory(spec, overrides, ExecutionSpace::create(Backend::Cuda, 1));
  }();
  expect_same_run(spec, *cpu.solver, *gpu.solver, steps, tol, "force from the arrays");
  {
    ScopedEnv records("MOTE_DEVICE_FORCE_RECORDS", "1");
    auto rec = app::run_in_memory(spec, overrides, ExecutionSpace::create(Backend::Cuda, 1));
    expect_same_run(spec, *cpu.solver, *rec.solver, steps, tol, "force from records");
  }
  return std::make_pair(std::move(cpu), std::move(gpu));
}

// MOTE_DEVICE_FORCE_RECORDS takes 0 or 1; anything else is refused with the variable's name.
TEST(DeviceStep, ForceRecordsVariableIsChecked) {
  MOTE_REQUIRE_DEVICE();
  ScopedEnv bad("MOTE_DEVICE_FORCE_RECORDS", "yes");
  try {
    app::run_in_memory(problems::sod_spec(), {"setup.nx=50", "run.nmax=1"}, ExecutionSpace::create(Backend::Cuda, 1));
    ADD_FAILURE() << "MOTE_DEVICE_FORCE_RECORDS=yes was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MOTE_DEVICE_FORCE_RECORDS: expected 0 or 1, got 'yes'"), std::string::npos)
        << e.what();
  }
}

TEST(DeviceStep, SodOneStepMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::sod_spec(), {"setup.nx=200"}, 1, 1e-12);
}

TEST(DeviceStep, DustyWaveOneFluidOneStepMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  // amplitude 0.03 (A/k = 0.0048: every particle stays in the box): the wave's d(dv)/dt and
  // accelerations are a remainder of order A k h of the pressure sums, so their rounding relative
  // to them grows as 1/A. With the emulated device loops rounded without FMA contraction and the
  // CPU's with it, one step differs by 7.1e-11 at the default A = 1e-4, 9.0e-13 at 0.01 and
  // 3.0e-13 at 0.03 (ddeltav), where the same rounding on both gave 0; a GPU, which fuses where
  // nvcc chooses, would differ by more than 1e-12 at the default amplitude from rounding alone
  expect_same_steps(problems::dustywave_spec(), {"dust.method=one_fluid", "dust.K=1", "setup.amplitude=0.03"}, 1, 1e-12);
}

TEST(DeviceStep, OrszagTangOneStepMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::orszagtang_spec(), {"setup.nx=32"}, 1, 1e-12);
}

// The list check over several steps: at rest the absolute bound keeps the list; in a bulk flow
// the relative one (cell boxes, blocks of cells) does, on the device as on the host, and the two
// rebuild as often (expect_same_run): the device takes the list of the host's first evaluation.
TEST(DeviceStep, ListCheckKeepsTheListInABulkFlow) {
  MOTE_REQUIRE_DEVICE();
  for (const char* vb : {"0", "1"}) {
    SCOPED_TRACE(vb);
    auto runs = expect_same_steps(
        problems::box_spec(), {"setup.nx=10", "setup.vrandom=0.05", "run.tmax=10", std::string("setup.vbulk=") + vb}, 6, 1e-10);
    std::printf("box, vbulk %s, 6 steps: %lld list builds on the host, %lld on the device\n", vb,
                runs.first.solver->nrebuilds(), runs.second.solver->nrebuilds());
    EXPECT_LT(runs.first.solver->nrebuilds(), 3);
  }
}

// Device memory over a run (device::memory_use): steps that keep their list allocate nothing of
// the particles' size (less than 8 bytes a particle beyond what the run holds: on a GPU the
// reductions' partial results, a few kB) and hold after them what they held before; a step with a
// rebuild holds at its peak, beyond the larger of what it held before and after, no more than the
// list build's padded rows allow (at most twice the last list plus 8 entries a particle, the
// padding rule of device_neighbours.hpp), its counts and flags (12 bytes a particle) and its cells'
// radii (8 bytes a cell, at most 4 n + 64 cells); the run gives back every byte when it ends.
TEST(DeviceStep, StepsOnTheirListAllocateNothingAndTheRunGivesItsMemoryBack) {
  MOTE_REQUIRE_DEVICE();
  const std::size_t base = device::memory_use().bytes;
  {
    auto run = app::run_in_memory(problems::box_spec(), {"setup.nx=16", "setup.vrandom=0.05", "run.nmax=2"},
                                  ExecutionSpace::create(Backend::Cuda, 1));
    Solver& s = *run.solver;
    const std::size_t n = 16 * 16 * 16, held = device::memory_use().bytes;
    const std::size_t list = s.neighbour_pairs() * sizeof(LocalIndex) + (n + 1) * sizeof(std::uint64_t);
    EXPECT_GT(held - base, list + 100 * n) << "the fields and the list are resident";
    device::reset_memory_peak();
    const long long rb = s.nrebuilds();
    for (int k = 0; k < 3; ++k) s.step();
    ASSERT_EQ(s.nrebuilds(), rb) << "the steps kept their list";
    EXPECT_EQ(device::memory_use().bytes, held);
    EXPECT_LT(device::memory_use().peak_bytes - held, 8 * n);
    device::reset_memory_peak();
    const std::size_t last_pairs = s.neighbour_pairs();  // the padding rule's "last list"
    s.force_rebuild();
    s.step();
    const device::MemoryUse m = device::memory_use();
    std::printf("box of %zu particles on the device: %zu bytes a particle held, %zu at the peak of a step with a rebuild (the list %zu)\n",
                n, (held - base) / n, (m.peak_bytes - base) / n, list / n);
    const std::size_t pad = (2 * last_pairs + 8 * n) * sizeof(LocalIndex);
    EXPECT_LE(m.peak_bytes, std::max(held, m.bytes) + pad + 12 * n + 8 * (4 * n + 64));
  }
  EXPECT_EQ(device::memory_use().bytes, base);
}

// A value that goes non-finite on the device stops the run with a NonFiniteError, as on the CPU
// (test_apps.cpp): a NaN velocity in a restored state (the restart path, whose first step
// uploads the host's state) is carried by the first device step, and the step or check_finite()
// after it names it.
TEST(DeviceStep, NonFiniteValueStopsTheRunWithItsName) {
  MOTE_REQUIRE_DEVICE();
  const app::AppSpec spec = problems::sod_spec();
  const config::Scene scene = config::Scene::load(app::make_schema(spec), "", {"setup.nx=50", "run.tmax=0.01"});
  auto cpu = make_solver(spec.configure(scene), ExecutionSpace::serial());
  spec.setup(*cpu, scene);
  cpu->initialise();
  cpu->step();
  const io::Snapshot snap = app::make_snapshot(*cpu, "");
  auto gpu = make_solver(spec.configure(scene), ExecutionSpace::create(Backend::Cuda, 1));
  app::restore_snapshot(*gpu, snap, "(in memory)");
  ParticleSet& ps = gpu->particles();
  std::size_t k = 0;
  while (ps.id[k] != 17) ++k;
  ps.data(gpu->fields().v, 0)[k] = std::nan("");
  int stage = 0;
  try {
    gpu->step();
    stage = 1;
    gpu->check_finite();
    FAIL() << "no NonFiniteError";
  } catch (const NonFiniteError& e) {
    const std::string m = e.what();
    std::printf("device, %s: %s\n", stage ? "check_finite" : "step", m.c_str());
    EXPECT_NE(m.find("particle 17"), std::string::npos) << m;
    // the drift has carried it into 'xyz' by the rebuild's check; the clock is the run's
    EXPECT_NE(m.find("field 'xyz' (component 0)"), std::string::npos) << m;
    std::ostringstream t;
    t.precision(10);
    t << cpu->time();
    EXPECT_NE(m.find("t = " + t.str()), std::string::npos) << m;
  } catch (const std::exception& e) {
    FAIL() << "not a NonFiniteError: " << e.what();
  }
}

// The full one fluid's eps outside [0, 1] stops a device step as it stops the CPU's (the device
// check: two reductions, the fields back only then), with the same message: the particle of the
// smallest id, its eps, where and when.
TEST(DeviceStep, OneFluidEpsOutsideZeroOneStopsTheStepAsOnTheCpu) {
  MOTE_REQUIRE_DEVICE();
  const app::AppSpec spec = problems::dustybox_spec();
  const config::Scene scene = config::Scene::load(app::make_schema(spec), "", {"dust.method=one_fluid", "setup.nx=32"});
  auto ref = make_solver(spec.configure(scene), ExecutionSpace::serial());
  spec.setup(*ref, scene);
  ref->initialise();
  ref->step();
  const io::Snapshot snap = app::make_snapshot(*ref, "");
  auto stop_message = [&](const ExecutionSpace& ex) -> std::string {
    auto s = make_solver(spec.configure(scene), ex);
    app::restore_snapshot(*s, snap, "(in memory)");
    ParticleSet& ps = s->particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.id[i] == 20) ps.data(s->fields().dustevol)[i] = Real(-0.1);
      if (ps.id[i] == 7) ps.data(s->fields().dustevol)[i] = Real(1.25);
    }
    try {
      s->step();
    } catch (const NonFiniteError& e) {
      return e.what();
    }
    return "no NonFiniteError";
  };
  const std::string cpu = stop_message(ExecutionSpace::serial());
  const std::string gpu = stop_message(ExecutionSpace::create(Backend::Cuda, 1));
  std::printf("cpu: %s\ndevice: %s\n", cpu.c_str(), gpu.c_str());
  EXPECT_NE(cpu.find("dust fraction eps = 1.25 outside [0, 1] at particle 7 (x = "), std::string::npos) << cpu;
  EXPECT_EQ(gpu, cpu);
}

// The scene (its dust method resolved as the apps resolve it), a serial solver after one step of
// it and the restart file written then, for the restart tests below.
struct RestartFile {
  config::Scene scene;
  std::unique_ptr<Solver> ref;
  io::Snapshot snap;
};

RestartFile restart_after_one_step(const app::AppSpec& spec, const std::vector<std::string>& overrides) {
  RestartFile r;
  r.scene = app::resolve_dust_method(spec, config::Scene::load(app::make_schema(spec), "", overrides),
                                     ExecutionSpace::serial(), false);
  r.ref = make_solver(spec.configure(r.scene), ExecutionSpace::serial());
  spec.setup(*r.ref, r.scene);
  r.ref->initialise();
  r.ref->step();
  r.snap = app::make_snapshot(*r.ref, "");
  return r;
}

// A restart on the device: a state written after a CPU step and restored (app::restore_snapshot,
// as the apps' restart does) into a CPU and a device solver steps the same on both. With the
// implicit drag, the restore prepares the first kick's operator (the host's force_rebuild: the
// predictor copy, list, densities and sound speeds); before 2026-12-22 the device skipped that
// and its first step diverged (the disc's smoothing lengths did not converge).
void expect_same_restored_steps(const app::AppSpec& spec, const std::vector<std::string>& overrides, int steps,
                                double tol) {
  const RestartFile file = restart_after_one_step(spec, overrides);
  const config::Scene& scene = file.scene;
  const io::Snapshot& snap = file.snap;
  auto cpu = make_solver(spec.configure(scene), ExecutionSpace::serial());
  auto gpu = make_solver(spec.configure(scene), ExecutionSpace::create(Backend::Cuda, 1));
  app::restore_snapshot(*cpu, snap, "(in memory)");
  app::restore_snapshot(*gpu, snap, "(in memory)");
  for (int k = 0; k < steps; ++k) {
    cpu->step();
    gpu->step();
  }
  expect_same_run(spec, *cpu, *gpu, steps + 1, tol, "restored");
}

TEST(DeviceStep, RestoredRunMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_restored_steps(problems::sod_spec(), {"setup.nx=100"}, 3, 1e-12);
  expect_same_restored_steps(problems::orszagtang_spec(), {"setup.nx=32"}, 2, 1e-12);
  expect_same_restored_steps(
      problems::dustywave_spec(),
      {"dust.method=two_fluid", "dust.K=100", "dust.drag_integration=implicit", "setup.amplitude=0.01"}, 3, 1e-10);
  expect_same_restored_steps(problems::dustydisc_spec(),
                             {"setup.n=3000", "setup.r_in=10", "setup.r_out=60", "dust.method=two_fluid",
                              "setup.grain_size_cm=1", "external.accretion_radius=12", "run.tmax=1e30"},
                             2, 1e-10);
  // terminal-velocity dust (its diffusion step and validity counts), the full one fluid, heavy
  // dust with accretion, and super-time-stepped ambipolar diffusion
  expect_same_restored_steps(problems::dustydiffuse_spec(), {"setup.nx=12", "kernel.type=M4"}, 2, 1e-12);
  // (the one fluid at amplitude 0.03, as in its one-step test; three steps differ by 1.1e-12 with
  // and without FMA contraction, 5.5e-10 at the default amplitude. Since the Delta v sums carry
  // the grad-h factor 1/(Omega rho) (2026-12-24, for exact energy conservation) the emulation
  // built by g++ still gives 1.25e-12, but the one built by clang (scripts/device_race_check.sh)
  // 2.3e-11 in d eps/dt, a remainder, against 1.35e-12 before: rounding, since the same functor
  // runs on both sides and only the contraction differs, so the bound is 1e-10.)
  expect_same_restored_steps(problems::dustywave_spec(), {"dust.method=one_fluid", "dust.K=1", "setup.amplitude=0.03"}, 3,
                             1e-10);
  expect_same_restored_steps(problems::dustydisc_spec(),
                             {"setup.n=3000", "setup.r_in=10", "setup.r_out=60", "dust.method=heavy",
                              "external.accretion_radius=12", "run.tmax=1e30"},
                             2, 1e-10);
  expect_same_restored_steps(problems::mhdwave_spec(),
                             {"setup.nx=64", "kernel.type=M4", "setup.amplitude=0.05", "mhd.gamma_ad=50",
                              "mhd.rho_ion=1", "mhd.sts=true"},
                             3, 1e-9);
}

// The scene run in memory on the serial CPU and on the device (first and second).
auto run_on_cpu_and_device(const app::AppSpec& spec, const std::vector<std::string>& overrides) {
  return std::make_pair(app::run_in_memory(spec, overrides, ExecutionSpace::serial()),
                        app::run_in_memory(spec, overrides, ExecutionSpace::create(Backend::Cuda, 1)));
}

// A third of the particles (by id) written through particles(): v_x up by 0.01, u (where the
// scene has one) by 10 %.
void write_to_a_third(Solver& s) {
  ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.id[i] % 3 == 0) {
      ps.data(f.v, 0)[i] += Real(0.01);
      if (f.u.valid()) ps.data(f.u)[i] *= Real(1.1);
    }
}

// Writes through particles() take effect on the device as on the CPU: after two steps, a third
// of the particles (by id) are given other velocities (and thermal energies) on both, and the two
// steps after agree (with and without force_rebuild() after the writes; Sod, and the dusty wave
// with the implicit drag, whose operator the host then prepares). Reading (the const form, as a
// snapshot reads) leaves the device's state and list alone. Without force_rebuild() the device
// keeps its list and skin over the writes, as the CPU does: the steps after rebuild as often on
// both, and end with as many pairs. The same writes straight after initialise(), on the list the
// device took from the host's evaluation.
void expect_writes_reach_the_device(const app::AppSpec& spec, const std::vector<std::string>& scene, double tol) {
  for (const auto& [rebuild, nmax] : {std::pair{false, 2}, {true, 2}, {false, 0}}) {
    SCOPED_TRACE(std::string(rebuild ? "force_rebuild after the writes" : "no force_rebuild") + ", after " +
                 std::to_string(nmax) + " steps");
    std::vector<std::string> overrides = scene;
    overrides.push_back("run.nmax=" + std::to_string(nmax));
    auto [cpu, gpu] = run_on_cpu_and_device(spec, overrides);
    const long long rb = gpu.solver->nrebuilds(), rb_cpu = cpu.solver->nrebuilds();
    EXPECT_GT(std::as_const(*gpu.solver).particles().size(), 0u);
    for (Solver* s : {cpu.solver.get(), gpu.solver.get()}) {
      write_to_a_third(*s);  // (the dusty wave is isothermal: v only)
      if (rebuild) s->force_rebuild();
    }
    if (!rebuild) {
      EXPECT_EQ(gpu.solver->nrebuilds(), rb) << "reading and writing on the host rebuild nothing there";
    }
    for (int k = 0; k < 2; ++k) {
      cpu.solver->step();
      gpu.solver->step();
    }
    expect_same_run(spec, *cpu.solver, *gpu.solver, nmax + 2, tol, rebuild ? "written, rebuilt" : "written");
    std::printf("%s, %d steps, %s: %lld list builds in the two steps after the writes on the CPU, %lld on the device; %zu and %zu pairs\n",
                spec.name.c_str(), nmax, rebuild ? "force_rebuild" : "no force_rebuild", cpu.solver->nrebuilds() - rb_cpu,
                gpu.solver->nrebuilds() - rb, cpu.solver->neighbour_pairs(), gpu.solver->neighbour_pairs());
    EXPECT_EQ(gpu.solver->nrebuilds() - rb, cpu.solver->nrebuilds() - rb_cpu);
  }
}

TEST(DeviceStep, WritesThroughParticlesReachTheDevice) {
  MOTE_REQUIRE_DEVICE();
  expect_writes_reach_the_device(problems::sod_spec(), {"setup.nx=100"}, 1e-12);
  expect_writes_reach_the_device(
      problems::dustywave_spec(),
      {"dust.method=two_fluid", "dust.K=100", "dust.drag_integration=implicit", "setup.amplitude=0.01"}, 1e-10);
}

// A NaN or infinite position written through particles() between steps stops the next step on
// the device with the CPU's message (test_apps.cpp, NanPositionStopsTheStepThatWouldKeepItsList):
// the box at rest keeps its list on both, the write keeps the device's list too, and the list
// check counts the position as an infinite displacement (a max would drop a NaN), so the step
// rebuilds, and the rebuild's check names the particle, the field and the time.
TEST(DeviceStep, NonFinitePositionWrittenOnAKeptListStopsTheStepAsOnTheCpu) {
  MOTE_REQUIRE_DEVICE();
  for (const Real bad : {std::numeric_limits<Real>::quiet_NaN(), std::numeric_limits<Real>::infinity()}) {
    SCOPED_TRACE(bad);
    auto [cpu, gpu] = run_on_cpu_and_device(problems::box_spec(), {"setup.nx=10", "run.nmax=2"});
    std::string msg[2];
    Solver* solvers[2] = {cpu.solver.get(), gpu.solver.get()};
    for (int k = 0; k < 2; ++k) {
      ParticleSet& ps = solvers[k]->particles();
      std::size_t i = 0;
      while (ps.id[i] != 123) ++i;
      ps.data(solvers[k]->fields().x, 1)[i] = bad;
      try {
        solvers[k]->step();
        ADD_FAILURE() << (k ? "device" : "CPU") << ": no NonFiniteError";
      } catch (const NonFiniteError& e) {
        msg[k] = e.what();
      }
    }
    std::printf("position %g written: the CPU's step stops with \"%s\"; the device's, %s\n", double(bad),
                msg[0].c_str(), msg[1] == msg[0] ? "the same" : msg[1].c_str());
    EXPECT_NE(msg[0].find("particle 123 "), std::string::npos) << msg[0];
    EXPECT_NE(msg[0].find("field 'xyz' (component 1)"), std::string::npos) << msg[0];
    EXPECT_EQ(msg[1], msg[0]);
  }
}

// The calls a driver may make between steps act on the device as on the CPU: initialise() again
// (an evaluation of the run's current state, the counts going on), set_time/set_dt read back
// through diagnostics(), stream_crossing() after steps (the host's pairs of the current state:
// the device's order and, after an accretion, its size are not the host's list's),
// force_rebuild() after a read with the implicit drag (the rebuild reorders the device's
// particles, so the host's copy is stale), and neighbour_pairs() straight after initialise().
TEST(DeviceStep, CallsBetweenStepsActAsOnTheCpu) {
  MOTE_REQUIRE_DEVICE();
  {
    SCOPED_TRACE("initialise() after three steps");
    for (const auto& [spec, ov] :
         {std::pair{problems::sod_spec(), std::vector<std::string>{"setup.nx=100", "run.nmax=3"}},
          // t_s above the step from the start: the validity counts go on (amplitude 0.01, as the
          // terminal-velocity test below: the accelerations are a small remainder)
          {problems::dustywave_spec(), {"dust.method=tva", "dust.K=10", "setup.amplitude=0.01", "run.nmax=3"}}}) {
      auto [cpu, gpu] = run_on_cpu_and_device(spec, ov);
      for (Solver* s : {cpu.solver.get(), gpu.solver.get()}) {
        s->initialise();
        s->step();
      }
      expect_same_run(spec, *cpu.solver, *gpu.solver, 4, 1e-9, "initialised again");
      EXPECT_EQ(cpu.solver->nderivs(), 6);  // initialise, 3 steps, initialise, a step
      const DustValidity &vc = cpu.solver->dust_validity(), &vg = gpu.solver->dust_validity();
      EXPECT_EQ(vg.steps_ts_above_dt, vc.steps_ts_above_dt);
      EXPECT_EQ(vg.steps_diffusion_limited, vc.steps_diffusion_limited);
      EXPECT_EQ(vg.particles_ts_above_dt, vc.particles_ts_above_dt);
      EXPECT_DOUBLE_EQ(vg.time_first_violation, vc.time_first_violation);
    }
  }
  {
    SCOPED_TRACE("set_time and set_dt, then the diagnostics and a step");
    auto [cpu, gpu] = run_on_cpu_and_device(problems::sod_spec(), {"setup.nx=100", "run.nmax=0"});
    EXPECT_EQ(gpu.solver->neighbour_pairs(), cpu.solver->neighbour_pairs());
    EXPECT_GT(cpu.solver->neighbour_pairs(), 0u);
    for (Solver* s : {cpu.solver.get(), gpu.solver.get()}) {
      s->set_time(0.05);
      s->set_dt(1e-4);
    }
    const Diagnostics dg = gpu.solver->diagnostics();
    EXPECT_DOUBLE_EQ(dg.time, 0.05);
    EXPECT_DOUBLE_EQ(dg.dt, 1e-4);
    cpu.solver->step();
    gpu.solver->step();
    expect_same_run(problems::sod_spec(), *cpu.solver, *gpu.solver, 1, 1e-12, "clock set");
  }
  {
    SCOPED_TRACE("stream_crossing after steps that accrete");
    const auto spec = problems::dustydisc_spec();
    auto [cpu, gpu] =
        run_on_cpu_and_device(spec, {"setup.n=3000", "setup.r_in=10", "setup.r_out=60", "setup.grain_size_cm=0.1",
                                     "dust.method=one_fluid", "external.accretion_radius=12", "run.tmax=60", "run.nmax=3"});
    EXPECT_GT(cpu.solver->naccreted(), 0);
    EXPECT_EQ(gpu.solver->naccreted(), cpu.solver->naccreted());
    for (const double t_run : {1.0, 30.0}) {
      const StreamCrossing c = cpu.solver->stream_crossing(t_run), g = gpu.solver->stream_crossing(t_run);
      std::printf("disc, one fluid, after %lld accreted: stream crossing over t_run = %g: max -div xi %.6g (device "
                  "%.6g), dust mass folding %.4g (device %.4g)\n",
                  cpu.solver->naccreted(), t_run, c.max_fold, g.max_fold, c.mass_fraction, g.mass_fraction);
      EXPECT_GT(c.max_fold, 0.0);
      EXPECT_NEAR(g.max_fold, c.max_fold, 1e-10 * c.max_fold);
      EXPECT_NEAR(g.mass_fraction, c.mass_fraction, 1e-12);
    }
    // the query leaves the runs alone: the next steps still agree
    for (int k = 0; k < 2; ++k) {
      cpu.solver->step();
      gpu.solver->step();
    }
    expect_same_run(spec, *cpu.solver, *gpu.solver, 5, 1e-10, "after stream_crossing");
  }
  {
    SCOPED_TRACE("force_rebuild after a read, then a write, with the implicit drag");
    const auto spec = problems::dustywave_spec();
    auto [cpu, gpu] = run_on_cpu_and_device(spec, {"dust.method=two_fluid", "dust.K=100", "dust.drag_integration=implicit",
                                                   "setup.amplitude=0.01", "run.nmax=2"});
    for (Solver* s : {cpu.solver.get(), gpu.solver.get()}) {
      EXPECT_GT(std::as_const(*s).particles().size(), 0u);  // a snapshot's read
      s->force_rebuild();
    }
    // the device's rebuild reordered its particles (and refreshed the predictor): a read now
    // brings them back, where the host's copy from before would be in the old order
    const std::size_t before = device::transfers().to_host_bytes;
    EXPECT_GT(std::as_const(*gpu.solver).particles().size(), 0u);
    EXPECT_GT(device::transfers().to_host_bytes, before) << "the host's copy from before the rebuild was read";
    std::string worst;
    EXPECT_LE(max_difference(*cpu.solver, *gpu.solver, worst), 1e-10) << "after the rebuild: " << worst;
    for (Solver* s : {cpu.solver.get(), gpu.solver.get()}) write_to_a_third(*s);  // (isothermal: v only)
    for (int k = 0; k < 2; ++k) {
      cpu.solver->step();
      gpu.solver->step();
    }
    expect_same_run(spec, *cpu.solver, *gpu.solver, 4, 1e-10, "rebuilt after a read, then written");
  }
}

// The device's check (one loop and one reduction over every written component, device_solver.cpp)
// finds what the CPU's finds: a NaN at one particle in each written component in turn stops the
// device run with the message that stops the CPU run (from the restore, the step or
// check_finite() after it). The NaN goes into the restart file's array (a restart from a bad
// state), or, with in_state, into the restored state before the first step (every written
// component, output-only ones too: each of the device loop's slots is read). Not in_state with the
// implicit drag: the device also checks the state it takes before its first kick, where it
// builds its list, which the CPU checked at the restore (the same values, unless they were
// changed in between).
void expect_same_nonfinite_stops(const app::AppSpec& spec, const std::vector<std::string>& overrides, bool in_state) {
  const RestartFile file = restart_after_one_step(spec, overrides);
  const config::Scene& scene = file.scene;
  const io::Snapshot& snap = file.snap;
  const Solver& ref = *file.ref;
  std::size_t k17 = 0;
  while (snap.find_int64("iorig")->at(k17) != 17) ++k17;
  const auto stop_of = [&](Backend b, const std::string& field, int comp) {
    io::Snapshot bad = snap;
    if (!in_state)
      for (auto& a : bad.particle_real)
        if (a.name == field) a.data[k17 * a.ncomp + comp] = std::nan("");
    auto s = make_solver(spec.configure(scene), ExecutionSpace::create(b, 1));
    try {
      app::restore_snapshot(*s, bad, "(in memory)");
      if (in_state && !field.empty()) {
        ParticleSet& ps = s->particles();
        std::size_t k = 0;
        while (ps.id[k] != 17) ++k;
        ps.data(ps.find(field), comp)[k] = std::nan("");
      }
      s->step();
      s->check_finite();
    } catch (const NonFiniteError& e) {
      return std::string(e.what());
    } catch (const std::exception& e) {
      return std::string("not a NonFiniteError: ") + e.what();
    }
    return std::string("no error");
  };
  EXPECT_EQ(stop_of(Backend::Serial, "", 0), "no error");
  EXPECT_EQ(stop_of(Backend::Cuda, "", 0), "no error");
  const ParticleSet& ps = ref.particles();
  int ncomp = 0, ntried = 0, nstops = 0;
  for (std::size_t k = 0; k < ps.nfields(); ++k) {
    const FieldRef f = ps.handle(static_cast<int>(k));
    const FieldInfo& info = ps.info(f);
    if (!info.output && !info.restart) continue;
    ncomp += f.ncomp;
    if (!in_state && !info.restart) continue;  // a restart reads only these
    for (int c = 0; c < f.ncomp; ++c, ++ntried) {
      SCOPED_TRACE(info.name + "[" + std::to_string(c) + "]");
      const std::string cpu = stop_of(Backend::Serial, info.name, c);
      const std::string gpu = stop_of(Backend::Cuda, info.name, c);
      EXPECT_EQ(gpu, cpu);
      if (cpu.rfind("non-finite value", 0) == 0) {
        ++nstops;
        EXPECT_NE(cpu.find("particle 17"), std::string::npos) << cpu;
      }
      if (std::getenv("MOTE_TEST_VERBOSE")) std::printf("  NaN in %s[%d]: %s\n", info.name.c_str(), c, gpu.c_str());
    }
  }
  // a NaN put in a field that the step computes afresh (the density, say) is gone before the check
  EXPECT_GE(nstops, 2 * ref.dim() + 1) << "positions, velocity and h at least";
  const device::Launches l0 = device::launches();
  auto s = make_solver(spec.configure(scene), ExecutionSpace::create(Backend::Cuda, 1));
  app::restore_snapshot(*s, snap, "(in memory)");
  s->step();
  const device::Launches l1 = device::launches();
  s->check_finite();
  const device::Launches l2 = device::launches();
  std::printf("%s: a NaN %s in %d of %d components stops the run (of %d written); checked on the device in %zu "
              "loop(s) and %zu reduction(s)\n",
              spec.name.c_str(), in_state ? "in the state" : "in the restart file", nstops, ntried, ncomp,
              l2.loops - l1.loops, l2.reductions - l1.reductions);
  EXPECT_GT(l1.loops, l0.loops);
  const std::size_t nloops = (ncomp + loops::NonFinite::capacity - 1) / loops::NonFinite::capacity;
  EXPECT_EQ(l2.loops - l1.loops, nloops);
  EXPECT_EQ(l2.reductions - l1.reductions, nloops);
}

// check_finite's loop on the device (loops::NonFinite) against every slot: with n components, a
// NaN, an infinity of either sign, or none, in each component in turn, at one index, flags that
// index alone (a flag by reduction and every flag read back).
TEST(DeviceStep, NonFiniteLoopReadsEveryComponent) {
  MOTE_REQUIRE_DEVICE();
  const std::size_t n = 300;
  const int cap = loops::NonFinite::capacity;
  std::vector<device::Array<Real>> a;
  for (int c = 0; c < cap; ++c) a.emplace_back(std::vector<Real>(n, Real(1e300) * (c % 2 ? -1 : 1)));
  device::Array<double> out(n);
  const Real bads[] = {std::numeric_limits<Real>::quiet_NaN(), std::numeric_limits<Real>::infinity(),
                       -std::numeric_limits<Real>::infinity()};
  for (int ncomp : {1, 2, cap - 1, cap}) {
    loops::NonFinite nf;
    nf.ncomp = ncomp;
    nf.out = out.data();
    for (int c = 0; c < ncomp; ++c) nf.a[c] = a[c].data();
    device::parallel_for(n, nf);
    EXPECT_EQ(device::reduce_max(out.data(), n), 0.0) << ncomp << " finite components";
    for (int c = 0; c < ncomp; ++c)
      for (const Real bad : bads) {
        const std::size_t i = (37 * std::size_t(c) + 11) % n;
        const Real keep = Real(1e300) * (c % 2 ? -1 : 1);
        device::to_device(a[c].data() + i, &bad, sizeof(Real));
        device::parallel_for(n, nf);
        const std::vector<double> flags = out.host();
        for (std::size_t j = 0; j < n; ++j)
          ASSERT_EQ(flags[j], j == i ? 1.0 : 0.0)
              << "component " << c << " of " << ncomp << ", value " << bad << ", index " << j;
        device::to_device(a[c].data() + i, &keep, sizeof(Real));
      }
  }
}

TEST(DeviceStep, NonFiniteValueInAnyFieldStopsTheRunAsOnTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_nonfinite_stops(problems::orszagtang_spec(), {"setup.nx=16", "run.tmax=1"}, true);
  expect_same_nonfinite_stops(problems::orszagtang_spec(), {"setup.nx=16", "run.tmax=1"}, false);
  // heavy dust (dust.method = auto), the implicit drag, a point mass
  expect_same_nonfinite_stops(problems::dustydisc_spec(), {"setup.n=1000", "run.tmax=1e30"}, false);
  expect_same_nonfinite_stops(problems::dustywave_spec(), {"dust.method=one_fluid", "dust.K=1"}, true);
}

// Every kernel: the device loops are instantiated for each (physics/cuda/loops*.cu). Sod (1D)
// with each; the Orszag-Tang vortex (2D MHD) and the dust diffusion blob (3D, terminal velocity,
// its default kernel) with the quintic spline and a Wendland kernel.
TEST(DeviceStep, EveryKernelMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  for (const char* k : {"M4", "M5", "M6", "WendlandC2", "WendlandC4", "WendlandC6"}) {
    SCOPED_TRACE(k);
    expect_same_steps(problems::sod_spec(), {"setup.nx=200", std::string("kernel.type=") + k}, 1, 1e-12);
  }
  for (const char* k : {"M6", "WendlandC4"}) {
    SCOPED_TRACE(k);
    // psi, the cleaning field, is a remainder of its pair sums, so its rounding relative to its
    // largest value is the largest: 1.17e-12 with WendlandC4 where the CPU's loops are scalar and
    // built by clang (its std::experimental::simd fails cmake/simd_probe.cpp on AVX-512)
    expect_same_steps(problems::orszagtang_spec(), {"setup.nx=32", std::string("kernel.type=") + k}, 1, 1e-11);
    expect_same_steps(problems::dustydiffuse_spec(), {"setup.nx=10", std::string("kernel.type=") + k}, 1, 1e-12);
  }
}

// Terminal-velocity dust: the moving dusty wave (1D, s = sqrt(eps rho) and eps) and the dust
// diffusion blob (3D, particles fixed, where the diffusion step sets dt), with the validity counts.
void expect_same_validity(const app::AppSpec& spec, std::vector<std::string> overrides, int steps) {
  overrides.push_back("run.nmax=" + std::to_string(steps));
  auto [cpu, gpu] = run_on_cpu_and_device(spec, overrides);
  const DustValidity &vc = cpu.solver->dust_validity(), &vg = gpu.solver->dust_validity();
  EXPECT_EQ(vg.steps_diffusion_limited, vc.steps_diffusion_limited);
  EXPECT_EQ(vg.steps_ts_above_dt, vc.steps_ts_above_dt);
  EXPECT_EQ(vg.particles_ts_above_dt, vc.particles_ts_above_dt);
  EXPECT_NEAR(vg.max_ts_over_dt, vc.max_ts_over_dt, 1e-12 * vc.max_ts_over_dt);
}

TEST(DeviceStep, DustyWaveTerminalVelocityMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  // amplitude 0.03 (A/k = 0.0048: the set-up keeps every particle in the box): the wave's
  // accelerations and dust fluxes are a small remainder of O(1) pressure terms, and the device's
  // loops round differently from the CPU's (the emulation's without FMA contraction, a GPU's as nvcc
  // fuses), so 1e-11 after one step: measured with and without contraction, 4.0e-13 (s) and
  // 3.0e-12 (eps) at 0.03, where 0.01 gave 1.4e-12 and 9.6e-12
  for (const char* var : {"dust.variable=sqrt_rho_eps", "dust.variable=eps"}) {
    expect_same_steps(problems::dustywave_spec(), {"dust.method=tva", "dust.K=1000", "setup.amplitude=0.03", var}, 1, 1e-11);
    expect_same_steps(problems::dustywave_spec(), {"dust.method=tva", "dust.K=1000", "setup.amplitude=0.03", var}, 5, 1e-9);
  }
  // t_s above the step: counted alike (K = 10 gives t_s = 0.05, above dt)
  expect_same_validity(problems::dustywave_spec(), {"dust.method=tva", "dust.K=10"}, 3);
}

TEST(DeviceStep, DustyDiffuseTerminalVelocityMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::dustydiffuse_spec(), {"setup.nx=12", "kernel.type=M4"}, 1, 1e-12);
  expect_same_steps(problems::dustydiffuse_spec(), {"setup.nx=12", "kernel.type=M4", "dust.variable=eps"}, 1, 1e-12);
  expect_same_validity(problems::dustydiffuse_spec(), {"setup.nx=12", "kernel.type=M4"}, 3);
}

// Non-ideal MHD: the standing Alfven wave (1.5D) damped by Ohmic resistivity (explicit), with the
// Hall term, and damped by strong-coupling ambipolar diffusion super-time-stepped (6 substeps in 3
// steps); the Orszag-Tang vortex (2D) with Ohmic resistivity.
TEST(DeviceStep, NonIdealMhdMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  // the wave's longitudinal motion (div v, a_x) is second order in the amplitude, a remainder of
  // the magnetic and gas pressures: 1e-9 for the different roundings of the host's SIMD and the
  // device's scalar loops (measured at amplitude 0.05: Ohmic 9.9e-12, Hall 2.1e-10, ambipolar
  // 2.6e-11; at the default amplitude 1e-3 the ideal wave already differs by 1.3e-7)
  const app::AppSpec wave = problems::mhdwave_spec();
  const std::vector<std::string> base = {"setup.nx=64", "kernel.type=M4", "setup.amplitude=0.05"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    return extra;
  };
  expect_same_steps(wave, with({"mhd.eta_ohm=0.01"}), 3, 1e-9);
  expect_same_steps(wave, with({"mhd.eta_hall=0.01"}), 3, 1e-9);
  expect_same_steps(wave, with({"mhd.gamma_ad=50", "mhd.rho_ion=1", "mhd.sts=true"}), 3, 1e-9);
  expect_same_steps(problems::orszagtang_spec(), {"setup.nx=32", "mhd.eta_ohm=0.001"}, 1, 1e-12);
}

// A few steps (list kept, h iterated from the predicted h, switches integrated): rounding grows,
// slowly, from step to step.
TEST(DeviceStep, OrszagTangTenStepsStayClose) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::orszagtang_spec(), {"setup.nx=32"}, 10, 1e-10);
}

// Accretion onto the point mass (the disc, heavy-fluid dust; the inner edge inside the accretion
// radius, so particles go in the first step): the same particles removed, the same mass counted,
// and the survivors' steps the CPU's.
TEST(DeviceStep, AccretionMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  const std::vector<std::string> ov = {"setup.n=3000", "setup.r_in=10", "setup.r_out=60", "dust.method=heavy",
                                       "external.accretion_radius=12", "run.tmax=1e30"};
  const auto [cpu, gpu] = expect_same_steps(problems::dustydisc_spec(), ov, 3, 1e-10);
  EXPECT_GT(cpu.solver->naccreted(), 0);
  EXPECT_EQ(gpu.solver->naccreted(), cpu.solver->naccreted());
  EXPECT_EQ(gpu.solver->particles().size(), cpu.solver->particles().size());
  EXPECT_NEAR(gpu.solver->accreted_mass(), cpu.solver->accreted_mass(), 1e-12 * cpu.solver->accreted_mass());
  // a radius that takes every particle stops both runs with the same message (and the device
  // launches nothing over no particles)
  const auto stop_of = [](Backend b) {
    try {
      app::run_in_memory(problems::dustydisc_spec(),
                         {"setup.n=1000", "dust.method=heavy", "external.accretion_radius=1000", "run.nmax=3",
                          "run.tmax=1e30"},
                         ExecutionSpace::create(b, 1));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string c = stop_of(Backend::Serial);
  EXPECT_NE(c.find("every particle left (1000)"), std::string::npos) << c;
  EXPECT_EQ(stop_of(Backend::Cuda), c);
}

// Two-fluid dust (gas and dust particles, ordered gas first at each rebuild): the dusty wave (1D)
// with explicit drag (the drag step sets dt) and with the implicit drag operator in the kicks; the
// disc (3D, two-fluid cm grains, with accretion). (Not the dusty box: in a uniform mixture div v
// and the pressure accelerations are round-off, with no scale to compare them against.)
TEST(DeviceStep, TwoFluidMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  // amplitude 0.01: as with terminal-velocity dust, the accelerations are a small remainder of
  // O(1) pressure terms, and the host's SIMD drag loop and the device's scalar one round
  // differently (at the default 1e-4: 1.4e-10 after one step, 100 times the 0.01 figure)
  const char* amp = "setup.amplitude=0.01";
  expect_same_steps(problems::dustywave_spec(), {"dust.method=two_fluid", "dust.K=1", amp}, 1, 1e-11);
  expect_same_steps(problems::dustywave_spec(), {"dust.method=two_fluid", "dust.K=100", amp}, 5, 1e-10);
  expect_same_steps(problems::dustywave_spec(),
                    {"dust.method=two_fluid", "dust.K=100", "dust.drag_integration=implicit", amp}, 5, 1e-10);
  expect_same_steps(problems::dustydisc_spec(),
                    {"setup.n=3000", "setup.r_in=10", "setup.r_out=60", "dust.method=two_fluid", "setup.grain_size_cm=1",
                     "external.accretion_radius=12", "run.tmax=1e30"},
                    3, 1e-10);
}

// The heating of dusty adiabatic gas, on the device as on the CPU: the stirred box of
// DustTest.AdiabaticBoxConservesEnergy (3D, 8^3, eps = 0.5, random velocities 0.5, t_s = 0.02),
// where viscosity and drag heat the gas over the gas fraction, with every dust method, the
// explicit drag's work pass and the implicit drag's three passes; the same box at t_s = 0.002,
// where the explicit drag sets the step (dt = 0.9 t_s) and does most of the heating, and that at
// dust.drag_heating = rate (the dusty box itself is a lattice at rest, whose div v is round-off
// and compares to nothing); and the dusty field profile of
// MhdTest.OhmicHeatingOfDustyGasConservesEnergy (resistive and Ohmic heating over the gas
// fraction, the full one fluid's advection of B with the gas). Measured in the emulation over 3
// steps: the box within 4.7e-15 for every method; the field profile 4.0e-13 (heavy) and 1.2e-13
// (full), in div v, which in the 1.5D profile is a remainder of the magnetic and gas pressures,
// hence a bound of 1e-10 (NonIdealMhdMatchesTheCpu allows 1e-9 for the same reason).
TEST(DeviceStep, AdiabaticDustyGasMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  const std::vector<std::string> box = {"setup.nx=8", "setup.vrandom=0.5", "setup.dust_to_gas=1", "dust.ts=0.02", "run.tmax=1e30"};
  auto with = [](std::vector<std::string> ov, std::initializer_list<const char*> more) {
    ov.insert(ov.end(), more.begin(), more.end());
    return ov;
  };
  for (const char* m : {"dust.method=heavy", "dust.method=tva", "dust.method=one_fluid", "dust.method=two_fluid"})
    expect_same_steps(problems::box_spec(), with(box, {m}), 3, 1e-12);
  expect_same_steps(problems::box_spec(), with(box, {"dust.method=two_fluid", "dust.drag_integration=implicit"}), 3, 1e-12);
  expect_same_steps(problems::box_spec(), with(box, {"dust.method=two_fluid", "dust.ts=0.002"}), 3, 1e-12);
  expect_same_steps(problems::box_spec(), with(box, {"dust.method=two_fluid", "dust.ts=0.002", "dust.drag_heating=rate"}), 3,
                    1e-12);
  const std::vector<std::string> field = {"hydro.eos=adiabatic", "mhd.eta_ohm=0.2", "setup.Bx=0", "setup.amplitude=0.5",
                                          "setup.dust_to_gas=1", "run.tmax=1e30"};
  for (const char* m : {"dust.method=heavy", "dust.method=one_fluid"})
    expect_same_steps(problems::mhdwave_spec(), with(field, {m}), 3, 1e-10);
}

// Without the list cache (neighbours.cache = false) every step builds its list, on the device as
// on the CPU: the list of initialise() serves only the implicit drag's first kick, then each
// step rebuilds, and, with no skin, again wherever the density iteration grows an h beyond its
// list's radius (expect_same_run: as many builds, as many pairs).
TEST(DeviceStep, EveryStepRebuildsWithoutTheListCache) {
  MOTE_REQUIRE_DEVICE();
  const int steps = 3;
  auto sod = expect_same_steps(problems::sod_spec(), {"setup.nx=100", "neighbours.cache=false"}, steps, 1e-12);
  EXPECT_GE(sod.first.solver->nrebuilds(), 1 + steps) << "initialise() and every step";
  auto drag = expect_same_steps(problems::dustywave_spec(),
                                {"dust.method=two_fluid", "dust.K=100", "dust.drag_integration=implicit",
                                 "setup.amplitude=0.01", "neighbours.cache=false"},
                                steps, 1e-10);
  EXPECT_GE(drag.first.solver->nrebuilds(), 1 + steps) << "initialise() and every step";
}

}  // namespace
}  // namespace mote
