// Bit-reproducibility (STYLE.md 7, 14): (a) a run gives the same bits on every backend and thread
// count as on the serial one (3D box, 1D Sod); (b) a run restarted from a snapshot ends with the
// same bits as the uninterrupted run (mote-sod in 1D, mote-box in 3D on the threads backend).
// Accuracy bounds live in test_problems; here only equality is asserted.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "harness.hpp"
#include "mote/io/io.hpp"
#include "mote/problems/problems.hpp"

#ifndef MOTE_SOD_BIN
#error "MOTE_SOD_BIN (path of mote-sod) must be defined by the build"
#endif
#ifndef MOTE_BOX_BIN
#error "MOTE_BOX_BIN (path of mote-box) must be defined by the build"
#endif

namespace mote {
namespace {

namespace fs = std::filesystem;

// The state compared bit for bit, in the solver's particle order.
struct State {
  double time = 0;
  long long nsteps = 0;
  std::vector<std::int64_t> id;
  std::map<std::string, std::vector<std::vector<Real>>> fields;  // name -> components
};

State capture(Solver& s) {
  State st;
  st.time = s.time();
  st.nsteps = s.nsteps();
  ParticleSet& ps = s.particles();
  st.id = ps.id;
  const HydroFields& f = s.fields();
  const std::pair<const char*, FieldRef> wanted[] = {{"xyz", f.x},          {"vxyz", f.v},   {"u", f.u},
                                                     {"h", f.h},            {"dustfrac", f.eps},
                                                     {"deltavxyz", f.deltav}, {"dustevol", f.dustevol}};
  for (const auto& [name, h] : wanted) {
    if (!h.valid()) continue;
    auto& comps = st.fields[name];
    for (int c = 0; c < h.ncomp; ++c) comps.emplace_back(ps.data(h, c), ps.data(h, c) + ps.size());
  }
  return st;
}

// Every field of `got` equals `ref` exactly, particle by particle matched by id; also reports
// whether the particle order itself is the same (all spaces should reorder identically).
void expect_bit_identical(const State& ref, const State& got) {
  ASSERT_EQ(got.nsteps, ref.nsteps);
  EXPECT_EQ(got.time, ref.time);
  ASSERT_EQ(got.id.size(), ref.id.size());
  EXPECT_EQ(got.id, ref.id) << "the particle order differs from the serial run's";
  std::unordered_map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < got.id.size(); ++i) where[got.id[i]] = i;
  ASSERT_EQ(where.size(), got.id.size()) << "duplicate particle ids";
  ASSERT_EQ(got.fields.size(), ref.fields.size());
  for (const auto& [name, rc] : ref.fields) {
    const auto& gc = got.fields.at(name);
    ASSERT_EQ(gc.size(), rc.size()) << name;
    std::size_t ndiff = 0;
    for (std::size_t c = 0; c < rc.size(); ++c)
      for (std::size_t i = 0; i < ref.id.size(); ++i) {
        const auto it = where.find(ref.id[i]);
        ASSERT_NE(it, where.end()) << "particle " << ref.id[i] << " missing";
        if (gc[c][it->second] != rc[c][i] && ndiff++ < 5)
          ADD_FAILURE() << name << "[" << c << "] of particle " << ref.id[i] << ": " << gc[c][it->second]
                        << " != serial " << rc[c][i];
      }
    EXPECT_EQ(ndiff, 0u) << name << ": values differing from the serial run";
  }
}

const std::vector<std::string> box_overrides = {"setup.nx=12", "run.nmax=4", "run.tmax=1"};
const std::vector<std::string> sod_overrides = {"setup.nx=200", "run.tmax=0.05"};

// The serial reference of each scene, run once per process.
const State& serial_state(const std::string& which) {
  static std::map<std::string, State> cache;
  auto it = cache.find(which);
  if (it == cache.end()) {
    const ExecutionSpace ex = ExecutionSpace::serial();
    app::InMemoryRun r = which == "box" ? app::run_in_memory(problems::box_spec(), box_overrides, ex)
                                        : app::run_in_memory(problems::sod_spec(), sod_overrides, ex);
    it = cache.emplace(which, capture(*r.solver)).first;
  }
  return it->second;
}

class BitReproducible : public test::EverySpace {};

TEST_P(BitReproducible, Box3DMatchesSerial) {
  const State& ref = serial_state("box");
  ASSERT_EQ(ref.nsteps, 4);
  ASSERT_EQ(ref.id.size(), 12u * 12 * 12);
  app::InMemoryRun r = app::run_in_memory(problems::box_spec(), box_overrides, ex);
  expect_bit_identical(ref, capture(*r.solver));
}

// Dusty boxes: every dust method gives the serial bits on every space.
TEST_P(BitReproducible, DustyBox3DMatchesSerialEveryMethod) {
  for (const std::string m : {"one_fluid", "tva", "heavy", "two_fluid", "two_fluid_implicit"}) {
    SCOPED_TRACE(m);
    std::vector<std::string> ov = box_overrides;
    ov.insert(ov.end(), {"setup.nx=8", "setup.dust_to_gas=1", "dust.ts=0.01", "setup.vrandom=0.1",
                         "dust.method=" + (m == "two_fluid_implicit" ? std::string("two_fluid") : m),
                         std::string("dust.drag_integration=") + (m == "two_fluid_implicit" ? "implicit" : "explicit")});
    app::InMemoryRun ref = app::run_in_memory(problems::box_spec(), ov, ExecutionSpace::serial());
    app::InMemoryRun r = app::run_in_memory(problems::box_spec(), ov, ex);
    expect_bit_identical(capture(*ref.solver), capture(*r.solver));
  }
}

// A bulk flow (Mach ~1 along the diagonal) over the random velocities: the relative list check
// keeps the list as long as at rest (the absolute one rebuilt every step), and every space keeps
// and rebuilds the same lists and gives the serial bits.
TEST_P(BitReproducible, BulkFlowBox3DKeepsItsListOnEverySpace) {
  auto run = [&](const ExecutionSpace& on, const char* vbulk) {
    std::vector<std::string> ov = {"setup.nx=12", "run.nmax=8", "run.tmax=10", "setup.vrandom=0.05"};
    ov.push_back(std::string("setup.vbulk=") + vbulk);
    return app::run_in_memory(problems::box_spec(), ov, on);
  };
  app::InMemoryRun rest = run(ExecutionSpace::serial(), "0");
  app::InMemoryRun ref = run(ExecutionSpace::serial(), "1");
  app::InMemoryRun r = run(ex, "1");
  ASSERT_EQ(ref.solver->nsteps(), 8);
  std::printf("bulk-flow box, 8 steps: %lld list builds at rest, %lld in the flow\n", rest.solver->nrebuilds(),
              ref.solver->nrebuilds());
  EXPECT_LE(ref.solver->nrebuilds(), rest.solver->nrebuilds() + 1);
  EXPECT_LT(ref.solver->nrebuilds(), 5) << "the bulk flow spent the skin";
  EXPECT_EQ(r.solver->nrebuilds(), ref.solver->nrebuilds());
  expect_bit_identical(capture(*ref.solver), capture(*r.solver));
}

TEST_P(BitReproducible, Sod1DMatchesSerial) {
  const State& ref = serial_state("sod");
  ASSERT_NEAR(ref.time, 0.05, 1e-12);
  app::InMemoryRun r = app::run_in_memory(problems::sod_spec(), sod_overrides, ex);
  expect_bit_identical(ref, capture(*r.solver));
}

MOTE_INSTANTIATE_EVERY_SPACE(BitReproducible);

// ---- restart -------------------------------------------------------------------------------

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class Restart : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("mote_test_restart_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
    else std::cout << "kept " << dir_ << " for inspection\n";
  }

