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
      EXPECT_NEAR(d.mom[0], p0, 1e-13 * std::max(d.mom_scale, d.mass * 1.0));
      // kinetic energy never above the initial one (drag only dissipates)
      EXPECT_LE(d.ekin, 0.5 * eps * (1 + 1e-12));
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
          EXPECT_NEAR(d.mom[0], d0.mom[0], 1e-13 * std::max(d0.mom_scale, d0.mass * 1.0));
          const double tol = std::string(var) == "eps" ? 1e-13 : 1e-6;
          EXPECT_NEAR(d.dust_mass, d0.dust_mass, tol * d0.dust_mass);
        }
}

MOTE_INSTANTIATE_EVERY_SPACE(DustExtremesTest);

}  // namespace
}  // namespace mote
