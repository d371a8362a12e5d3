// The app binaries end to end: bad input (malformed or unknown scene keys, out-of-range values,
// missing files) exits non-zero with a message naming the problem and leaves the output directory
// as it was; a short Sod run writes snapshots, the .ev log, the CSV (and PNG); Phantom native dumps
// convert with splash; a run that goes non-finite stops with exit 3 and keeps earlier snapshots;
// a scene its dust method cannot run is refused with exit 4 (app.hpp lists the statuses).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"
#include "mote/app/app.hpp"
#include "mote/io/io.hpp"
#include "mote/problems/problems.hpp"

#ifndef MOTE_SOD_BIN
#error "MOTE_SOD_BIN (path of mote-sod) must be defined by the build"
#endif
#ifndef MOTE_BOX_BIN
#error "MOTE_BOX_BIN (path of mote-box) must be defined by the build"
#endif
#ifndef MOTE_DUSTYWAVE_STUDY_BIN
#error "MOTE_DUSTYWAVE_STUDY_BIN (path of mote-dustywave-study) must be defined by the build"
#endif
#ifndef MOTE_TEST_SCENES
#error "MOTE_TEST_SCENES (tests/scenes) must be defined by the build"
#endif

namespace mote {
namespace {

namespace fs = std::filesystem;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_text(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::ostringstream os;
  os << is.rdbuf();
  return os.str();
}

// The arguments of a run: a scene's, then more.
std::vector<std::string> joined(std::vector<std::string> a, std::initializer_list<std::string> more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

#define EXPECT_HAS(haystack, needle) \
  EXPECT_TRUE(contains((haystack), (needle))) << "missing \"" << (needle) << "\" in:\n" << (haystack)

struct Result {
  int status = -1;     // exit status, or -1 if the process did not exit normally
  std::string output;  // stdout and stderr together
};

// Fixture: a fresh directory per test (removed afterwards), and a runner for the binaries.
class AppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("mote_test_apps_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
    else std::cout << "kept " << dir_ << " for inspection\n";
  }

  // Runs `bin args...` with the working directory dir_; output captured in a log file.
  Result run(const std::string& bin, const std::vector<std::string>& args, const std::string& tag = "run") {
    const fs::path log = dir_ / (tag + ".log");
    std::string cmd = "cd " + quote(dir_.string()) + " && " + quote(bin);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " > " + quote(log.string()) + " 2>&1";
    const int ws = std::system(cmd.c_str());
    Result r;
    r.status = (ws != -1 && WIFEXITED(ws)) ? WEXITSTATUS(ws) : -1;
    r.output = read_text(log);
    fs::remove(log);
    return r;
  }

  // An output directory that already holds a previous run's files (fake contents).
  fs::path populated_out_dir(const std::string& name = "out") {
    const fs::path out = dir_ / name;
    fs::create_directories(out);
    for (const auto& [file, text] : sentinels_) std::ofstream(out / file) << text;
    return out;
  }
  // Every sentinel file is unchanged (and nothing else was added) except those in `allowed`.
  void expect_untouched(const fs::path& out, const std::vector<std::string>& allowed = {}) {
    auto is_allowed = [&](const std::string& f) {
      for (const auto& a : allowed)
        if (a == f) return true;
      return false;
    };
    for (const auto& [file, text] : sentinels_) {
      if (is_allowed(file)) continue;
      EXPECT_EQ(read_text(out / file), text) << (out / file) << " was changed";
    }
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string f = e.path().filename().string();
      EXPECT_TRUE(sentinels_.count(f) || is_allowed(f)) << "new file " << e.path() << " written on bad input";
    }
  }

