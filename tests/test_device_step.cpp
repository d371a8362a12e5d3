// The whole step on the device (backend cuda, physics/src/device_solver.cpp) against the CPU
// (serial): Sod (1D hydro), the dusty wave with the full one fluid (1D) and the Orszag-Tang vortex
// (2D MHD) set up from their scenes, one step (and a few), every restart and output field compared
// particle by particle (matched by id, as the rebuild reorders both) to 1e-12 of the field's
// largest magnitude (double). Label device: skipped, with the runtime's reason, where no GPU is
// usable; the refusals of scenes the device step does not cover run in a device build everywhere.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "device_harness.hpp"
#include "harness.hpp"
#include "mote/app/app.hpp"
#include "mote/backends/device.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

// Largest relative difference over the restart and output fields (each component scaled by its
// largest magnitude on the CPU), with the positions of both runs matched by particle id.
double max_difference(Solver& cpu, Solver& gpu, std::string& worst) {
  ParticleSet& a = cpu.particles();
  ParticleSet& b = gpu.particles();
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
    for (int c = 0; c < f.ncomp; ++c) {
      const Real* pa = a.data(f, c);
      const Real* pb = b.data(f, c);
      double scale = 0;
      for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::fabs(double(pa[i])));
      if (scale == 0) scale = 1;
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

void expect_same_steps(const app::AppSpec& spec, std::vector<std::string> overrides, int steps, double tol) {
  overrides.push_back("run.nmax=" + std::to_string(steps));
  auto cpu = app::run_in_memory(spec, overrides, ExecutionSpace::serial());
  auto gpu = app::run_in_memory(spec, overrides, ExecutionSpace::create(Backend::Cuda, 1));
  ASSERT_EQ(cpu.solver->nsteps(), steps);
  ASSERT_EQ(gpu.solver->nsteps(), steps);
  EXPECT_NEAR(gpu.solver->time(), cpu.solver->time(), tol * cpu.solver->time());
  EXPECT_NEAR(gpu.solver->dt(), cpu.solver->dt(), tol * cpu.solver->dt());
  std::string worst;
  const double d = max_difference(*cpu.solver, *gpu.solver, worst);
  std::printf("%s, %d step(s): largest difference %.3g (%s)\n", spec.name.c_str(), steps, d, worst.c_str());
  EXPECT_LE(d, tol) << worst;
  const Diagnostics dc = cpu.solver->diagnostics(), dg = gpu.solver->diagnostics();
  EXPECT_NEAR(dg.etot, dc.etot, tol * std::fabs(dc.etot));
}

TEST(DeviceStep, SodOneStepMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::sod_spec(), {"setup.nx=200"}, 1, 1e-12);
}

TEST(DeviceStep, DustyWaveOneFluidOneStepMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::dustywave_spec(), {"dust.method=one_fluid", "dust.K=1"}, 1, 1e-12);
}

TEST(DeviceStep, OrszagTangOneStepMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::orszagtang_spec(), {"setup.nx=32"}, 1, 1e-12);
}

// A few steps (list kept, h iterated from the predicted h, switches integrated): rounding grows,
// slowly, from step to step.
TEST(DeviceStep, OrszagTangTenStepsStayClose) {
  MOTE_REQUIRE_DEVICE();
  expect_same_steps(problems::orszagtang_spec(), {"setup.nx=32"}, 10, 1e-10);
}

TEST(DeviceStep, RefusesWhatItDoesNotCover) {
  if (!device::built()) GTEST_SKIP() << device::why();
  // refused before any device is touched, naming the key
  try {
    app::run_in_memory(problems::dustywave_spec(), {"dust.method=two_fluid", "run.nmax=0"},
                       ExecutionSpace::create(Backend::Cuda, 1));
    FAIL() << "two-fluid dust accepted on the device";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dust.method = two_fluid"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mote
