// dust.method = "auto" (apps/common/dust_auto.hpp): the choice per coupling regime on the shipped
// test problems, each chosen run within the accuracy bounds its method meets in test_dust.cpp, and
// the decision rules on constructed numbers (the branches no shipped scene reaches). Every space.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>

#include "harness.hpp"
#include "mote/app/dust_auto.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

class DustAutoTest : public test::EverySpace {};

const char* method_of(const Solver& s) { return dust_method_name(s.dust().method); }

// Dusty wave (rho_g = rho_d = 1, c_s = 1, 100 particles per wavelength, t_s = 0.5/K): weak drag
// (K = 0.01, St = 50), but dust and gas separate by ~1e-2 h over the run in a linear wave, so the
// full one fluid holds (and mote-study measures it cheaper than two-fluid at equal error); K = 1 and 100 have t_s above the Courant step (3.6e-3),
// so the full one fluid; at K = 1000 t_s = 5e-4 is below it: terminal velocity; at K = 1e6 the dust
// diffuses 0.04 h over the run: heavy fluid. Each chosen run: errors within 1.2 % of the amplitude.
TEST_P(DustAutoTest, DustyWaveChoosesByCoupling) {
  const struct {
    const char* K;
    const char* method;
  } cases[] = {{"0.01", "one_fluid"}, {"1", "one_fluid"}, {"100", "one_fluid"}, {"1000", "tva"}, {"1e6", "heavy"}};
  for (const auto& c : cases) {
    auto run = app::run_in_memory(problems::dustywave_spec(), {"dust.method=auto", std::string("dust.K=") + c.K}, ex);
    EXPECT_STREQ(method_of(*run.solver), c.method) << "K = " << c.K;
    EXPECT_FALSE(run.solver->dust().implicit_drag) << "K = " << c.K;
    const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
    std::printf("dustywave auto K=%s -> %s: v_gas %.4f rho_gas %.4f rho_dust %.4f\n", c.K, method_of(*run.solver),
                e.v_gas, e.rho_gas, e.rho_dust);
    if (test::single_precision) continue;  // the choice holds in float; the errors do not (below)
    EXPECT_LT(e.v_gas, 0.012) << "K = " << c.K;
    EXPECT_LT(e.rho_gas, 0.012) << "K = " << c.K;
    EXPECT_LT(e.rho_dust, 0.012) << "K = " << c.K;
  }
  if (test::single_precision)
    GTEST_SKIP() << "float build: the choices are checked; the errors are not (the dusty wave's amplitude, 1e-4, "
                    "is not resolved by float positions and forces)";
}

// Dusty shock at K = 0.01 (t_s = 25-50, St > 1): the pressure jump drives dust and gas apart by
// far more than h within the run, so the dust needs its own particles.
TEST_P(DustAutoTest, DustyShockWeakDragChoosesTwoFluid) {
  const auto spec = problems::dustyshock_spec();
  const auto sc = config::Scene::load(app::make_schema(spec), "", {"dust.method=auto", "dust.K=0.01"});
  const app::DustChoice c = app::choose_dust_method(spec, sc, ex);
  EXPECT_EQ(c.method, "two_fluid") << c.report();
  EXPECT_GT(c.separation_over_h_max, 0.5) << c.report();
  EXPECT_NE(c.report().find("separation"), std::string::npos) << c.report();
}

// Dusty shock at K = 1000: t_s <= 5e-4 below the Courant step (9e-4): terminal velocity, which meets
// the strong-coupling solution (L1 measured 0.0079 in rho_g, 0.019 in v_g).
TEST_P(DustAutoTest, DustyShockStrongDragChoosesTerminalVelocity) {
  auto run = app::run_in_memory(problems::dustyshock_spec(), {"dust.method=auto", "dust.K=1000"}, ex);
  EXPECT_STREQ(method_of(*run.solver), "tva");
  const problems::DustyShockNorms e = problems::dustyshock_errors(*run.solver, run.scene);
  EXPECT_LT(e.rho_gas, 0.012);
  EXPECT_LT(e.v_gas, 0.03);
}