  fs::path dir_;
  const std::map<std::string, std::string> sentinels_ = {
      {"keep.txt", "a file of the user's\n"},
      {"scene_used.toml", "# the previous run's scene\n"},
      {"snap.ev", "# the previous run's log\n"},
      {"snap_00000.h5", "not really HDF5: the previous run's snapshot\n"},
  };
};

const std::string sod = MOTE_SOD_BIN;
const std::string box = MOTE_BOX_BIN;
const std::string scenes = MOTE_TEST_SCENES;

// Checks that `msg` contains `path:LINE:COL: TOML parse error` for the given line.
void expect_parse_error_at(const std::string& msg, const std::string& path, int line) {
  const std::string head = path + ":" + std::to_string(line) + ":";
  const std::size_t p = msg.find(head);
  ASSERT_NE(p, std::string::npos) << "no \"" << head << "\" in:\n" << msg;
  std::size_t q = p + head.size();
  const std::size_t digits = q;
  while (q < msg.size() && std::isdigit(static_cast<unsigned char>(msg[q]))) ++q;
  EXPECT_GT(q, digits) << "no column after \"" << head << "\" in:\n" << msg;
  EXPECT_EQ(msg.compare(q, 20, ": TOML parse error: "), 0) << msg;
}

// ---- bad input -------------------------------------------------------------------------------

TEST_F(AppTest, MalformedSceneFile) {
  const fs::path out = populated_out_dir();
  const std::string scene = scenes + "/malformed.toml";
  const Result r = run(sod, {scene, "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  expect_parse_error_at(r.output, scene, 5);
  expect_untouched(out);
}

TEST_F(AppTest, UnknownKeyInFileSuggestsNearest) {
  const fs::path out = populated_out_dir();
  const std::string scene = scenes + "/unknown_key.toml";
  const Result r = run(sod, {scene, "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, scene + ": unknown key 'hydro.gama' (did you mean 'hydro.gamma'?)");
  expect_untouched(out);
}

TEST_F(AppTest, UnknownKeyOnCommandLineSuggestsNearest) {
  const fs::path out = populated_out_dir();
  const Result r = run(sod, {"hydro.gama=1.4", "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: unknown key 'hydro.gama' (did you mean 'hydro.gamma'?)");
  expect_untouched(out);
}

TEST_F(AppTest, ParticleNumberMustBePositive) {
  const fs::path out = populated_out_dir();
  for (const char* nx : {"setup.nx=0", "setup.nx=-5"}) {
    const Result r = run(sod, {nx, "--out", out.string(), "--backend", "serial"});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_HAS(r.output, "key 'setup.nx' must be >= 8, got ");  // mote-sod's lower bound
  }
  const Result r = run(box, {"setup.nx=0", "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: key 'setup.nx' must be >= 4, got 0");
  expect_untouched(out);
}

TEST_F(AppTest, GammaMustExceedOne) {
  const fs::path out = populated_out_dir();
  for (const std::string g : {"1", "0.5"}) {
    const Result r = run(sod, {"hydro.gamma=" + g, "--out", out.string(), "--backend", "serial"});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_HAS(r.output, "command line: key 'hydro.gamma' must be > 1, got " + g);
  }
  expect_untouched(out);
}

TEST_F(AppTest, MissingSceneFile) {
  const fs::path out = populated_out_dir();
  const std::string scene = (dir_ / "no_such_scene.toml").string();
  const Result r = run(sod, {scene, "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "cannot open scene file '" + scene + "'");
  expect_untouched(out);
}

// --out naming a file (or a folder under one) is bad input (exit 2) naming the option, not an
// unforeseen error; the file stays as it was.
TEST_F(AppTest, OutputFolderThatIsAFile) {
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "the user's\n";
  for (const fs::path& out : {file, file / "sub"}) {
    const Result r = run(sod, {"run.tmax=0.01", "--out", out.string(), "--backend", "serial"});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_HAS(r.output, "--out '" + out.string() + "': cannot make the output folder");
  }
  EXPECT_EQ(read_text(file), "the user's\n");
}

// A value the problem cannot run (checked by its configure()) is named with where it came from: the
// scene file and line, the command line, or the default. These said "<defaults>" (or the file) for
// a key given on the command line.
TEST_F(AppTest, ProblemChecksNameWhereTheValueCameFrom) {
  const fs::path out = populated_out_dir();
  const fs::path scene = dir_ / "sod.toml";
  std::ofstream(scene) << "[visc]\nswitch = \"cullen_dehnen\"\n\nalpha_min = 2\n";
  Result r = run(sod, {scene.string(), "--out", out.string(), "--backend", "serial"}, "file");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, scene.string() + ":4: key 'visc.alpha_min' = 2 must be <= visc.alpha_max = 1 (default, "
                       "not set in " + scene.string() + " or on the command line)");
  r = run(sod, {scene.string(), "visc.alpha_min=1.5", "--out", out.string(), "--backend", "serial"}, "command");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: key 'visc.alpha_min' = 1.5 must be <= visc.alpha_max");
  r = run(sod, {"setup.dim=3", "setup.rho_right=0.2", "--out", out.string(), "--backend", "serial"}, "ratio");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "in 3D the density ratio setup.rho_left / setup.rho_right = 5 must be the cube of an integer");
  EXPECT_HAS(r.output, "(setup.rho_left: default, not set on the command line; setup.rho_right: command line)");
  r = run(MOTE_SOUNDWAVE_BIN, {"mhd.enabled=true", "dust.method=tva", "--out", out.string(), "--backend", "serial"},
          "tva_mhd");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: key 'dust.method' = tva with mhd.enabled");
  // a method that dust.method = auto took from a restart snapshot names both
  const std::vector<std::string> dusty = {"setup.nx=6", "setup.dust_to_gas=1", "dust.ts=0.01", "run.dtout=0.01",
                                          "--backend", "serial"};
  r = run(box, joined(dusty, {"dust.method=tva", "run.tmax=0.01", "--out", (dir_ / "tva").string()}), "tva");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string snap = (dir_ / "tva" / "snap_00001.h5").string();
  r = run(box, joined(dusty, {"dust.method=auto", "mhd.enabled=true", "run.tmax=0.02", "--out", out.string(),
                              "--restart", snap}),
          "auto_mhd");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "dust.method = auto (command line) continuing " + snap + ": key 'dust.method' = tva with mhd.enabled");
  expect_untouched(out);
}

TEST_F(AppTest, WrongValueType) {
  const fs::path out = populated_out_dir();
  const Result r = run(sod, {"hydro.gamma=abc", "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: key 'hydro.gamma' expects a real number, got string \"abc\"");
  expect_untouched(out);
}

// A missing restart file is refused with its name; nothing is written (see also the test below,
// which checks scene_used.toml too).
TEST_F(AppTest, MissingRestartFile) {
  const fs::path out = populated_out_dir();
  const std::string snap = (dir_ / "no_such_snap.h5").string();
  const Result r = run(sod, {"--restart", snap, "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, snap);
  EXPECT_HAS(r.output, "no such file");
  expect_untouched(out, {"scene_used.toml"});
}

// A restart needs every restart field of its scene. A two-fluid snapshot written with
// dust.drag_heating = rate lacks the exact heating's q1 (dragheat_slope): the restart with the
// default is refused, naming the array and how to restart it, and the same restart with rate runs.
TEST_F(AppTest, RestartWithoutTheDragHeatingSlopeSaysHow) {
  const fs::path first = dir_ / "first", again = dir_ / "again";
  const std::vector<std::string> scene = {"setup.nx=6", "setup.dust_to_gas=1", "dust.method=two_fluid", "dust.ts=0.01",
                                          "run.dtout=0.01", "--backend", "serial"};
  auto with = [&](std::initializer_list<std::string> more) { return joined(scene, more); };
  Result r = run(box, with({"run.tmax=0.01", "dust.drag_heating=rate", "--out", first.string()}), "first");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string snap = (first / "snap_00001.h5").string();
  r = run(box, with({"run.tmax=0.02", "--out", again.string(), "--restart", snap}), "exact");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, snap + ": snapshot lacks particle array 'dragheat_slope'");
  EXPECT_HAS(r.output, "restart it with dust.drag_heating = rate");
  r = run(box, with({"run.tmax=0.02", "dust.drag_heating=rate", "--out", again.string(), "--restart", snap}), "rate");
  EXPECT_EQ(r.status, 0) << r.output;
}

// The full one fluid's refusals (stream crossing, shocks) judge the set-up and the planned run
// before the first step. A restart continues a run already accepted and is not judged again, even
// with a later run.tmax: the seeded box below is refused for t_run = 3 from t = 0 (exit 4, not the
// 2 of bad input, naming the fold it measured), runs to t = 1, and its restart from t = 1 runs to
// t = 3 (eps stays in [0, 1]; where it does not, the eps check stops the run, naming the particle).
// In process: the dusty box has no binary in this suite.
TEST_F(AppTest, RestartOfAnAcceptedOneFluidRunIsNotJudgedAgain) {
  MOTE_DOUBLE_PRECISION_ONLY("the seeded box's fold is a double-precision measurement");
  const fs::path first = dir_ / "first", again = dir_ / "again";
  auto run_box = [&](std::vector<std::string> more) {
    std::vector<std::string> a = {"mote-dustybox", "dust.method=one_fluid", "dust.K=0.01", "setup.mode=8",
                                  "setup.amplitude=1e-3", "setup.nx=64", "run.dtout=1", "--backend", "serial"};
    a.insert(a.end(), more.begin(), more.end());
    std::vector<const char*> argv;
    for (const std::string& s : a) argv.push_back(s.c_str());
    return app::run_app(problems::dustybox_spec(), int(argv.size()), argv.data());
  };
  testing::internal::CaptureStderr();
  const int refused = run_box({"run.tmax=3", "--out", (dir_ / "refused").string()});
  const std::string why = testing::internal::GetCapturedStderr();
  EXPECT_EQ(refused, app::kExitRefused) << why;  // not kExitBadInput: the scene's keys are fine
  EXPECT_HAS(why, "mote-dustybox: refused before the first step: dust.method = one_fluid: dust streams would cross "
                  "within the run (t_run = 3)");
  EXPECT_HAS(why, "folds (-div xi >= 1) on 25 % of the dust mass");
  EXPECT_HAS(why, "Use dust.method = two_fluid");
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
  ASSERT_EQ(run_box({"run.tmax=1", "--out", first.string()}), 0);
  const fs::path snap = first / "snap_00001.h5";
  ASSERT_TRUE(fs::exists(snap));
  EXPECT_EQ(run_box({"run.tmax=3", "--out", again.string(), "--restart", snap.string()}), 0);
  EXPECT_TRUE(fs::exists(again / "snap_00003.h5"));
}

// A snapshot restarted by another problem's app (or with keys that change the box) would put its
// particles outside the scene's box: refused, naming both boxes and how to restart, nothing written.
// The same snapshot restarts with the app that wrote it.
TEST_F(AppTest, RestartIntoAnotherBoxIsRefused) {
  const fs::path first = dir_ / "first";
  Result r = run(sod, {"run.tmax=0.01", "run.dtout=0.01", "--out", first.string(), "--backend", "serial"}, "sod");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string snap = (first / "snap_00001.h5").string();
  const fs::path out = populated_out_dir();
  r = run(MOTE_SOUNDWAVE_BIN, {"--restart", snap, "--out", out.string(), "--backend", "serial"}, "soundwave");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, snap + ": the snapshot's box has x in [-1, 1] periodic but the scene's has [0, 1] periodic");
  EXPECT_HAS(r.output, "restart with the app and scene that wrote it");
  expect_untouched(out);
  r = run(sod, {"run.tmax=0.02", "--restart", snap, "--out", (dir_ / "again").string(), "--backend", "serial"},
          "again");
  EXPECT_EQ(r.status, 0) << r.output;
}

// A restart continues the snapshot's particles, so it keeps their dust representation and their
// magnetic field. A one-fluid snapshot restarted as two_fluid used to be refused for a missing
// drag-heating array with advice that did not help, and one restarted without dust ran with the
// mixture as gas; both are refused naming the two methods. one_fluid -> tva (once t_s is below
// the time step) continues where both evolve eps (dust.variable = eps; tva's default s is refused);
// tva -> one_fluid is refused for the Delta v tva does not carry, saying so. An MHD snapshot restarted with mhd.enabled = false is refused.
TEST_F(AppTest, RestartKeepsTheDustRepresentationAndTheField) {
  const std::vector<std::string> scene = {"setup.nx=6", "setup.dust_to_gas=1", "dust.ts=0.01", "run.dtout=0.01",
                                          "--backend", "serial"};
  auto with = [&](std::initializer_list<std::string> more) { return joined(scene, more); };
  const fs::path first = dir_ / "first";
  Result r = run(box, with({"dust.method=one_fluid", "run.tmax=0.01", "--out", first.string()}), "first");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string snap = (first / "snap_00001.h5").string();
  const fs::path out = populated_out_dir();
  r = run(box, with({"dust.method=two_fluid", "run.tmax=0.02", "--out", out.string(), "--restart", snap}), "two");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, snap + ": the snapshot was written with dust.method = one_fluid (eps on the mixture's "
                              "particles) but the scene has dust.method = two_fluid (dust particles)");
  r = run(box, {"setup.nx=6", "run.tmax=0.02", "--out", out.string(), "--restart", snap, "--backend", "serial"},
          "none");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "but the scene has dust.method = none (no dust)");
  expect_untouched(out);
  // tva evolves s = sqrt(eps rho) by default: taking the one fluid's eps for s made the dust mass
  // 1/4 of itself (eps 0.5 -> 0.125) in one step; refused, and with dust.variable = eps it continues
  r = run(box, with({"dust.method=tva", "run.tmax=0.02", "--out", out.string(), "--restart", snap}), "tva_sqrt");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "the snapshot's dust variable is eps (dust.method = one_fluid) but the scene's is "
                       "sqrt_rho_eps (dust.method = tva)");
  r = run(box, with({"dust.method=tva", "dust.variable=eps", "run.tmax=0.02", "--out", (dir_ / "tva").string(),
                     "--restart", snap}),
          "tva");
  ASSERT_EQ(r.status, 0) << r.output;
  const io::Snapshot after = io::read_hdf5((dir_ / "tva" / "snap_00002.h5").string());
  const auto* eps = after.find_real("dustfrac");
  ASSERT_TRUE(eps);
  for (double e : eps->data) ASSERT_NEAR(e, 0.5, 1e-4);  // measured within 7.7e-6 of 0.5
  // back from tva to the full one fluid: tva carries no Delta v, which the message says
  r = run(box, with({"dust.method=one_fluid", "run.tmax=0.03", "--out", out.string(), "--restart",
                     (dir_ / "tva" / "snap_00002.h5").string()}),
          "back");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "snapshot lacks particle array 'deltavxyz' needed to restart with dust.method = one_fluid "
                       "(the snapshot was written with tva, which does not carry it: restart with dust.method = tva)");

  const fs::path ot = dir_ / "ot";
  r = run(MOTE_ORSZAGTANG_BIN, {"setup.nx=16", "run.tmax=0.01", "run.dtout=0.01", "--out", ot.string(), "--backend",
                                "serial"},
          "ot");
  ASSERT_EQ(r.status, 0) << r.output;
  r = run(MOTE_ORSZAGTANG_BIN, {"setup.nx=16", "mhd.enabled=false", "run.tmax=0.02", "--out", out.string(),
                                "--restart", (ot / "snap_00001.h5").string(), "--backend", "serial"},
          "hydro");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "the snapshot carries a magnetic field (Bxyz) but the scene has mhd.enabled = false");
  expect_untouched(out);
}

// dust.method = auto on a restart continues the method the snapshot was written with, saying so,
// rather than judging the scene again (a later run.tmax could choose another representation than
// the particles hold).
TEST_F(AppTest, RestartWithAutoContinuesTheSnapshotsMethod) {
  const std::vector<std::string> scene = {"setup.nx=6", "setup.dust_to_gas=1", "dust.ts=0.01", "dust.method=auto",
                                          "run.dtout=0.01", "--backend", "serial"};
  auto with = [&](std::initializer_list<std::string> more) { return joined(scene, more); };
  const fs::path first = dir_ / "first";
  Result r = run(box, with({"run.tmax=0.01", "--out", first.string()}), "first");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "dust.method = auto -> heavy: ");
  const std::string snap = (first / "snap_00001.h5").string();
  r = run(box, with({"run.tmax=0.03", "--out", (dir_ / "again").string(), "--restart", snap}), "again");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "dust.method = auto -> heavy, the method " + snap + " was written with (a restart continues it)");
  EXPECT_HAS(read_text(dir_ / "again" / "scene_used.toml"), "method = \"heavy\"");
}