  // Runs the binary, output in dir_/<tag>.log; returns the exit status.
  int run(const std::string& bin, const std::vector<std::string>& args, const std::string& tag) {
    std::string cmd = quote(bin);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " > " + quote((dir_ / (tag + ".log")).string()) + " 2>&1";
    const int ws = std::system(cmd.c_str());
    return (ws != -1 && WIFEXITED(ws)) ? WEXITSTATUS(ws) : -1;
  }
  std::string log(const std::string& tag) const {
    std::ifstream is(dir_ / (tag + ".log"));
    return std::string(std::istreambuf_iterator<char>(is), {});
  }

  // Runs uninterrupted to the end, then restarts from snapshot 1 into another directory, and
  // compares the final snapshots (snap_00002.h5) bit for bit.
  void check(const std::string& bin, const std::vector<std::string>& scene,
             const std::vector<std::string>& flags) {
    const std::string full = (dir_ / "full").string(), rest = (dir_ / "restarted").string();
    std::vector<std::string> a = scene;
    a.insert(a.end(), flags.begin(), flags.end());
    a.insert(a.end(), {"--out", full});
    ASSERT_EQ(run(bin, a, "full"), 0) << log("full");
    a = scene;
    a.insert(a.end(), flags.begin(), flags.end());
    a.insert(a.end(), {"--out", rest, "--restart", full + "/snap_00001.h5"});
    ASSERT_EQ(run(bin, a, "restarted"), 0) << log("restarted");
    EXPECT_FALSE(fs::exists(rest + "/snap_00001.h5")) << "the restart rewrote its starting snapshot";

    const io::Snapshot f = io::read_hdf5(full + "/snap_00002.h5");
    const io::Snapshot r = io::read_hdf5(rest + "/snap_00002.h5");
    EXPECT_EQ(f.header_real.at("time"), r.header_real.at("time"));
    EXPECT_EQ(f.header_int.at("nstep"), r.header_int.at("nstep"));
    EXPECT_EQ(f.header_real.at("dtnext"), r.header_real.at("dtnext"));
    ASSERT_NE(f.find_int64("iorig"), nullptr);
    ASSERT_NE(r.find_int64("iorig"), nullptr);
    EXPECT_EQ(*f.find_int64("iorig"), *r.find_int64("iorig")) << "particle order differs";
    // xyz, vxyz, u, h must be there; every other array written (rho, fxyz, dudt, alpha, divv)
    // must match too.
    for (const char* name : {"xyz", "vxyz", "u", "h"}) ASSERT_NE(r.find_real(name), nullptr) << name;
    ASSERT_EQ(f.particle_real.size(), r.particle_real.size());
    for (const auto& fr : f.particle_real) {
      const std::string& name = fr.name;
      const auto* fa = &fr;
      const auto* ra = r.find_real(name);
      ASSERT_TRUE(ra) << name;
      ASSERT_EQ(fa->data.size(), ra->data.size()) << name;
      std::size_t ndiff = 0, first = 0;
      for (std::size_t i = 0; i < fa->data.size(); ++i)
        if (fa->data[i] != ra->data[i] && ndiff++ == 0) first = i;
      EXPECT_EQ(ndiff, 0u) << name << ": " << ndiff << " values differ, first at " << first << ": "
                           << fa->data[first] << " (uninterrupted) vs " << ra->data[first] << " (restarted)";
    }
  }

