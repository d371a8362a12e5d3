// The speed/accuracy study (mote-study): its bookkeeping on constructed results (Pareto front,
// cheapest meeting a tolerance, cache lines, labels), its handling of candidates that cannot or
// should not run, and the assertion that for every shipped study dust.method = auto lies on
// the measured Pareto front: no configuration auto could have chosen (another dust method, any
// resolution, the scene's kernel and precision) is at least as accurate for less than 1/1.5 of
// auto's cost. The studies run in their --quick form; costs are CPU seconds of the steps on the
// serial space, the fastest of repeated runs, which a loaded machine disturbs least. The repeats are
// made in interleaved rounds over all configurations, so that a slow spell of the machine (a burst
// of another process, the VM's host) cannot inflate every repeat of one configuration and none of
// another's; and ctest runs these tests alone (RUN_SERIAL in tests/CMakeLists.txt), not beside
// another test on CI's two cores.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "harness.hpp"
#include "mote/config/config.hpp"
#include "mote/study/study.hpp"

namespace mote {
namespace {

using study::Config;
using study::Result;

Result made(const std::string& method, int nx, double error, double wall) {
  Result r;
  r.config = {method, "M4", "double", nx};
  r.error = error;
  r.wall_s = wall;
  r.cpu_s = wall;
  return r;
}

TEST(Study, ParetoFrontAndCheapestOnConstructedResults) {
  std::vector<Result> rs = {made("a", 16, 0.5, 1.0), made("b", 16, 0.2, 2.0), made("c", 16, 0.3, 3.0),
                            made("d", 16, 0.05, 10.0), made("e", 16, 0.2, 2.0), made("f", 16, 0.01, 0.5)};
  rs[5].status = "skipped";  // not ok: neither on the front nor cheapest
  study::mark_pareto(rs);
  EXPECT_TRUE(rs[0].pareto);
  EXPECT_TRUE(rs[1].pareto);   // equal to e: neither dominates the other
  EXPECT_FALSE(rs[2].pareto);  // b is cheaper and more accurate
  EXPECT_TRUE(rs[3].pareto);
  EXPECT_TRUE(rs[4].pareto);
  EXPECT_FALSE(rs[5].pareto);
  EXPECT_EQ(study::cheapest_meeting(rs, 0.25), 1);
  EXPECT_EQ(study::cheapest_meeting(rs, 0.1), 3);
  EXPECT_EQ(study::cheapest_meeting(rs, 0.001), -1);
}

// keep_fastest: the lower wall time (with its rate) and the lower CPU time, each on its own; a
// rerun that does not give the first run's error and steps exactly turns the result into failed.
TEST(Study, KeepFastestTakesEachLowerCostAndRefusesAnotherAnswer) {
  Result r = made("tva", 32, 0.125, 2.0);
  r.cpu_s = 3.0;
  r.nsteps = 10;
  r.npart = 32;
  r.updates_per_s = 160;
  Result again = r;
  again.wall_s = 1.0;
  again.updates_per_s = 320;
  again.cpu_s = 4.0;
  ASSERT_TRUE(study::keep_fastest(r, again));
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.wall_s, 1.0);
  EXPECT_EQ(r.updates_per_s, 320);
  EXPECT_EQ(r.cpu_s, 3.0);
  again = r;
  again.error = std::nextafter(r.error, 1.0);  // one ulp off
  Result bad = r;
  EXPECT_FALSE(study::keep_fastest(bad, again));
  EXPECT_EQ(bad.status, "failed");
  EXPECT_NE(bad.note.find("not reproducible"), std::string::npos) << bad.note;
  again = r;
  again.nsteps = 11;
  bad = r;
  EXPECT_FALSE(study::keep_fastest(bad, again));
  again = r;
  again.status = "skipped";
  bad = r;
  EXPECT_FALSE(study::keep_fastest(bad, again));
}

TEST(Study, LabelsAndCacheLinesRoundTrip) {
  const Config c{"two_fluid_implicit", "WendlandC4", "float", 128};
  EXPECT_EQ(c.label(), "two_fluid_implicit/WendlandC4/float/128");
  const Config p = Config::parse(c.label());
  EXPECT_EQ(p.method, c.method);
  EXPECT_EQ(p.kernel, c.kernel);
  EXPECT_EQ(p.precision, c.precision);
  EXPECT_EQ(p.nx, c.nx);
  EXPECT_THROW(Config::parse("tva/M4/double"), std::invalid_argument);
  EXPECT_THROW(Config::parse("tva/M4/quad/16"), std::invalid_argument);
  EXPECT_EQ(c.overrides(), (std::vector<std::string>{"dust.method=two_fluid", "dust.drag_integration=implicit",
                                                     "kernel.type=WendlandC4", "setup.nx=128"}));

  Result r = made("tva", 32, 0.0123456789, 1.5);
  r.nsteps = 77;
  r.npart = 32;
  r.updates_per_s = 1642.67;
  r.note = "a, note\nwith commas";
  Result q;
  ASSERT_TRUE(study::result_from_line(study::result_to_line(r), q));
  EXPECT_EQ(q.status, "ok");
  EXPECT_DOUBLE_EQ(q.error, 0.0123456789);
  EXPECT_EQ(q.nsteps, 77);
  EXPECT_EQ(q.note, "a; note;with commas");
  EXPECT_FALSE(study::result_from_line("ok,1,2", q));
  EXPECT_FALSE(study::result_from_line("bogus,1,2,3,4,5,6,", q));

  const study::Study& st = study::find_study("dustywave_K100");
  EXPECT_NE(study::cache_key(st, c, {}, "/bin/sh"), study::cache_key(st, c, {"setup.amplitude=1e-3"}, "/bin/sh"));
  EXPECT_THROW(study::find_study("nonsense"), std::invalid_argument);
}

TEST(Study, CandidatesThatCannotRunAreReportedNotThrown) {
  const ExecutionSpace ex = ExecutionSpace::serial();
  study::Study st = study::find_study("dustywave_K0.01");
  // another precision than this build's
  const std::string other = study::build_precision() == "double" ? "float" : "double";
  EXPECT_EQ(study::run_config(st, {"tva", "M4", other, 16}, ex).status, "unavailable");
  // tva at K = 0.01 (t_s = 50): its diffusion step would need ~1e5 steps at 16 per wavelength
  st.max_steps = 1000;
  const Result r = study::run_config(st, {"tva", "M4", study::build_precision(), 16}, ex);
  EXPECT_EQ(r.status, "skipped");
  EXPECT_NE(r.note.find("steps"), std::string::npos) << r.note;
  // a method the problem does not offer
  const study::Study& dd = study::find_study("dustydiffuse");
  EXPECT_EQ(study::run_config(dd, {"two_fluid", "M6", study::build_precision(), 12}, ex).status, "unavailable");
}

// A typo in a candidate (method, kernel, precision, size out of bounds, an unknown key=value) is
// refused before anything runs, naming the configuration and the key; every shipped study's full
// grid, in both precisions, passes (a method the problem does not offer is run_config's
// "unavailable", above, not a typo).
TEST(Study, TyposInCandidatesAreRefusedBeforeAnyRun) {
  const study::Study& st = study::find_study("dustywave_K100");
  auto refusal = [&](const Config& c, const std::vector<std::string>& extra) -> std::string {
    try {
      study::check_candidates(st, {{"tva", "M4", "double", 16}, c}, extra);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_EQ(refusal({"tvaa", "M4", "double", 16}, {}),
            "--methods 'tvaa': expected heavy, tva, tva_eps, one_fluid, two_fluid or two_fluid_implicit");
  EXPECT_EQ(refusal({"tva", "M4", "quad", 16}, {}), "--precision 'quad': expected double or float");
  std::string m = refusal({"tva", "M7", "double", 16}, {});
  EXPECT_NE(m.find("configuration tva/M7/double/16"), std::string::npos) << m;
  EXPECT_NE(m.find("key 'kernel.type' must be one of"), std::string::npos) << m;
  m = refusal({"tva", "M4", "double", 3}, {});
  EXPECT_NE(m.find("key 'setup.nx' must be >= 8, got 3"), std::string::npos) << m;
  m = refusal({"tva", "M4", "double", 16}, {"dust.KK=1"});
  EXPECT_NE(m.find("unknown key 'dust.KK' (did you mean 'dust.K'?)"), std::string::npos) << m;
  EXPECT_EQ(refusal({"one_fluid", "M6", "float", 64}, {"dust.K=1"}), "(accepted)");
  // what the keys allow but the problem refuses whatever the method, from its configure()
  m = refusal({"tva", "M4", "double", 16}, {"visc.switch=morris_monaghan", "visc.alpha_min=2"});
  EXPECT_NE(m.find("key 'visc.alpha_min' = 2 must be <= visc.alpha_max = 1"), std::string::npos) << m;
  // and what it refuses for one method only is that candidate's "unavailable", for run_config
  EXPECT_EQ(refusal({"one_fluid", "M4", "double", 16}, {"dust.K=0"}), "(accepted)");
  EXPECT_EQ(study::run_config(st, {"one_fluid", "M4", study::build_precision(), 16}, ExecutionSpace::serial(),
                              {"dust.K=0"})
                .status,
            "unavailable");

  for (const study::Study& s : study::shipped_studies()) {
    std::vector<Config> grid;
    for (const char* p : {"double", "float"})
      for (const std::string& mth : s.methods)
        for (const std::string& k : s.kernels)
          for (int nx : s.sizes) grid.push_back({mth, k, p, nx});
    EXPECT_NO_THROW(study::check_candidates(s, grid, {})) << s.name;
    EXPECT_FALSE(grid.empty()) << s.name;
  }
}

// A scene without an exact solution (the settling column) is measured against a converged
// reference run the study makes (two-fluid, M6, 1600 particles): the two-fluid error falls with
// resolution (measured 4.1e-3 at 100, 2.4e-3 at 200), and a study whose reference was not made
// reports it instead of a number.
TEST(Study, ReferenceRunForASceneWithoutExactSolution) {
  const ExecutionSpace ex = ExecutionSpace::create(Backend::OpenMP, 0);
  study::Study st = study::find_study("dustysettle");
  const Result none = study::run_config(st, {"two_fluid", "M4", study::build_precision(), 100}, ex);
  EXPECT_EQ(none.status, "failed");
  EXPECT_NE(none.note.find("reference"), std::string::npos) << none.note;
  st.reference_profile = study::make_reference(st, ex);
  ASSERT_EQ(st.reference_profile.size(), 41u);
  EXPECT_NEAR(st.reference_profile.front(), 0.0, 1e-12);
  EXPECT_NEAR(st.reference_profile.back(), 1.0, 1e-12);
  const Result a = study::run_config(st, {"two_fluid", "M4", study::build_precision(), 100}, ex);
  const Result b = study::run_config(st, {"two_fluid", "M4", study::build_precision(), 200}, ex);
  ASSERT_TRUE(a.ok()) << a.note;
  ASSERT_TRUE(b.ok()) << b.note;
  std::printf("dustysettle two_fluid/M4: error %.3g at 100, %.3g at 200\n", a.error, b.error);
  EXPECT_LT(b.error, a.error);
  EXPECT_LT(a.error, 1e-2);
}

class ShippedStudy : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedStudy, AutoLiesOnTheParetoFront) {
  const ExecutionSpace ex = ExecutionSpace::serial();
  const study::Study& st = study::find_study(GetParam());
  const std::string prec = study::build_precision();
  std::vector<Config> cs;
  for (const std::string& m : st.methods)
    for (const std::string& k : st.quick_kernels)
      for (int nx : st.quick_sizes) cs.push_back({m, k, prec, nx});
  // three interleaved rounds, the fastest of each configuration kept (run_rounds); a rerun that
  // does not give the first run's error to the bit would turn its result into "failed"
  std::vector<Result> rs = study::run_rounds(st, cs, ex, {}, 3, 3);
  for (const Result& r : rs)
    ASSERT_EQ(r.note.find("not reproducible"), std::string::npos) << r.config.label() << ": " << r.note;
  if (test::single_precision && st.name.rfind("dustywave", 0) == 0)
    GTEST_SKIP() << "float build: reruns reproduce (checked); the dusty waves' errors, on which the front is "
                    "drawn, are not resolved in float (amplitude 1e-4)";
  study::mark_pareto(rs, true);
  int checked = 0;
  for (int nx : st.quick_sizes) {
    const study::AutoPoint a = study::locate_auto(st, rs, nx, st.quick_kernels[0], prec, ex, {}, true);
    ASSERT_FALSE(a.method.empty()) << st.name << " nx = " << nx << ": " << a.report;
    ASSERT_GE(a.result, 0) << st.name << " nx = " << nx << ": auto chose " << a.method << ", which did not run: "
                           << (a.result < 0 ? "" : rs[a.result].note);
    const Result& ar = rs[a.result];
    const Result& br = rs[a.best];
    std::cout << st.name << " nx = " << nx << ": auto -> " << a.method << " (error " << ar.error << ", cpu "
              << ar.cpu_s << " s); cheapest at least as accurate: " << br.config.label() << " (error " << br.error
              << ", cpu " << br.cpu_s << " s): " << a.ratio << "x\n";
    EXPECT_LE(a.ratio, 1.5) << st.name << " nx = " << nx << ": auto chose " << a.method << " but "
                            << br.config.label() << " is at least as accurate (" << br.error << " <= " << ar.error
                            << ") for " << br.cpu_s << " s instead of " << ar.cpu_s << " s";
    ++checked;
  }
  EXPECT_EQ(checked, int(st.quick_sizes.size()));
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedStudy,
                         ::testing::Values("dustywave_K0.01", "dustywave_K1", "dustywave_K100", "dustywave_K1000",
                                           "dustyshock_K1000", "dustydiffuse"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param;
                           for (char& c : s)
                             if (c == '.') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace mote