// The .ev log's times of one output folder [first column] (comment lines skipped).
std::vector<double> ev_times(const fs::path& ev) {
  std::vector<double> t;
  std::istringstream is(read_text(ev));
  for (std::string line; std::getline(is, line);)
    if (!line.empty() && line[0] != '#') t.push_back(std::stod(line));
  return t;
}

bool increasing(const std::vector<double>& t) {
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) return false;
  return true;
}

// A restart into the folder of the run it continues keeps one log whose times increase: rows after
// the restart time used to stay, so the log ran 0 .. 0.04 and then again 0.02066 .. 0.04. Those
// rows now move, unchanged, to snap_superseded_1.ev, and a restart from the last snapshot moves
// nothing. A restart into a new folder starts its log at the restart time; a log with other
// columns (another run's) moves whole. The serial rerun from 0.02 repeats the first run's rows.
// scene_used.toml follows the same rule: a restart with other settings keeps the earlier record as
// scene_used_superseded_1.toml; one with the same settings adds no file.
TEST_F(AppTest, RestartKeepsOneLogWhoseTimesIncrease) {
  const fs::path out = dir_ / "out";
  const std::vector<std::string> scene = {"run.dtout=0.01", "--backend", "serial", "--out"};
  // mote-sod into `dir` to run.tmax = tmax, restarted from out/snap_0000K.h5 when k >= 0
  auto sod_run = [&](const fs::path& dir, const std::string& tmax, int k, const char* what) {
    std::vector<std::string> args = joined(scene, {dir.string(), "run.tmax=" + tmax});
    if (k >= 0) args = joined(args, {"--restart", (out / ("snap_0000" + std::to_string(k) + ".h5")).string()});
    return run(sod, args, what);
  };
  Result r = sod_run(out, "0.04", -1, "first");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string first_log = read_text(out / "snap.ev");
  const std::vector<double> t0 = ev_times(out / "snap.ev");
  ASSERT_TRUE(increasing(t0));
  ASSERT_NEAR(t0.back(), 0.04, 1e-12);
  const std::string first_scene = read_text(out / "scene_used.toml");

  r = sod_run(out, "0.04", 2, "again");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "keeps its rows up to t = 0.02; the rest is in " + (out / "snap_superseded_1.ev").string());
  const std::vector<double> t1 = ev_times(out / "snap.ev");
  EXPECT_TRUE(increasing(t1));
  EXPECT_EQ(t1.size(), t0.size());
  EXPECT_EQ(read_text(out / "snap.ev"), first_log);  // measured: the same rows, to every digit
  const std::vector<double> moved = ev_times(out / "snap_superseded_1.ev");
  const std::size_t after = std::count_if(t0.begin(), t0.end(), [](double t) { return t > 0.02 + 1e-12; });
  ASSERT_EQ(moved.size(), after);
  EXPECT_GT(moved.front(), 0.02);
  EXPECT_HAS(read_text(out / "snap_superseded_1.ev"), "# superseded by the restart from " +
                                                         (out / "snap_00002.h5").string() + " at t = 0.02");
  // the same settings: one record, which says it is a restart
  const std::string again_scene = read_text(out / "scene_used.toml");
  EXPECT_HAS(again_scene, ", restarted from " + (out / "snap_00002.h5").string() + " at t = 0.02\n");
  EXPECT_EQ(again_scene.substr(again_scene.find('\n')), first_scene.substr(first_scene.find('\n')));
  EXPECT_FALSE(fs::exists(out / "scene_used_superseded_1.toml"));

  // a diagnostic that is nan (written as "nan") is still a whole row: it stays
  std::string log = read_text(out / "snap.ev");
  const std::size_t row3 = log.find('\n', log.find('\n', log.find('\n', log.find('\n') + 1) + 1) + 1);
  const std::size_t last_word = log.rfind(' ', row3) + 1;
  log.replace(last_word, row3 - last_word, "nan");
  std::ofstream(out / "snap.ev") << log;
  r = sod_run(out, "0.05", 4, "last");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<double> t2 = ev_times(out / "snap.ev");
  EXPECT_TRUE(increasing(t2));
  EXPECT_NEAR(t2.back(), 0.05, 1e-12);
  EXPECT_FALSE(fs::exists(out / "snap_superseded_2.ev"));
  EXPECT_HAS(read_text(out / "snap.ev"), " nan\n");
  // a later run.tmax: the earlier record is kept whole, the new one holds the new value
  EXPECT_HAS(r.output, "the earlier run's are in " + (out / "scene_used_superseded_1.toml").string());
  EXPECT_EQ(read_text(out / "scene_used_superseded_1.toml"), again_scene);
  EXPECT_HAS(read_text(out / "scene_used.toml"), "tmax = 0.05");

  const fs::path fresh = dir_ / "fresh";
  r = sod_run(fresh, "0.03", 2, "fresh");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<double> t3 = ev_times(fresh / "snap.ev");
  EXPECT_TRUE(increasing(t3));
  EXPECT_NEAR(t3.front(), 0.02, 1e-12);

  const fs::path other = populated_out_dir("other");  // its snap.ev is "# the previous run's log"
  r = sod_run(other, "0.03", 2, "other");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(read_text(other / "snap_superseded_1.ev"), "(the log's columns are not this run's: all of it)\n"
                                                       "# the previous run's log\n");
  EXPECT_NEAR(ev_times(other / "snap.ev").front(), 0.02, 1e-12);
  EXPECT_EQ(read_text(other / "scene_used_superseded_1.toml"), "# the previous run's scene\n");
}