// The dusty box needs Delta v (it refuses tva and heavy): at K = 1000 (t_s = 5e-4, below the
// Courant step 4.7e-3, where tva would otherwise do) the auto choice falls through to the full one
// fluid, and its report says why.
TEST_P(DustAutoTest, DustyBoxFallsThroughToWhatTheProblemOffers) {
  const auto spec = problems::dustybox_spec();
  const auto sc = config::Scene::load(app::make_schema(spec), "", {"dust.method=auto", "dust.K=1000"});
  const app::DustChoice c = app::choose_dust_method(spec, sc, ex);
  EXPECT_EQ(c.method, "one_fluid");
  EXPECT_NE(c.reason.find("does not offer"), std::string::npos) << c.reason;
  EXPECT_NE(c.report().find("dust.method = auto -> one_fluid"), std::string::npos) << c.report();
}

// The rules on constructed numbers.
TEST(DustAutoRules, Branches) {
  app::DustChoice n;
  n.ts_min = 1e-4;
  n.ts_max = 10;
  n.dt_courant = 1e-3;
  n.stokes_max = 10;
  n.h_over_cs_ts_max = 3;
  n.dt_diffusion_min = 1;
  n.diffusion_over_h_max = 5;
  // decoupled somewhere, t_s far below the step elsewhere: two-fluid with implicit drag, and a
  // warning that h > c_s t_s over-damps it there
  app::DustChoice c = app::decide_dust_method(n, 0.9, nullptr);
  EXPECT_EQ(c.method, "two_fluid");
  EXPECT_EQ(c.drag_integration, "implicit");
  EXPECT_NE(c.reason.find("over-damped"), std::string::npos) << c.reason;
  EXPECT_EQ(c.overrides(), (std::vector<std::string>{"dust.method=two_fluid", "dust.drag_integration=implicit"}));
  // decoupled but dust and gas stay together (a linear wave): the full one fluid
  n.separation_over_h_max = 0.2;
  c = app::decide_dust_method(n, 0.9, nullptr);
  EXPECT_EQ(c.method, "one_fluid");
  EXPECT_NE(c.reason.find("separate by at most"), std::string::npos) << c.reason;
  n.separation_over_h_max = std::numeric_limits<double>::infinity();
  // explicit when the drag step is not the limit
  n.ts_min = 1e-2;
  EXPECT_EQ(app::decide_dust_method(n, 0.9, nullptr).drag_integration, "explicit");
  // coupled, t_s below the step, diffusion not limiting: tva; limiting: one_fluid
  n.stokes_max = 0.5;
  n.ts_max = 5e-4;
  EXPECT_EQ(app::decide_dust_method(n, 0.9, nullptr).method, "tva");
  n.dt_diffusion_min = 5e-4;
  c = app::decide_dust_method(n, 0.9, nullptr);
  EXPECT_EQ(c.method, "one_fluid");
  EXPECT_NE(c.reason.find("diffusion step would set dt"), std::string::npos) << c.reason;
  // negligible diffusion over the run: heavy fluid
  n.diffusion_over_h_max = 0.05;
  EXPECT_EQ(app::decide_dust_method(n, 0.9, nullptr).method, "heavy");
  // a problem that offers none of them
  EXPECT_THROW(app::decide_dust_method(n, 0.9, [](const std::string&) { return false; }), config::ConfigError);
}

// A solver is never configured with "auto" itself: the app resolves it first.
TEST(DustAutoRules, UnresolvedAutoIsRefused) {
  const auto spec = problems::dustywave_spec();
  const auto sc = config::Scene::load(app::make_schema(spec), "", {"dust.method=auto"});
  EXPECT_THROW(spec.configure(sc), config::ConfigError);
}

MOTE_INSTANTIATE_EVERY_SPACE(DustAutoTest);

}  // namespace
}  // namespace mote
