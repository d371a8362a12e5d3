// Validation tests of the hydro test problems against their exact solutions, on every execution
// space: Sod (L1 bounds and order), the linear sound wave (second-order convergence) and the 3D
// Sedov blast (momentum and energy conservation). Bit-reproducibility lives in test_reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "mote/exact/norms.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

using test::EverySpace;

class SodTest : public EverySpace {};
class SoundWaveTest : public EverySpace {};
class SedovTest : public EverySpace {};

// Sod, 1D, gamma = 1.4, t = 0.2, alpha = 1, alpha_u = 1, M4, hfact 1.2, |x| <= 0.5.
// Bounds: measured L1 at nx = 400 are rho 0.0076, v 0.021, P 0.0074 (dense-state particles per
// unit length); bounds sit 30 % above. Order from nx = 200 to 800 must be >= 0.8 for each.
TEST_P(SodTest, L1ErrorsBoundedAndConverging) {
  std::vector<double> nx = {200, 400, 800};
  std::vector<problems::Norms> e;
  for (double n : nx) {
    auto run = app::run_in_memory(problems::sod_spec(), {"setup.nx=" + std::to_string(int(n))}, ex);
    e.push_back(problems::sod_errors(*run.solver, run.scene));
    std::printf("sod nx=%4d  L1 rho %.5f  v %.5f  P %.5f\n", int(n), e.back().l1_rho, e.back().l1_v, e.back().l1_P);
  }
  EXPECT_LT(e[1].l1_rho, 0.0100);
  EXPECT_LT(e[1].l1_v, 0.0280);
  EXPECT_LT(e[1].l1_P, 0.0100);
  const double o_rho = exact::convergence_order(nx[0], e[0].l1_rho, nx[2], e[2].l1_rho);
  const double o_v = exact::convergence_order(nx[0], e[0].l1_v, nx[2], e[2].l1_v);
  const double o_P = exact::convergence_order(nx[0], e[0].l1_P, nx[2], e[2].l1_P);
  std::printf("sod orders: rho %.2f  v %.2f  P %.2f\n", o_rho, o_v, o_P);
  EXPECT_GE(o_rho, 0.8);
  EXPECT_GE(o_v, 0.8);
  EXPECT_GE(o_P, 0.8);
}

// Linear sound wave, 1D, amplitude 1e-4, no dissipation, one period: second-order convergence
// of the L2 velocity error from 32 to 256 particles per wavelength.
TEST_P(SoundWaveTest, SecondOrderConvergence) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  std::vector<double> nx = {32, 64, 128, 256};
  std::vector<double> err;
  for (double n : nx) {
    auto run = app::run_in_memory(problems::soundwave_spec(), {"setup.nx=" + std::to_string(int(n))}, ex);
    err.push_back(problems::soundwave_errors(*run.solver, run.scene).l2_v);
    std::printf("soundwave nx=%4d  relative L2(v) %.4e\n", int(n), err.back());
  }
  const double order = exact::convergence_order(nx.front(), err.front(), nx.back(), err.back());
  std::printf("soundwave order 32->256: %.3f\n", order);
  EXPECT_GE(order, 1.8);
  EXPECT_LT(err[1], 0.05);  // 64 particles per wavelength: within 5 % of the amplitude
}

// 3D Sedov blast, 16^3 particles, to t = 0.03 with Courant factor 0.15: total momentum conserved
// to 1e-13 relative to sum m|v|, total energy to 1e-3. (The energy error of the global-step
// leapfrog is first order in the Courant factor during the blast's start: measured -1.4e-3 at
// 0.3, -6.4e-4 at 0.15, -3.6e-4 at 0.1.)
TEST_P(SedovTest, ConservesMomentumAndEnergy) {
  auto run = app::run_in_memory(problems::sedov_spec(), {"setup.nx=16", "run.tmax=0.03", "timestep.c_cour=0.15"}, ex);
  const Diagnostics d = run.solver->diagnostics();
  // energy at t = 0: the deposited blast energy plus the ambient thermal energy
  const double e0 = 1.0 + 1e-5 / (5.0 / 3.0 - 1.0);
  std::printf("sedov: steps %lld, |P| / sum m|v| = %.3e, (E - E0)/E0 = %.3e\n", run.solver->nsteps(),
              d.totmom / d.mom_scale, (d.etot - e0) / e0);
  EXPECT_GT(run.solver->nsteps(), 10);
  EXPECT_LT(d.totmom / d.mom_scale, test::by_precision(1e-13, 1e-7));  // float: 3.0e-9
  EXPECT_LT(std::fabs(d.etot - e0) / e0, 1e-3);
  const problems::Norms n = problems::sedov_errors(*run.solver, run.scene);
  EXPECT_LT(n.l1_rho, 1.0);  // coarse: the blast is resolved by a few smoothing lengths only
}

MOTE_INSTANTIATE_EVERY_SPACE(SodTest);
MOTE_INSTANTIATE_EVERY_SPACE(SoundWaveTest);
MOTE_INSTANTIATE_EVERY_SPACE(SedovTest);

}  // namespace
}  // namespace mote