TEST_F(AppTest, MissingRestartFileLeavesOutputDirUntouched) {
  const fs::path out = populated_out_dir();
  const Result r = run(sod, {"--restart", (dir_ / "no_such_snap.h5").string(), "--out", out.string(),
                             "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  expect_untouched(out);
}

TEST_F(AppTest, HelpListsKeysWithDefaultsAndUnits) {
  const fs::path out = populated_out_dir();
  const Result r = run(sod, {"--help", "--out", out.string()});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "usage: mote-sod");
  EXPECT_HAS(r.output, "--backend");
  EXPECT_HAS(r.output, "--restart");
  EXPECT_HAS(r.output, "hydro.gamma : real number = 1.4");  // Sod's default gamma
  EXPECT_HAS(r.output, "setup.nx : integer = 400 [particles per unit length]");
  EXPECT_HAS(r.output, "run.tmax : real number = 0.2 [code time]");
  EXPECT_HAS(r.output, "(> 1)");  // the bound of hydro.gamma
  EXPECT_HAS(r.output, "exit status:\n  0  done\n  1  unforeseen error\n  2  bad input");
  EXPECT_HAS(r.output, "\n  3  stopped: a field went non-finite");
  EXPECT_HAS(r.output, "\n  4  refused: the dust method cannot run this scene");
  expect_untouched(out);
  const Result b = run(box, {"-h"});
  EXPECT_EQ(b.status, 0) << b.output;
  EXPECT_HAS(b.output, "setup.vrandom");
}

// ---- a successful run ------------------------------------------------------------------------

// Splits on whitespace.
std::vector<std::string> words(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> w;
  for (std::string s; is >> s;) w.push_back(s);
  return w;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

bool have_matplotlib() {
  return fs::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

TEST_F(AppTest, ShortSodRunWritesSnapshotsLogAndProfile) {
  const fs::path out = dir_ / "sod";
  const Result r = run(sod, {"setup.nx=100", "run.tmax=0.05", "--out", out.string(), "--backend", "serial"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "sod: L1 errors");

  // Snapshots at t = 0 and t = dtout = 0.05 (the Sod default), same particles.
  const io::Snapshot s0 = io::read_hdf5((out / "snap_00000.h5").string());
  const io::Snapshot s1 = io::read_hdf5((out / "snap_00001.h5").string());
  EXPECT_FALSE(fs::exists(out / "snap_00002.h5"));
  EXPECT_EQ(s0.header_real.at("time"), 0.0);
  EXPECT_NEAR(s1.header_real.at("time"), 0.05, 1e-12);
  EXPECT_EQ(s0.npart(), s1.npart());
  EXPECT_EQ(s0.npart(), 113u);  // 100 left + 13 right (density ratio 8 in 1D)
  EXPECT_EQ(s1.header_int.at("ndim"), 1);
  for (const char* a : {"xyz", "vxyz", "h", "u"}) EXPECT_NE(s1.find_real(a), nullptr) << a;

  // The scene record loads again with the overrides in it.
  const std::string used = read_text(out / "scene_used.toml");
  EXPECT_HAS(used, "nx = 100");
  EXPECT_HAS(used, "tmax = 0.05");

  // snap.ev: one header line of numbered, labelled columns [01 time] [02 ekin] ..., then one row
  // per step (the initial state included), each with as many numbers as columns.
  const std::vector<std::string> ev = lines_of(read_text(out / "snap.ev"));
  ASSERT_GE(ev.size(), 3u);
  const std::string& hdr = ev[0];
  ASSERT_EQ(hdr.substr(0, 1), "#");
  int ncol = 0;
  for (std::size_t p = hdr.find('['); p != std::string::npos; p = hdr.find('[', p + 1)) {
    ++ncol;
    std::ostringstream num;
    num << std::setw(2) << std::setfill('0') << ncol;
    EXPECT_EQ(hdr.substr(p + 1, 2), num.str()) << hdr;
  }
  EXPECT_GE(ncol, 5);
  EXPECT_HAS(hdr, "[01");
  for (const char* c : {"time]", "ekin]", "etherm]", "etot]", "dt]"}) EXPECT_HAS(hdr, c);
  double tlast = -1;
  for (std::size_t k = 1; k < ev.size(); ++k) {
    const auto w = words(ev[k]);
    ASSERT_EQ(static_cast<int>(w.size()), ncol) << "row " << k << ": " << ev[k];
    const double t = std::stod(w[0]);
    EXPECT_GT(t, tlast) << "row " << k;
    tlast = t;
  }
  EXPECT_NEAR(tlast, 0.05, 1e-9);

  // sod.csv: '#' comment lines (one with the L1 norms), a header of names, rows of numbers.
  const std::vector<std::string> csv = lines_of(read_text(out / "sod.csv"));
  std::size_t k = 0;
  bool l1 = false;
  while (k < csv.size() && !csv[k].empty() && csv[k][0] == '#') l1 = l1 || contains(csv[k++], "L1");
  EXPECT_GE(k, 1u) << "no comment lines";
  EXPECT_TRUE(l1) << "no comment line with the L1 norms";
  ASSERT_LT(k, csv.size());
  const std::string header = csv[k++];
  EXPECT_EQ(header.substr(0, 6), "x,rho,") << header;
  const auto ncsv = std::count(header.begin(), header.end(), ',');
  std::size_t rows = 0;
  for (; k < csv.size(); ++k, ++rows) {
    EXPECT_EQ(std::count(csv[k].begin(), csv[k].end(), ','), ncsv) << csv[k];
    EXPECT_NO_THROW(std::stod(csv[k]));
  }
  EXPECT_GT(rows, 10u);

  if (have_matplotlib()) {
    const std::string png = read_text(out / "sod.png");
    ASSERT_GE(png.size(), 8u) << "no PNG written";
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
}

// Phantom native dumps: format=phantom writes snap_00000 (no extension) and no HDF5; format=both
// writes both, and `splash to ascii` reads the dump back: one row per particle, x matching the
// HDF5 snapshot's xyz to float precision.
TEST_F(AppTest, PhantomDumpReadsInSplash) {
  const std::string scene = scenes + "/sod_short.toml";
  const fs::path ph = dir_ / "phantom";
  Result r = run(sod, {scene, "run.format=phantom", "--out", ph.string(), "--backend", "serial"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(ph / "snap_00000"));
  EXPECT_TRUE(fs::is_regular_file(ph / "snap_00001"));
  EXPECT_FALSE(fs::exists(ph / "snap_00000.h5"));

  const fs::path both = dir_ / "both";
  r = run(sod, {scene, "run.format=both", "--out", both.string(), "--backend", "serial"});
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(fs::is_regular_file(both / "snap_00001"));
  const io::Snapshot snap = io::read_hdf5((both / "snap_00001.h5").string());
  const io::Snapshot::RealArray* xyz = snap.find_real("xyz");
  ASSERT_NE(xyz, nullptr);
  ASSERT_EQ(xyz->ncomp, 3);

  if (std::system("command -v splash > /dev/null 2>&1") != 0) GTEST_SKIP() << "splash is not on PATH";
  const std::string cmd = "cd " + quote(both.string()) + " && splash to ascii --codeunits snap_00001 > splash.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(both / "splash.log");
  const std::string ascii = read_text(both / "snap_00001.ascii");
  ASSERT_FALSE(ascii.empty()) << read_text(both / "splash.log");
  std::vector<double> x;
  for (const auto& line : lines_of(ascii)) {
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    x.push_back(std::stod(w[0]));
  }
  ASSERT_EQ(x.size(), snap.npart());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ref = xyz->data[i * 3 + 0];
    EXPECT_NEAR(x[i], ref, 1e-6 * std::max(1.0, std::fabs(ref))) << "particle " << i;
  }
}

// ---- non-finite stop -------------------------------------------------------------------------

// A box with no random velocities keeps every particle on its lattice point bit for bit (the
// residual lattice forces move them by far less than an ulp). Restarting it with a point mass of
// zero softening exactly on the lattice point of particle 291 (i, j, k = 3, 2, 1 of 16^3, at
// ((i + 1/2)/16, ...), exact in binary) makes that particle's acceleration 0 * inf = NaN in the
// first step; the run must stop with exit 3 naming the field, particle and time, and the earlier
// snapshots must stay readable.
TEST_F(AppTest, NonFiniteStopNamesFieldParticleAndTime) {
  const fs::path out = dir_ / "box";
  const std::vector<std::string> base = {"setup.nx=16", "setup.vrandom=0", "run.dtout=0.05",
                                         "--out", out.string(), "--backend", "serial"};
  std::vector<std::string> args = base;
  args.push_back("run.tmax=0.05");
  Result r = run(box, args, "first");
  ASSERT_EQ(r.status, 0) << r.output;
  const io::Snapshot s1 = io::read_hdf5((out / "snap_00001.h5").string());
  const auto* xyz = s1.find_real("xyz");
  const auto* id = s1.find_int64("iorig");
  ASSERT_TRUE(xyz && id);
  std::size_t k = 0;
  while (k < id->size() && (*id)[k] != 291) ++k;
  ASSERT_LT(k, id->size());
  ASSERT_EQ(xyz->data[3 * k + 0], 3.5 / 16);
  ASSERT_EQ(xyz->data[3 * k + 1], 2.5 / 16);
  ASSERT_EQ(xyz->data[3 * k + 2], 1.5 / 16);

  args = base;
  for (const char* a : {"run.tmax=0.2", "external.point_mass=1", "external.softening=0",
                        "external.centre=0.21875,0.15625,0.09375", "--restart"})
    args.push_back(a);
  args.push_back((out / "snap_00001.h5").string());
  r = run(box, args, "restart");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_HAS(r.output, "non-finite value");
  EXPECT_HAS(r.output, "field 'vxyz'");
  EXPECT_HAS(r.output, "of particle 291 at t = ");
  EXPECT_HAS(r.output, "snapshots written before this point are kept in " + out.string());
  const std::string at = "of particle 291 at t = ";
  const std::size_t p = r.output.find(at);
  ASSERT_NE(p, std::string::npos);
  const double t = std::stod(r.output.substr(p + at.size()));
  EXPECT_GT(t, 0.05);
  EXPECT_LT(t, 0.2);

  EXPECT_FALSE(fs::exists(out / "snap_00002.h5")) << "a snapshot was written after the stop";
  for (const char* f : {"snap_00000.h5", "snap_00001.h5"}) {
    const io::Snapshot s = io::read_hdf5((out / f).string());
    EXPECT_EQ(s.npart(), 4096u);
    for (const auto& a : s.particle_real)
      for (double v : a.data) ASSERT_TRUE(std::isfinite(v)) << f << ": " << a.name;
  }
}

// The same in a fresh run: the point mass on a lattice point makes the acceleration NaN already in
// initialise(); run_app checks the state before the first snapshot and stops with exit 3.
TEST_F(AppTest, NonFiniteAtStartStopsWithExit3) {
  const fs::path out = dir_ / "box";
  const Result r = run(box, {"setup.nx=16", "external.point_mass=1", "external.centre=0.21875,0.15625,0.09375",
                             "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_HAS(r.output, "of particle 291 at t = 0");
}

// In memory: check_finite() names the field, the particle id and the time of a NaN velocity.
TEST(NonFinite, CheckFiniteNamesFieldParticleAndTime) {
  const app::AppSpec spec = problems::sod_spec();
  const config::Schema schema = app::make_schema(spec);
  const config::Scene scene = config::Scene::load(schema, "", {"setup.nx=50", "run.tmax=0.01"});
  auto solver = make_solver(spec.configure(scene), ExecutionSpace::serial());
  spec.setup(*solver, scene);
  solver->initialise();
  solver->step();
  solver->step();
  EXPECT_NO_THROW(solver->check_finite());
  ParticleSet& ps = solver->particles();
  std::size_t k = 0;
  while (ps.id[k] != 17) ++k;
  ps.data(solver->fields().v, 0)[k] = std::nan("");
  std::ostringstream t;
  t.precision(10);
  t << solver->time();
  try {
    solver->check_finite();
    FAIL() << "no NonFiniteError";
  } catch (const NonFiniteError& e) {
    const std::string m = e.what();
    EXPECT_HAS(m, "field 'vxyz'");
    EXPECT_HAS(m, "particle 17 ");
    EXPECT_HAS(m, "t = " + t.str());
  }
}

// With several bad values, the one named is the first in field order (fields as registered,
// components in order) and, within that component, the lowest particle index, on every space:
// the check runs over blocks of particles, and this box (1,728 particles) spans several.
class NonFiniteEverySpace : public test::EverySpace {};
TEST_P(NonFiniteEverySpace, CheckFiniteNamesTheFirstFieldAndLowestIndex) {
  const app::AppSpec spec = problems::box_spec();
  const config::Schema schema = app::make_schema(spec);
  const config::Scene scene = config::Scene::load(schema, "", {"setup.nx=12"});
  auto solver = make_solver(spec.configure(scene), ex);
  spec.setup(*solver, scene);
  solver->initialise();
  ParticleSet& ps = solver->particles();
  ASSERT_GT(ps.size(), 1500u);
  const HydroFields& f = solver->fields();
  ASSERT_TRUE(f.u.valid());
  ps.data(f.u)[3] = std::nan("");                               // a later field
  ps.data(f.v, 1)[1500] = std::numeric_limits<Real>::infinity();
  ps.data(f.v, 1)[700] = std::nan("");                          // the lowest index of vxyz[1]
  ps.data(f.v, 2)[10] = std::nan("");                           // a later component
  try {
    solver->check_finite();
    FAIL() << "no NonFiniteError";
  } catch (const NonFiniteError& e) {
    const std::string m = e.what();
    EXPECT_HAS(m, "field 'vxyz' (component 1)");
    EXPECT_HAS(m, "particle " + std::to_string(ps.id[700]) + " ");
  }
}
MOTE_INSTANTIATE_EVERY_SPACE(NonFiniteEverySpace);

// A NaN position set between steps on a list the step would keep (the box at rest: the list
// check's absolute bound holds) stops that step itself: the list check counts it as an infinite
// displacement (a max over a NaN would drop it), so the step rebuilds, and the rebuild's check of
// its inputs names the particle and 'xyz'. On every space, with the same message.
class NonFiniteOnTheListEverySpace : public test::EverySpace {};
TEST_P(NonFiniteOnTheListEverySpace, NanPositionStopsTheStepThatWouldKeepItsList) {
  auto run = app::run_in_memory(problems::box_spec(), {"setup.nx=10", "run.tmax=10", "run.nmax=1"}, ex);
  Solver* solver = run.solver.get();
  const long long rb = solver->nrebuilds();
  solver->step();
  ASSERT_EQ(solver->nrebuilds(), rb) << "the step keeps its list";
  for (const Real bad : {Real(std::nan("")), std::numeric_limits<Real>::infinity()}) {
    ParticleSet& ps = solver->particles();
    std::size_t k = 0;
    while (ps.id[k] != 123) ++k;
    const Real keep = ps.data(solver->fields().x, 1)[k];
    ps.data(solver->fields().x, 1)[k] = bad;
    try {
      solver->step();
      FAIL() << "no NonFiniteError for a position of " << bad;
    } catch (const NonFiniteError& e) {
      const std::string m = e.what();
      EXPECT_HAS(m, "particle 123 ");
      EXPECT_HAS(m, "field 'xyz' (component 1)");
    } catch (const std::exception& e) {
      FAIL() << "not a NonFiniteError: " << e.what();
    }
    solver->particles().data(solver->fields().x, 1)[k] = keep;
  }
}
MOTE_INSTANTIATE_EVERY_SPACE(NonFiniteOnTheListEverySpace);

// In memory: a NaN velocity set between steps is reported by the next step as a NonFiniteError
// naming the particle (the drift has carried it into 'xyz' by the time the neighbour rebuild,
// which checks its inputs, sees it).
TEST(NonFinite, StepWithNanVelocityThrowsNonFinite) {
  const app::AppSpec spec = problems::sod_spec();
  const config::Schema schema = app::make_schema(spec);
  const config::Scene scene = config::Scene::load(schema, "", {"setup.nx=50", "run.tmax=0.01"});
  auto solver = make_solver(spec.configure(scene), ExecutionSpace::serial());
  spec.setup(*solver, scene);
  solver->initialise();
  solver->step();
  ParticleSet& ps = solver->particles();
  std::size_t k = 0;
  while (ps.id[k] != 17) ++k;
  ps.data(solver->fields().v, 0)[k] = std::nan("");
  try {
    solver->step();
    solver->check_finite();
    FAIL() << "no NonFiniteError";
  } catch (const NonFiniteError& e) {
    const std::string m = e.what();
    EXPECT_HAS(m, "particle 17 ");
    EXPECT_TRUE(m.find("field 'vxyz'") != std::string::npos || m.find("field 'xyz'") != std::string::npos) << m;
  } catch (const std::exception& e) {
    FAIL() << "not a NonFiniteError: " << e.what();
  }
}

// ---- mote-dustywave-study --------------------------------------------------------------------

const std::string dustywave_study = MOTE_DUSTYWAVE_STUDY_BIN;

// Bad input stops the resolution study before its first run, with the key named and the earlier
// study's files as they were (it used to abort on an uncaught exception, leaving a .tmp behind);
// the keys the study sets itself per row are refused rather than silently making every row alike.
TEST_F(AppTest, DustywaveStudyRefusesBadInputBeforeItsFirstRun) {
  const fs::path out = populated_out_dir();
  Result r = run(dustywave_study, {"dust.KK=1", "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: unknown key 'dust.KK' (did you mean 'dust.K'?)");
  r = run(dustywave_study, {"setup.nx=64", "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "'setup.nx=64': the study sets setup.nx itself");
  r = run(dustywave_study, {"dust.method=tva", "--out", out.string(), "--backend", "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "the study sets dust.method itself");
  r = run(dustywave_study, {"visc.switch=morris_monaghan", "visc.alpha_min=2", "--out", out.string(), "--backend",
                            "serial"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "command line: key 'visc.alpha_min' = 2 must be <= visc.alpha_max = 1");
  r = run(dustywave_study, {"--out", out.string(), "--backend", "gpu"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "unknown backend 'gpu'");
  expect_untouched(out);
}

// A short study (t = 0.01 instead of 1) writes its table whole: 18 rows (three methods at six
// resolutions), each with a finite error, and the kinetic-energy curve, and no temporary file.
TEST_F(AppTest, DustywaveStudyWritesItsTables) {
  const fs::path out = dir_ / "study";
  const Result r = run(dustywave_study, {"run.tmax=0.01", "--out", out.string(), "--backend", "serial"});
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream table(read_text(out / "resolution_table.csv"));
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line, "method,N,L2_v_gas_over_A,L2_v_dust_over_A,E_over_E_exact,wall_s,particle_updates_per_s");
  int rows = 0;
  while (std::getline(table, line)) {
    ++rows;
    std::istringstream is(line);
    std::string method, n, err;
    std::getline(is, method, ',');
    std::getline(is, n, ',');
    std::getline(is, err, ',');
    EXPECT_TRUE(std::isfinite(std::stod(err))) << line;
    // measured 7.8e-6 (tva at 1024) to 1.8e-2 (two_fluid at 32); float cannot resolve the amplitude of 1e-4
    if (!test::single_precision) {
      EXPECT_LT(std::stod(err), 0.05) << line;
    }
  }
  EXPECT_EQ(rows, 18);
  EXPECT_TRUE(fs::exists(out / "resolution_table.md"));
  EXPECT_TRUE(fs::exists(out / "resolution_ke.csv"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

// ---- mote-study ------------------------------------------------------------------------------

const std::string study = MOTE_STUDY_BIN;

TEST_F(AppTest, StudyRefusesUnknownStudyAndOption) {
  Result r = run(study, {"nonsense"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "unknown study 'nonsense'");
  EXPECT_HAS(r.output, "dustywave_K100");
  r = run(study, {"dustywave_K100", "--bogus"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "unknown option --bogus");
  for (const char* bad : {"0", "two", "2x"}) {
    r = run(study, {"dustywave_K100", "--rounds", bad});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_HAS(r.output, std::string("--rounds '") + bad + "': expected a whole number >= 1");
  }
  // a typo in a candidate or a scene key is refused before any run, and nothing is written
  const fs::path out = dir_ / "study";
  r = run(study, {"dustywave_K100", "--quick", "--methods", "tva,tvaa", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "--methods 'tvaa': expected heavy, tva, tva_eps");
  r = run(study, {"dustywave_K100", "--quick", "dust.KK=1", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "unknown key 'dust.KK' (did you mean 'dust.K'?)");
  r = run(study, {"dustywave_K100", "--quick", "--sizes", "16,x", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "--sizes 'x': expected a whole number >= 1");
  EXPECT_FALSE(fs::exists(out));
}

// The quick dusty-wave study at K = 1000 in double: a table of 15 configurations, the cheapest one
// meeting the tolerance and auto's choices named, measured in three interleaved rounds (the
// default); a second run comes from the cache and measures nothing again.
TEST_F(AppTest, StudyWritesTableAndRerunsFromCache) {
  const std::vector<std::string> args = {"dustywave_K1000", "--quick", "--precision", "double", "--backend", "serial",
                                         "--out", "st"};
  Result r = run(study, args);
  ASSERT_EQ(r.status, 0) << r.output;
  if (test::single_precision) {  // a float build has no double configurations to run
    EXPECT_HAS(read_text(dir_ / "st" / "results.csv"), "two_fluid,M4,double,16,unavailable,");
    GTEST_SKIP() << "float build: the study's double configurations are unavailable here (checked)";
  }
  EXPECT_HAS(r.output, "cheapest meeting error <= 0.05");
  EXPECT_HAS(r.output, "nx = 64: tva");
  EXPECT_HAS(r.output, "(0 of 15 from the cache)");
  EXPECT_HAS(r.output, "round 3 of 3: 15 configurations again");
  EXPECT_HAS(r.output, "the rounds' summed step times: ");
  const std::string csv = read_text(dir_ / "st" / "results.csv");
  EXPECT_HAS(csv, "method,kernel,precision,nx,status,error");
  EXPECT_HAS(csv, "two_fluid_implicit,M4,double,64,ok,");
  EXPECT_HAS(read_text(dir_ / "st" / "results.md"), "| tva | M4 | double | 64 |");
  EXPECT_HAS(read_text(dir_ / "st" / "results.md"), "the fastest of 3 interleaved rounds");
  if (have_matplotlib()) {
    EXPECT_TRUE(fs::exists(dir_ / "st" / "study.png"));
  }
  r = run(study, args, "rerun");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "(15 of 15 from the cache)");
  EXPECT_EQ(r.output.find("round 2 of"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mote
