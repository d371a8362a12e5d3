// Stability of the dust methods at the extremes (every space): drag coefficients from 1e-6 to 1e8
// (t_s from 1e6 down to 1e-10: h >> c_s t_s and dt >> t_s for the implicit and one-fluid forms)
// and dust fractions from 1e-8 to 0.999, for the dusty box (two-fluid, full one fluid) and the
// one-fluid dusty wave (full; terminal-velocity approximation, both variables; heavy fluid). Each run (30 steps)
// must stay finite with 0 <= eps <= 1, conserve the total momentum to 1e-13 of the natural scale
// max(sum m|v|, M c_s) (pressure forces on a lattice are round-off of order M c_s / t), the
// dust mass to 1e-13 (eps variable; s = sqrt(eps rho) to 1e-6), and in the box the kinetic energy
// must never grow under drag alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "harness.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

using test::EverySpace;

class DustExtremesTest : public EverySpace {};

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

TEST_P(DustExtremesTest, DustyBox) {
  for (const char* method : {"two_fluid", "two_fluid_implicit", "one_fluid"})
  for (double K : {1e-6, 1e-3, 1.0, 1e3, 1e6, 1e8})
    for (double eps : {1e-8, 1e-6, 0.5, 0.99, 0.999}) {
      SCOPED_TRACE(std::string(method) + ", K = " + num(K) + ", eps = " + num(eps));
      auto run = app::run_in_memory(problems::dustybox_spec(),
                                    {std::string("dust.method=") + (std::string(method) == "one_fluid" ? "one_fluid" : "two_fluid"),
                                     std::string("dust.drag_integration=") + (std::string(method) == "two_fluid_implicit" ? "implicit" : "explicit"),
                                     "dust.K=" + num(K), "setup.rho_g=" + num(1 - eps),
                                     "setup.rho_d=" + num(eps), "setup.nx=16", "run.nmax=30", "run.tmax=1e30"},
                                    ex);
      const Diagnostics d = run.solver->diagnostics();
      EXPECT_NO_THROW(run.solver->check_finite());
      const double p0 = eps * 1.0;  // initial momentum per unit length: rho_d v_d0
      EXPECT_NEAR(d.mom[0], p0, test::by_precision(1e-13, 1e-5) * std::max(d.mom_scale, d.mass * 1.0));
      // kinetic energy never above the initial one (drag only dissipates)
      EXPECT_LE(d.ekin, 0.5 * eps * (1 + test::by_precision(1e-12, 1e-6)));
    }
}

TEST_P(DustExtremesTest, OneFluidDustyWave) {
  for (const char* method : {"one_fluid", "tva", "heavy"})
    for (const char* var : {"sqrt_rho_eps", "eps"})
      for (double K : {1e-6, 1.0, 1e3, 1e6, 1e8})
        for (double eps : {1e-8, 1e-6, 0.5, 0.99, 0.999}) {
          if (std::string(method) != "tva" && std::string(var) == "sqrt_rho_eps") continue;  // no variable choice
          SCOPED_TRACE(std::string(method) + " " + var + ", K = " + num(K) + ", eps = " + num(eps));
          const std::vector<std::string> ov = {std::string("dust.method=") + method, std::string("dust.variable=") + var,
                                               "dust.K=" + num(K), "setup.rho_g=" + num(1 - eps),
                                               "setup.rho_d=" + num(eps), "setup.nx=64", "run.nmax=30", "run.tmax=1e30"};
          auto start = app::run_in_memory(problems::dustywave_spec(), [&] {
            auto o = ov;
            o.back() = "run.tmax=0";
            return o;
          }(), ex);
          const Diagnostics d0 = start.solver->diagnostics();
          auto run = app::run_in_memory(problems::dustywave_spec(), ov, ex);
          EXPECT_NO_THROW(run.solver->check_finite());
          const Diagnostics d = run.solver->diagnostics();
          EXPECT_GE(d.eps_min, 0.0);
          EXPECT_LE(d.eps_max, 1.0);
          EXPECT_NEAR(d.mom[0], d0.mom[0], test::by_precision(1e-13, 1e-5) * std::max(d0.mom_scale, d0.mass * 1.0));
          const double tol = std::string(var) == "eps" ? test::by_precision(1e-13, 1e-5) : test::by_precision(1e-6, 1e-5);
          EXPECT_NEAR(d.dust_mass, d0.dust_mass, tol * d0.dust_mass);
        }
}