  fs::path dir_;
};

TEST_F(Restart, Sod1DSerialBitIdentical) {
  check(MOTE_SOD_BIN, {"setup.nx=200", "run.tmax=0.1", "run.dtout=0.05"}, {"--backend", "serial"});
}

TEST_F(Restart, Box3DThreadsBitIdentical) {
  if (!backend_enabled(Backend::Threads)) GTEST_SKIP() << "threads backend not built";
  check(MOTE_BOX_BIN, {"setup.nx=10", "run.tmax=0.2", "run.dtout=0.1"}, {"--backend", "threads", "--threads", "2"});
}

// With the Cullen & Dehnen switch the state also holds alpha and the previous div v (restart fields).
TEST_F(Restart, Box3DCullenDehnenBitIdentical) {
  if (!backend_enabled(Backend::Threads)) GTEST_SKIP() << "threads backend not built";
  check(MOTE_BOX_BIN, {"setup.nx=10", "run.tmax=0.2", "run.dtout=0.1", "visc.switch=cullen_dehnen"},
        {"--backend", "threads", "--threads", "2"});
}

// Dust runs: every method's restart fields (dustevol and its rate, deltavxyz and its rate, the
// stopping time of the Delta v update; for two-fluid the dust particles) continue bit-identically.
TEST_F(Restart, DustyBox3DEveryMethodBitIdentical) {
  for (const char* m : {"one_fluid", "tva", "heavy", "two_fluid"}) {
    SCOPED_TRACE(m);
    fs::remove_all(dir_ / "full");
    fs::remove_all(dir_ / "restarted");
    check(MOTE_BOX_BIN,
          {"setup.nx=8", "run.tmax=0.1", "run.dtout=0.05", std::string("dust.method=") + m, "setup.dust_to_gas=1",
           "dust.ts=0.01", "setup.vrandom=0.1"},
          {"--backend", "serial"});
  }
  fs::remove_all(dir_ / "full");
  fs::remove_all(dir_ / "restarted");
  check(MOTE_BOX_BIN,
        {"setup.nx=8", "run.tmax=0.1", "run.dtout=0.05", "dust.method=two_fluid", "dust.drag_integration=implicit",
         "setup.dust_to_gas=1", "dust.ts=0.001", "setup.vrandom=0.1"},
        {"--backend", "serial"});
}

// MHD: the field, psi/c_h, the resistivity switch, the out-of-plane velocity and their rates are
// restart fields (Orszag-Tang, 2D, with non-ideal Hall and Ohmic terms on).
TEST_F(Restart, OrszagTangMhdBitIdentical) {
  check(MOTE_ORSZAGTANG_BIN,
        {"setup.nx=24", "run.tmax=0.04", "run.dtout=0.02", "mhd.eta_ohm=1e-4", "mhd.eta_hall=1e-4"},
        {"--backend", "serial"});
}

}  // namespace
}  // namespace mote