// Colliding dusty flows at Mach 50 (each state moving at 25 c_s towards x = 0, so a Mach-50
// collision at the centre and a strong rarefaction at the periodic boundary), dust-to-gas 1, drag
// from weak to extreme (h >> c_s t_s and dt >> t_s at K = 1e6). Two-fluid (explicit and implicit),
// tva (both variables) and heavy: 150 steps stay finite with 0 <= eps <= 1, conserve momentum to
// 1e-12 of sum m|v| and the dust mass to 1e-13 (s = sqrt(eps rho): 1e-3, measured <= 8.5e-5).
// The full one fluid is refused before the first step wherever t_s is above the time step (it
// fails mid-run there: eps left [-4, 3.7] at K = 1000, h collapsed at Mach 2 and K = 1), with a
// message naming two_fluid; at K = 1e6 it runs, bounded.
TEST_P(DustExtremesTest, Mach50DustyShock) {
  const char* methods[] = {"two_fluid", "two_fluid_implicit", "one_fluid", "tva_eps", "tva", "heavy"};
  for (const char* m : methods)
    for (double K : {1e-3, 1.0, 1e3, 1e6}) {
      const std::string method = m;
      SCOPED_TRACE(method + ", K = " + num(K));
      std::vector<std::string> ov = {"dust.K=" + num(K), "setup.nx=100", "setup.v_collide=25", "visc.alpha=1",
                                     "run.nmax=150", "run.tmax=1e30"};
      if (method == "two_fluid_implicit") {
        ov.insert(ov.end(), {"dust.method=two_fluid", "dust.drag_integration=implicit"});
      } else if (method == "tva_eps") {
        ov.insert(ov.end(), {"dust.method=tva", "dust.variable=eps"});
      } else {
        ov.push_back("dust.method=" + method);
      }
      auto initial = [&] {
        auto o = ov;
        o.push_back("run.nmax=0");
        return app::run_in_memory(problems::dustyshock_spec(), o, ex);
      };
      if (method == "one_fluid" && K < 1e6) {
        try {
          initial();
          ADD_FAILURE() << "one_fluid through a Mach-50 shock with t_s above dt was not refused";
        } catch (const DustValidityError& e) {
          EXPECT_NE(std::string(e.what()).find("two_fluid"), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("Mach"), std::string::npos) << e.what();
        }
        continue;
      }
      const Diagnostics d0 = initial().solver->diagnostics();
      auto run = app::run_in_memory(problems::dustyshock_spec(), ov, ex);
      EXPECT_NO_THROW(run.solver->check_finite());
      const Diagnostics d = run.solver->diagnostics();
      EXPECT_GE(d.eps_min, 0.0);
      EXPECT_LE(d.eps_max, 1.0);
      EXPECT_NEAR(d.mom[0], d0.mom[0], test::by_precision(1e-12, 1e-5) * d0.mom_scale);
      const double tol = method == "tva" ? 1e-3 : test::by_precision(1e-13, 1e-5);
      EXPECT_NEAR(d.dust_mass, d0.dust_mass, tol * d0.dust_mass);
      std::printf("mach 50 %s K=%g: %lld steps to t = %.3g, eps in [%.3g, %.3g], dust mass %.2e\n", m, K,
                  run.solver->nsteps(), run.solver->time(), d.eps_min, d.eps_max,
                  std::fabs(d.dust_mass - d0.dust_mass) / d0.dust_mass);
    }
}

// dust.method = auto on the same collision at K = 1 (St = 0.125 would otherwise pick the full one
// fluid): the one fluid refuses, and auto takes two-fluid, which runs bounded.
TEST_P(DustExtremesTest, AutoAvoidsOneFluidThroughStrongShocks) {
  auto run = app::run_in_memory(problems::dustyshock_spec(),
                                {"dust.method=auto", "dust.K=1", "setup.nx=100", "setup.v_collide=25", "run.nmax=50",
                                 "run.tmax=1e30"},
                                ex);
  EXPECT_EQ(run.solver->dust().method, DustMethod::TwoFluid);
  EXPECT_NO_THROW(run.solver->check_finite());
}

// Dust with inertia in a settling column (St = 0.6 at the midplane, about 28 at the surface): dust
// from the surface falls through the slower dust below within about a quarter orbit. Run long
// enough for that (t_run = 3 / Omega; without the refusal the run stopped at t = 1.96 at 400
// particles, one particle's h running away)
// the full one fluid is refused before the first step, naming the stream crossing and two_fluid;
// to t = 1 it runs bounded (the free surface folds on 2 % of the dust mass, below the 10 % bar);
// auto takes two-fluid at t_run = 3, which runs bounded.
TEST_P(DustExtremesTest, OneFluidRefusesCrossingDustStreams) {
  const std::vector<std::string> base = {"setup.nx=400", "run.dtout=1e30"};
  auto with = [&](std::vector<std::string> more) {
    auto o = base;
    o.insert(o.end(), more.begin(), more.end());
    return o;
  };
  try {
    app::run_in_memory(problems::dustysettle_spec(), with({"dust.method=one_fluid", "run.tmax=3"}), ex);
    ADD_FAILURE() << "one_fluid with crossing dust streams was not refused";
  } catch (const DustValidityError& e) {
    EXPECT_NE(std::string(e.what()).find("streams would cross"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("two_fluid"), std::string::npos) << e.what();
  }
  auto run = app::run_in_memory(problems::dustysettle_spec(), with({"dust.method=one_fluid", "run.tmax=1"}), ex);
  EXPECT_NEAR(run.solver->time(), 1.0, 1e-12);
  EXPECT_NO_THROW(run.solver->check_finite());
  const Diagnostics d = run.solver->diagnostics();
  EXPECT_GE(d.eps_min, 0.0);
  EXPECT_LE(d.eps_max, 1.0);
  auto start = app::run_in_memory(problems::dustysettle_spec(), with({"dust.method=one_fluid", "run.tmax=1", "run.nmax=0"}), ex);
  const StreamCrossing c1 = start.solver->stream_crossing(1.0), c3 = start.solver->stream_crossing(3.0);
  EXPECT_LT(c1.mass_fraction, 0.05);
  EXPECT_GT(c3.mass_fraction, 0.2);
  std::printf("settling column, one_fluid: folding dust mass %.3g (t_run = 1), %.3g (t_run = 3); to t = 1 eps in [%.3g, %.3g]\n",
              c1.mass_fraction, c3.mass_fraction, d.eps_min, d.eps_max);
  // with a rebuild due (force_rebuild(), as after a snapshot or an accretion) the pairs are built
  // afresh from the current state (R h, no skin): the same estimate as over the cached list
  start.solver->force_rebuild();
  const long long nrebuilds = start.solver->nrebuilds();
  const StreamCrossing f3 = start.solver->stream_crossing(3.0);
  EXPECT_NEAR(f3.max_fold, c3.max_fold, 1e-12 * c3.max_fold);
  EXPECT_NEAR(f3.mass_fraction, c3.mass_fraction, 1e-14);
  EXPECT_EQ(start.solver->nrebuilds(), nrebuilds) << "the query rebuilds nothing of the solver's";
  auto two = app::run_in_memory(problems::dustysettle_spec(), with({"dust.method=auto", "run.tmax=3", "run.nmax=200"}), ex);
  EXPECT_EQ(two.solver->dust().method, DustMethod::TwoFluid);
  EXPECT_NO_THROW(two.solver->check_finite());
}

// The stream-crossing estimate between steps, after an accretion has removed particles (and
// reordered the rest) since the last list: that of the same particles (every field) copied into
// a new solver. Before 2026-12-22 it ran over the list from before the removal (a wrong estimate,
// and reads past the arrays).
TEST_P(DustExtremesTest, StreamCrossingAfterAnAccretion) {
  const auto spec = problems::dustydisc_spec();
  auto run = app::run_in_memory(spec,
                                {"setup.n=3000", "setup.r_in=10", "setup.r_out=60", "setup.grain_size_cm=0.1",
                                 "dust.method=one_fluid", "external.accretion_radius=12", "run.tmax=60", "run.nmax=1"},
                                ex);
  ASSERT_GT(run.solver->naccreted(), 0);
  const StreamCrossing c = run.solver->stream_crossing(30.0);
  auto copy = make_solver(spec.configure(run.scene), ex);
  copy->particles() = std::as_const(*run.solver).particles();
  const StreamCrossing r = copy->stream_crossing(30.0);
  std::printf("disc, one fluid, %lld accreted in the first step: max -div xi %.6g (in a new solver %.6g)\n",
              run.solver->naccreted(), c.max_fold, r.max_fold);
  ASSERT_TRUE(std::isfinite(r.max_fold));
  EXPECT_GT(r.max_fold, 0.0);
  EXPECT_NEAR(c.max_fold, r.max_fold, 1e-12 * r.max_fold);
  EXPECT_DOUBLE_EQ(c.mass_fraction, r.mass_fraction);
}

MOTE_INSTANTIATE_EVERY_SPACE(DustExtremesTest);

}  // namespace
}  // namespace mote
