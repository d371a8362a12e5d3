// Tests of the one-fluid dust methods on every execution space: the dusty wave against the
// four-mode exact solution (two-fluid; terminal-velocity approximation with s = sqrt(eps rho) and
// with eps; the heavy fluid), the Laibe & Price (2012a) resolution finding, dust diffusion through fixed particles against the Barenblatt solution,
// dust-mass conservation, eps >= 0, the validity bookkeeping of the terminal-velocity method, and
// the total energy of every method with an adiabatic gas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "harness.hpp"
#include "mote/exact/dustybox.hpp"
#include "mote/physics/dust/drag.hpp"
#include "mote/app/snapshot_io.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

using test::EverySpace;

class DustTest : public EverySpace {};

// Runs the dusty box with the given overrides to each fraction of t_s and returns the largest
// |Delta v - exact| / Delta v0 met at those times.
struct DustyBoxResult {
  double worst = 0;
  double worst_rel = 0;
  long long steps = 0;
};
DustyBoxResult dustybox_run(const ExecutionSpace& ex, const std::vector<std::string>& overrides, double ts,
                            std::initializer_list<double> fractions) {
  const auto spec = problems::dustybox_spec();
  const auto sc = config::Scene::load(app::make_schema(spec), "", overrides);
  auto s = make_solver(spec.configure(sc), ex);
  spec.setup(*s, sc);
  s->initialise();
  const exact::DustyBox box = problems::dustybox_exact(sc);
  DustyBoxResult r;
  for (double frac : fractions) {
    while (s->time() < frac * ts - 1e-12 * ts) s->step(frac * ts - s->time());
    const double dvx = exact::dustybox_delta_v(box, s->time());
    r.worst = std::max(r.worst, std::fabs(problems::dustybox_delta_v(*s) - dvx));
    r.worst_rel = std::max(r.worst_rel, std::fabs(problems::dustybox_delta_v(*s) - dvx) / std::fabs(dvx));
  }
  r.steps = s->nsteps();
  return r;
}


// 1D dusty wave, rho_g = rho_d = 1, c_s = 1, amplitude 1e-4, 100 particles per wavelength, t = 1.
// Errors of v, rho_g, rho_d relative to the amplitude. Measured (TVA, s variable): K = 100:
// 0.0059 / 0.0059 / 0.0051; K = 1000: 0.0071 / 0.0067 / 0.0065. Bound: 0.012 for each.
TEST_P(DustTest, DustyWaveTerminalVelocity) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  for (const char* var : {"sqrt_rho_eps", "eps"})
    for (int K : {100, 1000}) {
      auto run = app::run_in_memory(problems::dustywave_spec(),
                                    {"dust.K=" + std::to_string(K), std::string("dust.variable=") + var}, ex);
      const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
      std::printf("dustywave tva (%s) K=%d: v %.4f rho_g %.4f rho_d %.4f\n", var, K, e.v_gas, e.rho_gas, e.rho_dust);
      EXPECT_LT(e.v_gas, 0.012);
      EXPECT_LT(e.rho_gas, 0.012);
      EXPECT_LT(e.rho_dust, 0.012);
    }
}

// Heavy fluid (eps advected, Delta v = 0) at K = 1000: the coupled wave at c_s/sqrt(2) without its
// (small) damping. Measured 0.0083 / 0.0079 / 0.0142.
TEST_P(DustTest, DustyWaveHeavyFluid) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  auto run = app::run_in_memory(problems::dustywave_spec(), {"dust.K=1000", "dust.method=heavy"}, ex);
  const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
  std::printf("dustywave heavy K=1000: v %.4f rho_g %.4f rho_d %.4f\n", e.v_gas, e.rho_gas, e.rho_dust);
  EXPECT_LT(e.v_gas, 0.012);
  EXPECT_LT(e.rho_gas, 0.012);
  EXPECT_LT(e.rho_dust, 0.02);
}

// Dust diffusion (3D, 16^3 fixed particles, M6, t_s = 0.1, t = 1): eps against the Barenblatt
// solution, eps >= 0 everywhere with the s variable, and the dust mass conserved (to round-off
// with the eps variable, whose pair terms are antisymmetric).
TEST_P(DustTest, DustyDiffuse) {
  for (const char* var : {"sqrt_rho_eps", "eps"}) {
    auto run = app::run_in_memory(problems::dustydiffuse_spec(),
                                  {"setup.nx=16", "run.tmax=1", std::string("dust.variable=") + var}, ex);
    const problems::Norms e = problems::dustydiffuse_errors(*run.solver, run.scene);
    const Diagnostics d = run.solver->diagnostics();
    auto fresh = app::run_in_memory(problems::dustydiffuse_spec(),
                                    {"setup.nx=16", "run.tmax=0", std::string("dust.variable=") + var}, ex);
    const double m0 = fresh.solver->diagnostics().dust_mass;
    std::printf("dustydiffuse (%s): L1 %.3e L2 %.3e, eps in [%.3e, %.3e], dust mass change %.3e\n", var, e.l1_rho,
                e.l2_rho, d.eps_min, d.eps_max, (d.dust_mass - m0) / m0);
    EXPECT_LT(e.l1_rho, 1.0e-3);  // measured 5.5e-4 (s), 3.3e-4 (eps); eps0 = 0.1
    EXPECT_GE(d.eps_min, 0.0);
    EXPECT_LE(d.eps_max, 0.1);
    if (std::string(var) == "eps") {
      EXPECT_LT(std::fabs(d.dust_mass - m0) / m0, test::by_precision(1e-13, 1e-7));  // float: 3.0e-9
    } else {
      EXPECT_LT(std::fabs(d.dust_mass - m0) / m0, 2e-2);
    }
  }
}

// The terminal-velocity approximation outside its validity: at K = 1 the stopping time (0.5)
// is far above the time step, and the solver records it (the app warns).
TEST_P(DustTest, TerminalVelocityValidityIsTracked) {
  auto valid = app::run_in_memory(problems::dustywave_spec(), {"dust.K=1000", "run.tmax=0.1"}, ex);
  EXPECT_EQ(valid.solver->dust_validity().steps_ts_above_dt, 0);
  auto invalid = app::run_in_memory(problems::dustywave_spec(), {"dust.K=1", "run.tmax=0.1"}, ex);
  const DustValidity& v = invalid.solver->dust_validity();
  std::printf("tva at K=1: max t_s/dt %.1f over %lld steps, %lld particles, diffusion-limited steps %lld\n",
              v.max_ts_over_dt, v.steps_ts_above_dt, v.particles_ts_above_dt, v.steps_diffusion_limited);
  EXPECT_GT(v.steps_ts_above_dt, 0);
  EXPECT_GT(v.max_ts_over_dt, 10.0);
  EXPECT_EQ(v.particles_ts_above_dt, static_cast<long long>(invalid.solver->particles().size()));
}

// Two-fluid dusty wave at weak drag (K = 0.01): the gas velocity converges at second order from
// 32 to 256 particles per wavelength per phase (measured L2/A 0.099, 0.025, 0.0063, 0.0016).
TEST_P(DustTest, DustyWaveTwoFluidConvergesAtWeakDrag) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  std::vector<double> nx = {32, 64, 128, 256}, err;
  for (double n : nx) {
    auto run = app::run_in_memory(problems::dustywave_spec(),
                                  {"dust.method=two_fluid", "dust.K=0.01", "setup.nx=" + std::to_string(int(n))}, ex);
    const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
    err.push_back(e.v_gas);
    std::printf("two-fluid K=0.01 nx=%d: v_gas %.4e v_dust %.4e rho_g %.4e rho_d %.4e\n", int(n), e.v_gas, e.v_dust,
                e.rho_gas, e.rho_dust);
    EXPECT_LT(e.v_dust, 1e-3);
    EXPECT_LT(e.rho_dust, 0.05);
  }
  const double order = std::log(err.front() / err.back()) / std::log(nx.back() / nx.front());
  std::printf("two-fluid K=0.01 order of v_gas: %.3f\n", order);
  EXPECT_GE(order, 1.8);
  // K = 1 (t_s = 0.5, resolved at 100 per wavelength): measured v_g 0.0062, v_d 0.0004
  auto run = app::run_in_memory(problems::dustywave_spec(), {"dust.method=two_fluid", "dust.K=1"}, ex);
  const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
  EXPECT_LT(e.v_gas, 0.012);
  EXPECT_LT(e.v_dust, 0.012);
  EXPECT_LT(e.rho_gas, 0.012);
  EXPECT_LT(e.rho_dust, 0.012);
}

// Laibe & Price (2012a) Figs. 8-9 at the sizes that fit CI: dusty wave at K = 100, dust-to-gas 1
// (t_s = 0.005, so h < c_s t_s needs about 240 particles per wavelength). The two-fluid wave is
// over-damped at low resolution (kinetic energy at t = 1 measured 7 % of the exact value at 32,
// 84 % at 128) and converges by 512 (99 %); the one-fluid methods (full and terminal-velocity)
// are accurate already at 32.
TEST_P(DustTest, ResolutionStudyTwoFluidOverdampsOneFluidDoesNot) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  auto ke_ratio = [&](const char* method, int nx) {
    auto run = app::run_in_memory(problems::dustywave_spec(),
                                  {std::string("dust.method=") + method, "dust.K=100", "setup.nx=" + std::to_string(nx)}, ex);
    const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
    std::printf("K=100 %s nx=%d: E/E_exact %.4f, L2(v)/A %.4f\n", method, nx, e.ekin / e.ekin_exact, e.v_gas);
    return e.ekin / e.ekin_exact;
  };
  const double tf32 = ke_ratio("two_fluid", 32), tf128 = ke_ratio("two_fluid", 128), tf512 = ke_ratio("two_fluid", 512);
  EXPECT_LT(tf32, 0.5);
  EXPECT_LT(tf128, 0.95);
  EXPECT_GT(tf128, tf32);
  EXPECT_NEAR(tf512, 1.0, 0.03);
  EXPECT_NEAR(ke_ratio("tva", 32), 1.0, 0.02);
  EXPECT_NEAR(ke_ratio("one_fluid", 32), 1.0, 0.02);
  EXPECT_NEAR(ke_ratio("one_fluid", 64), 1.0, 0.02);
  EXPECT_NEAR(ke_ratio("tva", 64), 1.0, 0.02);
}

// Two-fluid dusty box (1D, 32 particles per unit length per phase, explicit drag with
// dt < 0.1 t_s): Delta v(t) against the closed form at t = t_s/4, t_s/2, t_s for K = 0.01, 1, 100.
// The error (measured <= 1.3e-3 of Delta v0) is set by the SPH density on the lattice (+0.18 %),
// which enters the pair drag rate as 1/(rho_g rho_d); momentum is conserved to round-off and the
// kinetic energy never grows.
TEST_P(DustTest, DustyBoxTwoFluid) {
  for (double K : {0.01, 1.0, 100.0}) {
    const auto spec = problems::dustybox_spec();
    const auto sc = config::Scene::load(app::make_schema(spec), "", {"dust.K=" + std::to_string(K), "dust.c_drag=0.1"});
    auto s = make_solver(spec.configure(sc), ex);
    spec.setup(*s, sc);
    s->initialise();
    const exact::DustyBox box = problems::dustybox_exact(sc);
    const double ts = 0.5 / K;  // rho_g rho_d / (K rho)
    const Diagnostics d0 = s->diagnostics();
    double ke_prev = d0.ekin, worst = 0;
    for (double frac : {0.25, 0.5, 1.0}) {
      while (s->time() < frac * ts - 1e-12 * ts) {
        s->step(frac * ts - s->time());
        const double ke = s->diagnostics().ekin;
        EXPECT_LE(ke, ke_prev * (1 + 1e-14));
        ke_prev = ke;
      }
      const double dv = problems::dustybox_delta_v(*s), dvx = exact::dustybox_delta_v(box, s->time());
      worst = std::max(worst, std::fabs(dv - dvx));
      // K = 0.01 (t_s = 50, 4456 steps at the Courant limit): the pressureless dust lattice,
      // drifting through the gas, clumps from numerical noise, as the drifting box's
      // instability makes it (the drag per unit dust mass, K Delta v / rho_d, is weaker where the
      // dust is denser: DustyBoxModeGrowsAsLinearTheory, fastest at the shortest wavelengths).
      // In double the noise is mostly the h iteration's tolerance, which mote-dustybox sets to
      // 1e-10 (SeededByTheSmoothingLengthTolerance: at the global 1e-6 the box is 3.0e-2 off at
      // 2 t_s); float's round-off starts it at 2.5e-4 (the dust density's spread at t = 15),
      // clumps the lattice by t ~ 40 and puts it 3.3e-2 off at t_s. Float asserts t_s/4 and
      // t_s/2 there.
      if (!(test::single_precision && K < 0.1 && frac == 1.0)) {
        EXPECT_LT(std::fabs(dv - dvx), 6e-3) << "K = " << K << " t/t_s = " << frac;
      }
    }
    const Diagnostics d1 = s->diagnostics();
    std::printf("dustybox two-fluid K=%g: max |dv - exact|/dv0 %.2e over %lld steps, momentum %.3e -> %.3e\n", K, worst,
                s->nsteps(), d0.mom[0], d1.mom[0]);
    EXPECT_NEAR(d1.mom[0], d0.mom[0], test::by_precision(1e-13, 1e-5) * d0.mom_scale);  // float: 6.4e-7
  }
}

// Dusty box against the closed forms (PHYSICS.md section 7) for both methods that evolve Delta v,
// linear drag at K = 0.01, 1, 100 (to t = t_s/4, t_s/2, t_s) and the power-law (K = K0 |dv|) and
// Epstein-Kwok (dv0 = 3 c_s) laws (to 1/4, 1/2, 1 and 2 times rho_*/K0); the error is relative to
// the exact Delta v(t) at each time. M6, two-fluid explicit drag with dt < 0.005 t_s.
//  - hfact 1.0: the B-spline kernels at h = dx reproduce polynomials on the lattice, so the SPH
//    density and the double-hump sums are exact for any offset of the dust lattice, and what is
//    left is the time integration (two-fluid, second order in dt/t_s) and h round-off. Bound 1e-4,
//    measured: one-fluid <= 7.2e-6 (linear K >= 1 to round-off), two-fluid <= 2.9e-5.
//  - hfact 1.2 (the default): the lattice sums carry an error that depends on where the dust
//    lattice sits between gas particles; it shows most at K = 100, where the lattices barely move
//    relative to each other within t_s. Bound 5e-4, measured: one-fluid <= 7.6e-5, two-fluid
//    <= 2.9e-4 (K = 100; 7.8e-5 elsewhere).
TEST_P(DustTest, DustyBoxAgainstClosedForms) {
  const double pi = 3.14159265358979323846;
  struct Case {
    std::vector<std::string> keys;
    double tau;  // t_s for linear drag, rho_*/K0 otherwise
    std::initializer_list<double> fractions;
  };
  const std::initializer_list<double> linear_times{0.25, 0.5, 1.0}, law_times{0.25, 0.5, 1.0, 2.0};
  // (K = 0.01 runs to t = 50 on the Courant step; 8 particles per unit length keep that to ~1000
  // steps, and the lattice sums do not depend on the spacing.)
  const Case cases[] = {{{"dust.K=0.01", "setup.nx=8"}, 50.0, linear_times},
                        {{"dust.K=1"}, 0.5, linear_times},
                        {{"dust.K=100"}, 0.005, linear_times},
                        {{"dust.drag=power_law", "dust.K=1", "dust.power=1"}, 0.5, law_times},
                        {{"dust.drag=epstein", "dust.grain_size=2", "dust.grain_density=1", "setup.vd0=3"},
                         0.5 / (std::sqrt(8 / pi) / 2), law_times}};
  for (const char* hfact : {"1.0", "1.2"})
    for (const char* method : {"one_fluid", "two_fluid"}) {
      double worst = 0;
      for (const Case& c : cases) {
        std::vector<std::string> ov = c.keys;
        ov.insert(ov.end(), {std::string("dust.method=") + method, "kernel.type=M6", "dust.c_drag=0.005",
                             std::string("hydro.hfact=") + hfact});
        const auto r = dustybox_run(ex, ov, c.tau, c.fractions);
        std::printf("dustybox %s hfact %s %s %s: max |dv - exact|/|exact| %.2e in %lld steps\n", method, hfact,
                    c.keys[0].c_str(), c.keys.size() > 1 ? c.keys[1].c_str() : "", r.worst_rel, r.steps);
        worst = std::max(worst, r.worst_rel);
      }
      EXPECT_LT(worst, std::string(hfact) == "1.0" ? 1e-4 : 5e-4) << method << " hfact " << hfact;
    }
}

// Implicit two-fluid drag: the time step is free of t_s (K = 100 reaches t_s in one step,
// K = 1e4 runs 100 t_s in a few steps) and Delta v follows the closed form within 5e-4 of Delta v0
// (M6; measured 6.8e-5 at K = 1, 3e-4 with one step of dt = t_s at K = 100); K = 1e4 relaxes to
// zero without overshoot.
TEST_P(DustTest, DustyBoxTwoFluidImplicit) {
  for (double K : {1.0, 100.0, 1e4}) {
    const auto spec = problems::dustybox_spec();
    const auto sc = config::Scene::load(app::make_schema(spec), "",
                                        {"dust.drag_integration=implicit", "dust.K=" + std::to_string(K), "kernel.type=M6"});
    auto s = make_solver(spec.configure(sc), ex);
    spec.setup(*s, sc);
    s->initialise();
    const exact::DustyBox box = problems::dustybox_exact(sc);
    const double ts = 0.5 / K;
    double worst = 0;
    for (double frac : {0.5, 1.0, 100.0}) {
      if (K < 10 && frac > 10) break;  // the long relaxation only where t_s is below the Courant step
      while (s->time() < frac * ts - 1e-12 * ts) {
        s->step(frac * ts - s->time());
        ASSERT_GE(problems::dustybox_delta_v(*s), -1e-9);  // never overshoots past zero (beyond round-off)
      }
      worst = std::max(worst, std::fabs(problems::dustybox_delta_v(*s) - exact::dustybox_delta_v(box, s->time())));
    }
    std::printf("dustybox two-fluid implicit K=%g: max |dv - exact|/dv0 %.2e in %lld steps\n", K, worst, s->nsteps());
    EXPECT_LT(worst, 5e-4) << "K = " << K;
    if (K > 1) {
      EXPECT_LT(s->nsteps(), 120);
    }
  }
}

// The drifting dusty box is unstable (exact::dustybox_mode): at constant K the dust's drag per
// unit mass falls where the dust is denser, so a dust-density mode grows, faster at shorter
// wavelengths. Seeded at k = 8 pi (setup.mode = 4, amplitude 1e-4; K = 0.01, t_s = 50, Dv0 = cs),
// it grows 2.73 times by t = 5 and 14.6 by t = 10 in the linear theory.
// Two fluid, 128 and 256 particles per unit length per phase, t = 5: the growth within 2 % and 1 %
// of the linear theory (measured 1.09 %, 0.53 %; by t = 10 2.1 % and 0.78 %, mote-dustybox), and
// the complex amplitude (growth and phase) within 2 % (measured 1.1 %, 0.75 %; its phase error
// has a floor from the box's drift, whose drag rate the lattice sum sets 7e-4 off at any
// resolution: by t = 10 the complex error is 2.8 % and 2.9 %).
// Full one fluid: the dust is carried by the mixture's particles, its drift relative to them by
// the eps equation's SPH divergence, whose dispersion error at this drift is large: the complex
// amplitude at t = 0.5 is off by 0.50, 0.14, 0.035 at 64, 128, 256 particles per unit length
// (second order, in proportion to Dv0), bounded at 0.05 at 256 and order 1.8 between.
TEST_P(DustTest, DustyBoxModeGrowsAsLinearTheory) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  const std::vector<std::string> base = {"dust.K=0.01", "setup.mode=4"};
  auto run = [&](const std::string& method, int nx, std::initializer_list<double> times) {
    std::vector<std::string> o = base;
    o.push_back("dust.method=" + method);
    o.push_back("setup.nx=" + std::to_string(nx));
    const auto spec = problems::dustybox_spec();
    const auto sc = config::Scene::load(app::make_schema(spec), "", o);
    auto s = make_solver(spec.configure(sc), ex);
    spec.setup(*s, sc);
    s->initialise();
    const double a0 = std::abs(problems::dustybox_mode_exact(sc, 0.0).rho_d);
    std::vector<std::pair<double, double>> out;  // (growth error, complex error) at each time
    for (double t : times) {
      while (s->time() < t - 1e-12) s->step(t - s->time());
      const exact::DustyBoxMode got = problems::dustybox_mode_amplitudes(*s, 4);
      const exact::DustyBoxMode lin = problems::dustybox_mode_exact(sc, t);
      const double growth = std::abs(got.rho_d) / a0, growth_lin = std::abs(lin.rho_d) / a0;
      out.emplace_back(std::fabs(growth / growth_lin - 1), std::abs(got.rho_d - lin.rho_d) / std::abs(lin.rho_d));
      std::printf("dustybox mode 4, %s nx=%d, t=%g: grew %.4f (linear %.4f), complex error %.4f, rho_g error %.2e\n",
                  method.c_str(), nx, t, growth, growth_lin, out.back().second,
                  std::abs(got.rho_g - lin.rho_g) / std::abs(lin.rho_d));
    }
    return out;
  };
  const auto two128 = run("two_fluid", 128, {5.0}), two256 = run("two_fluid", 256, {5.0});
  EXPECT_LT(two128[0].first, 0.02);
  EXPECT_LT(two256[0].first, 0.01);
  EXPECT_LT(two128[0].second, 0.02);
  EXPECT_LT(two256[0].second, 0.02);
  double e[3];
  for (int i = 0; i < 3; ++i) e[i] = run("one_fluid", 64 << i, {0.5})[0].second;
  EXPECT_LT(e[2], 0.05);
  EXPECT_GT(std::log2(e[0] / e[1]), 1.8);
  EXPECT_GT(std::log2(e[1] / e[2]), 1.8);
}

// The full one fluid stops where eps leaves [0, 1] (its t_s = eps (1 - eps) rho / K would change
// sign and Delta v run away), naming the particle of the smallest id there, its eps and the
// method to use, before anything else is computed from it.
TEST_P(DustTest, OneFluidStopsWhereEpsLeavesZeroOne) {
  const auto spec = problems::dustybox_spec();
  const auto sc = config::Scene::load(app::make_schema(spec), "", {"dust.method=one_fluid", "setup.nx=32"});
  auto s = make_solver(spec.configure(sc), ex);
  spec.setup(*s, sc);
  ParticleSet& ps = s->particles();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.id[i] == 20) ps.data(s->fields().eps)[i] = Real(-0.1);
    if (ps.id[i] == 7) ps.data(s->fields().eps)[i] = Real(1.25);
  }
  try {
    s->initialise();
    FAIL() << "no NonFiniteError";
  } catch (const NonFiniteError& e) {
    const std::string m = e.what();
    std::printf("%s\n", m.c_str());
    EXPECT_NE(m.find("dust fraction eps = 1.25 outside [0, 1] at particle 7 (x = "), std::string::npos) << m;
    EXPECT_NE(m.find("use dust.method = two_fluid"), std::string::npos) << m;
  }
}

// Implicit drag on the dusty wave at K = 1000 (t_s = 5e-4, 256 particles per wavelength): stable
// at the Courant step (3x fewer steps than explicit), and no more damped than the explicit
// scheme (kinetic energy at t = 1 measured 0.79 of exact, explicit 0.64: both still over-damped,
// as the implicit update lifts the time-step limit, not the resolution limit h < c_s t_s).
TEST_P(DustTest, DustyWaveTwoFluidImplicit) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  auto run = [&](const char* integ) {
    auto r = app::run_in_memory(problems::dustywave_spec(),
                                {"dust.method=two_fluid", "dust.K=1000", "setup.nx=256", std::string("dust.drag_integration=") + integ}, ex);
    const problems::DustyWaveNorms e = problems::dustywave_errors(*r.solver, r.scene);
    std::printf("dustywave two-fluid %s K=1000: E/E_exact %.3f, v_gas %.4f, %lld steps\n", integ, e.ekin / e.ekin_exact,
                e.v_gas, r.solver->nsteps());
    return std::make_pair(e, r.solver->nsteps());
  };
  const auto [ex_e, ex_n] = run("explicit");
  const auto [im_e, im_n] = run("implicit");
  EXPECT_LT(im_n * 2, ex_n);
  EXPECT_GE(im_e.ekin / im_e.ekin_exact, ex_e.ekin / ex_e.ekin_exact - 0.02);
  EXPECT_LT(im_e.v_gas, 0.1);
}

// Full one fluid on the dusty wave, K = 0.01 ... 1000 at 100 particles per wavelength: gas and
// dust velocities (v -/+ Delta v) and densities within 1.5 % of the amplitude (measured <= 1.1 %).
TEST_P(DustTest, DustyWaveOneFluid) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  for (double K : {0.01, 1.0, 100.0, 1000.0}) {
    auto run = app::run_in_memory(problems::dustywave_spec(), {"dust.method=one_fluid", "dust.K=" + std::to_string(K)}, ex);
    const problems::DustyWaveNorms e = problems::dustywave_errors(*run.solver, run.scene);
    std::printf("dustywave one-fluid K=%g: v_g %.4f v_d %.4f rho_g %.4f rho_d %.4f\n", K, e.v_gas, e.v_dust, e.rho_gas,
                e.rho_dust);
    EXPECT_LT(e.v_gas, 0.015);
    EXPECT_LT(e.v_dust, 0.015);
    EXPECT_LT(e.rho_gas, 0.015);
    EXPECT_LT(e.rho_dust, 0.015);
  }
}

// DUSTYSHOCK (1D isothermal, rho_g = 1 | 0.125, dust-to-gas 1, 400 particles per unit length in
// the dense gas, t = 0.2), volume-weighted L1 errors over |x| <= 0.5, bounds 30 % above the
// measured values. K = 0, two-fluid, against the decoupled solution (measured rho_g 0.0075,
// v_g 0.025; the dust stays exactly at rest). K = 1000 against the strong-coupling limit (the
// isothermal shock at c_s/sqrt(2)): one fluid (rho_g 0.0080, v_g 0.019) and terminal velocity
// (0.0079, 0.019) resolve it; two-fluid at this resolution does not (0.064, 0.14: LP2012a need
// ~1e4 particles).
TEST_P(DustTest, DustyShock) {
  auto run = [&](const char* method, const char* K) {
    auto r = app::run_in_memory(problems::dustyshock_spec(), {std::string("dust.method=") + method, std::string("dust.K=") + K}, ex);
    const problems::DustyShockNorms e = problems::dustyshock_errors(*r.solver, r.scene);
    std::printf("dustyshock %s K=%s: rho_g %.4f v_g %.4f rho_d %.4f v_d %.4f\n", method, K, e.rho_gas, e.v_gas,
                e.rho_dust, e.v_dust);
    return e;
  };
  const auto decoupled = run("two_fluid", "0");
  EXPECT_LT(decoupled.rho_gas, 0.010);
  EXPECT_LT(decoupled.v_gas, 0.032);
  EXPECT_EQ(decoupled.v_dust, 0.0);
  EXPECT_LT(decoupled.rho_dust, 0.0046);
  for (const char* m : {"one_fluid", "tva"}) {
    const auto e = run(m, "1000");
    EXPECT_LT(e.rho_gas, 0.0105);
    EXPECT_LT(e.v_gas, 0.025);
    EXPECT_LT(e.rho_dust, 0.0105);
    EXPECT_LT(e.v_dust, 0.025);
  }
  const auto tf = run("two_fluid", "1000");
  EXPECT_GT(tf.v_gas, 3 * 0.019);  // over-damped at h >> c_s t_s
}

// DUSTYSETTLE (1D disc column, H = Omega = 1, Epstein drag with St = 0.01 at the midplane, 400 gas
// particles, t = 0.3): the dust settles relative to the gas at the terminal velocity
// -Omega^2 z t_s over 0.3 H < |z| < 1.5 H (St <= 0.03 there). Measured ratios: one fluid 1.0008,
// terminal velocity 1.0002, two-fluid 1.0088; the heavy fluid, valid only as t_s -> 0, does not
// settle (0).
TEST_P(DustTest, DustySettleAtTerminalVelocity) {
  std::vector<double> ratios;
  for (const char* m : {"one_fluid", "tva", "two_fluid"}) {
    auto run = app::run_in_memory(problems::dustysettle_spec(), {std::string("dust.method=") + m, "dust.grain_size=0.016"}, ex);
    ratios.push_back(problems::dustysettle_ratio(*run.solver, run.scene));
    std::printf("dustysettle %s: (v_d - v_g)/(-Omega^2 z t_s) = %.4f\n", m, ratios.back());
    EXPECT_NEAR(ratios.back(), 1.0, 0.03) << m;
  }
  for (double r : ratios) EXPECT_NEAR(r, ratios[0], 0.02);
  auto heavy = app::run_in_memory(problems::dustysettle_spec(), {"dust.method=heavy", "dust.grain_size=0.016"}, ex);
  EXPECT_EQ(problems::dustysettle_ratio(*heavy.solver, heavy.scene), 0.0);
  // snapshots carry the stopping time and the Stokes number St = t_s Omega (Omega = 1 here)
  const io::Snapshot snap = app::make_snapshot(*heavy.solver, "");
  const auto* st = snap.find_real("St");
  const auto* ts = snap.find_real("tstop");
  ASSERT_TRUE(st && ts);
  for (std::size_t i = 0; i < snap.npart(); ++i) EXPECT_DOUBLE_EQ(st->data[i], ts->data[i]);
}

// The total energy of a scene with an adiabatic gas, E = etot (the kinetic energy of both phases,
// the gas's (1 - eps) u), at t = 0 and at run.tmax, and the kinetic energy lost between them.
struct EnergyChange {
  double e0 = 0, de = 0, dekin = 0;
  long long steps = 0;
};
// The initial state is the same run stopped at t = 0 (the set-up and initialise() are deterministic).
EnergyChange energy_change(const app::AppSpec& spec, std::vector<std::string> overrides, const ExecutionSpace& ex) {
  const auto run = app::run_in_memory(spec, overrides, ex);
  overrides.push_back("run.tmax=0");
  const Diagnostics d0 = app::run_in_memory(spec, overrides, ex).solver->diagnostics(), d1 = run.solver->diagnostics();
  return {d0.etot, d1.etot - d0.etot, d1.ekin - d0.ekin, run.solver->nsteps()};
}

// Energy conservation of every dust method with an adiabatic gas (PHYSICS.md sections 2-4): a 3D
// periodic box of 8^3 gas particles, dust-to-gas 1 (eps = 0.5), random velocities of amplitude 0.5
// (c_s = 1.05), constant t_s = 0.02, to t = 0.2, in which the drag and the artificial viscosity
// turn 3/4 of the kinetic energy into heat. The total energy must then change only by the time
// integration's error: |dE| / |dE_kin| at Courant factors 0.3 and 0.075 (with two-fluid dust
// c_drag = 3 c_cour, since t_s sets its step), falling at least 2.5 times. Measured, 0.3 -> 0.075:
// heavy 2.4e-3 -> 2.1e-4, terminal velocity 8.8e-4 -> 2.9e-5, full one fluid 4.0e-3 -> 2.3e-4,
// two-fluid 3.0e-3 -> 4.2e-4 (1.3e-2 -> 3.6e-3 while the explicit drag heated from v* alone;
// see ExplicitDragHeatsByTheKineticEnergyItRemoves). Before the one fluid's viscous heating was
// divided by the gas fraction (u is the gas's alone) and, in the full one fluid, taken on the
// gas's velocity (and the full one fluid's Delta v and u advection sums given the grad-h factor
// Omega_a), a fraction of it near eps was lost at every dt (measured in the same box at 12^3 to t = 0.3:
// 0.48 for heavy and terminal velocity, 0.36 for the full one fluid, at c_cour 0.3 to 0.075).
TEST_P(DustTest, AdiabaticBoxConservesEnergy) {
  for (const char* method : {"heavy", "tva", "one_fluid", "two_fluid"}) {
    double rel[2] = {0, 0};
    int k = 0;
    for (double c : {0.3, 0.075}) {
      const std::string cs = std::to_string(c);
      const EnergyChange e = energy_change(problems::box_spec(),
                                           {"setup.nx=8", "setup.vrandom=0.5", "setup.dust_to_gas=1",
                                            std::string("dust.method=") + method, "dust.ts=0.02", "run.tmax=0.2",
                                            "timestep.c_cour=" + cs, "timestep.c_force=" + cs,
                                            "dust.c_drag=" + std::to_string(3 * c)},
                                           ex);
      rel[k++] = std::fabs(e.de / e.dekin);
      std::printf("adiabatic dusty box %s, c_cour %.3f: %lld steps, dE/E0 %.3e, dE_kin/E0 %.3f, |dE/dE_kin| %.3e\n",
                  method, c, e.steps, e.de / e.e0, e.dekin / e.e0, rel[k - 1]);
      EXPECT_LT(e.dekin, -0.1 * e.e0) << method;  // the test has dissipation to account for
    }
    EXPECT_LT(rel[0], 0.03) << method;
    EXPECT_LT(rel[1], 6e-3) << method;
    EXPECT_GT(rel[0], 2.5 * rel[1]) << method << ": the error must fall with the step";
  }
}

// The implicit two-fluid drag heats the gas by exactly the kinetic energy it removes, at any
// dt / t_s. The adiabatic dusty box (1D, 32 particles per unit length and phase, v_d0 = 1, the gas
// cold, so that the drag alone sets the step) takes one step to t = 0.05, at K = 1, 100 and 1000
// (dt / t_s = 0.1, 10 and 100), in which the drag turns 9 % to all of the kinetic energy of the
// relative motion (half the total) into heat: |dE| below 1e-12 of that (measured 0 to 4.4e-16).
// Before the heating was taken from the velocities before and after the operator, each pair was
// heated as if it were alone and the gas gained up to 1.75 times the energy the drag removed
// (dE/dE_kin -0.74 at K = 100 and -0.75 at K = 1000, over the same box run to t = 0.05 from the
// app). Then the stirred box of AdiabaticBoxConservesEnergy at t_s = 2e-4 (dt / t_s about 100),
// where the viscosity and pressure are integrated explicitly: |dE/dE_kin| below 1e-2 (measured
// 4.7e-3).
TEST_P(DustTest, ImplicitDragHeatsByTheKineticEnergyItRemoves) {
  for (const char* K : {"1", "100", "1000"}) {
    const EnergyChange e = energy_change(problems::dustybox_spec(),
                                         {"hydro.eos=adiabatic", "dust.drag_integration=implicit", std::string("dust.K=") + K,
                                          "run.tmax=0.05"},
                                         ex);
    std::printf("implicit drag, dusty box K=%s: %lld steps, dE_kin/E0 %.3f, |dE/dE_kin| %.3e\n", K, e.steps,
                e.dekin / e.e0, std::fabs(e.de / e.dekin));
    EXPECT_LT(e.dekin, -0.04 * e.e0) << K;
    EXPECT_LT(std::fabs(e.de), test::by_precision(1e-12, 1e-5) * std::fabs(e.dekin)) << K;  // float: 5.4e-8
  }
  const EnergyChange e = energy_change(problems::box_spec(),
                                       {"setup.nx=8", "setup.vrandom=0.5", "setup.dust_to_gas=1", "dust.method=two_fluid",
                                        "dust.drag_integration=implicit", "dust.ts=2e-4", "run.tmax=0.2"},
                                       ex);
  std::printf("implicit drag, stirred box t_s = 2e-4: %lld steps, |dE/dE_kin| %.3e\n", e.steps, std::fabs(e.de / e.dekin));
  EXPECT_LT(std::fabs(e.de / e.dekin), 1e-2);
}

// The explicit two-fluid drag heats the gas by exactly the kinetic energy it removes, whatever
// dt / t_s within its limit: the heating is integrated over each kick with the force fixed and the
// velocities moving (TwoFluidDragFunctor's work pass). The adiabatic dusty box (cold gas, the
// drag sets the step at the default dust.c_drag = 0.9): 1D at K = 1, 100 and 1000 (2, 12 and 111
// steps to t = 0.05), 1D at c_drag 0.45, 2D (16^2 per phase) and 3D (8^3 per phase) at K = 100,
// and the velocity-dependent laws, the power law K |dv| and Epstein with Kwok from a cold gas (t_s
// from the force evaluation's velocities and sound speeds): |dE| below 1e-12 of the kinetic
// energy removed (measured 0 to 1.8e-14). Before, the heating came
// from the force evaluation's velocities alone, (v*_ab . r)^2, which is exact only as
// dt / t_s -> 0, as dust.drag_heating = rate still does: in the 1D box at K = 100 the error was
// 49 % of the energy the drag removed at c_drag 0.9 and 2.4 % at 0.45.
TEST_P(DustTest, ExplicitDragHeatsByTheKineticEnergyItRemoves) {
  const std::vector<std::vector<std::string>> cases = {
      {"dust.K=1"},
      {"dust.K=100"},
      {"dust.K=1000"},
      {"dust.K=100", "dust.c_drag=0.45"},
      {"dust.K=100", "setup.dim=2", "setup.nx=16"},
      {"dust.K=100", "setup.dim=3", "setup.nx=8"},
      {"dust.K=100", "dust.drag=power_law"},
      {"dust.drag=epstein", "dust.grain_size=0.01"},  // Kwok's, from a cold gas
  };
  for (const auto& c : cases) {
    std::vector<std::string> o = {"hydro.eos=adiabatic", "run.tmax=0.05"};
    o.insert(o.end(), c.begin(), c.end());
    std::string name;
    for (const auto& k : c) name += k + " ";
    const EnergyChange e = energy_change(problems::dustybox_spec(), o, ex);
    std::printf("explicit drag, dusty box %s: %lld steps, dE_kin/E0 %.3f, |dE/dE_kin| %.3e\n", name.c_str(), e.steps,
                e.dekin / e.e0, std::fabs(e.de / e.dekin));
    EXPECT_LT(e.dekin, -0.04 * e.e0) << name;
    EXPECT_LT(std::fabs(e.de), test::by_precision(1e-12, 1e-5) * std::fabs(e.dekin)) << name;  // float: 8.3e-7
  }
  // dust.drag_heating = rate keeps the cheaper heating at v*: the 1D box at K = 100 as above
  // (measured 0.49 of the energy removed at c_drag 0.9, 2.4e-2 at 0.45, 9.8e-3 at 0.225).
  double prev = 1;
  for (const char* c : {"0.9", "0.45", "0.225"}) {
    const EnergyChange e = energy_change(
        problems::dustybox_spec(),
        {"hydro.eos=adiabatic", "run.tmax=0.05", "dust.K=100", "dust.drag_heating=rate", std::string("dust.c_drag=") + c}, ex);
    const double rel = std::fabs(e.de / e.dekin);
    std::printf("explicit drag, heating rate at v*, dusty box K=100 c_drag %s: |dE/dE_kin| %.3e\n", c, rel);
    EXPECT_GT(rel, 5e-3) << c;  // the error the exact heating removes
    EXPECT_LT(rel, prev) << c;  // and it falls with dt / t_s
    prev = rel;
  }
}

MOTE_INSTANTIATE_EVERY_SPACE(DustTest);

// The drifting dusty box at weak drag (K = 0.01, t_s = 50, Dv0 = cs) with the full one fluid at
// 256 particles: the box's instability (DustyBoxModeGrowsAsLinearTheory) grows from the
// numerical noise at the shortest resolved wavelengths, goes nonlinear and drives eps past 1.
// Seeded by the global h tolerance, 1e-6, that is at t = 7.6 (measured 7.583 serial, 7.605 with
// OpenMP; the time step collapsed to 0 there before the check; at mote-dustybox's own 1e-10 it
// is t = 14.1). The run stops there with the check's message. Float's noise is larger and the
// gas empties sooner (measured t = 4.98).
TEST(DustyBoxInstability, OneFluidStopsWhereTheClumpsEmptyTheGas) {
  const auto spec = problems::dustybox_spec();
  const auto sc = config::Scene::load(app::make_schema(spec), "",
                                      {"dust.method=one_fluid", "setup.nx=256", "dust.K=0.01", "run.tmax=10", "hydro.tol_h=1e-6"});
  auto s = make_solver(spec.configure(sc), ExecutionSpace::serial());
  spec.setup(*s, sc);
  s->initialise();
  try {
    while (s->time() < 10) s->step(10 - s->time());
    FAIL() << "no NonFiniteError by t = 10";
  } catch (const NonFiniteError& e) {
    const std::string m = e.what();
    std::printf("one fluid, t = %.4f: %s\n", s->time(), m.c_str());
    EXPECT_NE(m.find("outside [0, 1]"), std::string::npos) << m;
    EXPECT_GT(s->time(), test::by_precision(6.5, 3.5));
    EXPECT_LT(s->time(), 9.5);
  }
}

// What seeds the two-fluid lattice's clumping in double (DustyBoxTwoFluid, K = 0.01, 32 particles):
// mostly the smoothing-length iteration's tolerance, density noise of order hydro.tol_h. At the
// global default, 1e-6, the box is 3.0e-2 of Delta v0 off the closed form at 2 t_s; at 1e-8 it is
// 1.2e-3 there (measured 1.18e-3), its error at t_s (the lattice's drag sum), and at 1e-10,
// mote-dustybox's own default, 0.96e-3.
TEST(DustyBoxInstability, SeededByTheSmoothingLengthTolerance) {
  MOTE_DOUBLE_PRECISION_ONLY("float's round-off, 6e-8, is above the tolerance this test sets");
  auto error_at_two_ts = [](const std::vector<std::string>& tol) {
    std::vector<std::string> o = {"dust.K=0.01", "run.tmax=100"};
    o.insert(o.end(), tol.begin(), tol.end());
    auto run = app::run_in_memory(problems::dustybox_spec(), o, ExecutionSpace::serial());
    const double e = std::fabs(problems::dustybox_delta_v(*run.solver) -
                               exact::dustybox_delta_v(problems::dustybox_exact(run.scene), run.solver->time()));
    std::printf("dusty box K = 0.01, hydro.tol_h = %g: |dv - exact| / dv0 at 2 t_s %.3e\n",
                run.scene.get_real("hydro.tol_h"), e);
    return e;
  };
  EXPECT_GT(error_at_two_ts({"hydro.tol_h=1e-6"}), 1e-2);
  EXPECT_LT(error_at_two_ts({"hydro.tol_h=1e-8"}), 2e-3);
  EXPECT_LT(error_at_two_ts({}), 1.5e-3);  // the app's default
}

// The full one fluid's stream-crossing estimate on a seeded box (host_solver.hpp, above
// refuse_one_fluid_stream_crossing): the seed's gas pressure is uniform, and what drives Delta v
// is the SPH pressure gradient's error over the seeded mixture density, second order
// (max |d Delta v/dt| measured 1.50e-2, 4.97e-3, 1.33e-3, 3.39e-4 at 64 to 512 particles, mode 8,
// amplitude 1e-3: orders 1.595, 1.90, 1.97, the first pair at k h = 0.94 short of asymptotic).
// The estimate holds that force for min(t_s, t_run) and refuses the run over 10 % of the dust
// mass folding: measured 50 %, 37.5 %, 15.6 % to 256 particles (max -div xi 11.3, 4.2, 1.16),
// and it passes at 512 (none, max 0.308: the fold falls with the force).
TEST(DustyBoxInstability, OneFluidRefusesShortSeedsOnTheirDiscretisationForce) {
  MOTE_DOUBLE_PRECISION_ONLY("float's round-off force (6e-8 of the pressure) is not second order");
  auto seeded = [](int nx, std::vector<std::string> more) {
    std::vector<std::string> o = {"dust.method=one_fluid", "dust.K=0.01", "setup.mode=8", "setup.amplitude=1e-3",
                                  "setup.nx=" + std::to_string(nx), "run.tmax=10"};
    o.insert(o.end(), more.begin(), more.end());
    return app::run_in_memory(problems::dustybox_spec(), o, ExecutionSpace::serial());
  };
  double force[4], fold[4], frac[4];
  for (int i = 0; i < 4; ++i) {
    const int nx = 64 << i;
    auto run = seeded(nx, {"run.nmax=0"});  // no step, so t_run = 0 and no refusal: queried below
    const ParticleSet& ps = std::as_const(*run.solver).particles();
    const Real* F = ps.data(run.solver->fields().ddeltav, 0);
    force[i] = 0;
    for (std::size_t a = 0; a < ps.size(); ++a) force[i] = std::max(force[i], std::fabs(double(F[a])));
    const StreamCrossing c = run.solver->stream_crossing(10.0);
    fold[i] = c.max_fold;
    frac[i] = c.mass_fraction;
    std::printf("seeded box, one fluid, mode 8 at 1e-3, %d particles: max |d Delta v/dt| %.3e, t_run = 10 folds %.3g "
                "of the dust mass (max -div xi %.3g)\n",
                nx, force[i], frac[i], fold[i]);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(std::log2(force[i] / force[i + 1]), i == 0 ? 1.5 : 1.8) << "nx = " << (64 << i);
    EXPECT_LT(fold[i + 1], fold[i]);
  }
  EXPECT_GE(frac[1], 0.1);  // refused at 128
  EXPECT_LT(frac[3], 0.1);  // not at 512
  EXPECT_THROW(seeded(128, {}), DustValidityError);
}

// The seeded mode's keys: its linear theory is isothermal, and the mode must be resolved.
TEST(DustyBoxInstability, SeededModeKeysAreChecked) {
  const auto spec = problems::dustybox_spec();
  auto message = [&](const std::vector<std::string>& o) -> std::string {
    try {
      spec.configure(config::Scene::load(app::make_schema(spec), "", o));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"setup.mode=2", "hydro.eos=adiabatic"}).find("key 'setup.mode' needs hydro.eos = isothermal"),
            std::string::npos);
  EXPECT_NE(message({"setup.mode=16", "setup.nx=32"}).find("key 'setup.mode' must be below setup.nx / 2 (16)"),
            std::string::npos);
  EXPECT_EQ(message({"setup.mode=15", "setup.nx=32"}), "");
  EXPECT_EQ(message({"hydro.eos=adiabatic"}), "");  // no mode: any gas
}

// Drag laws (PHYSICS.md section 5): the linear limits, Epstein = Stokes at s = 9 lambda/4, the
// Kwok factor, and C_D continuous across the Reynolds-number branches.
TEST(DragLaws, StoppingTimes) {
  DustParams p;  // float bounds: t_s in float, measured within 1.7e-8 of ~0.2
  const Real rho = 2, eps = 0.25, cs = 0.5;
  p.drag = DragLaw::ConstantK;
  p.K = 3;
  EXPECT_NEAR(dust::stopping_time(p, rho, eps, cs), 0.25 * 0.75 * 2 / 3.0, test::by_precision(1e-15, 1e-6));
  p.drag = DragLaw::Epstein;
  p.grain_density = 3;
  p.grain_size = 0.1;
  p.kwok = false;
  const Real vth = std::sqrt(8 / 3.14159265358979323846) * cs;
  EXPECT_NEAR(dust::stopping_time(p, rho, eps, cs), 3 * 0.1 / (rho * vth), test::by_precision(1e-14, 1e-6));
  p.kwok = true;
  EXPECT_NEAR(dust::stopping_time(p, rho, eps, cs, 2 * cs),
              3 * 0.1 / (rho * vth) / std::sqrt(1 + 9 * 3.14159265358979323846 * 4 / 128), test::by_precision(1e-14, 1e-6));
  // in a cold gas the Kwok law's limit, 4 rho_grain s / (3 rho |dv|), not 0/0
  EXPECT_NEAR(dust::stopping_time(p, rho, eps, 0, 2), 4 * 3 * 0.1 / (3 * rho * 2), test::by_precision(1e-15, 1e-6));
  // Stokes in the linear regime equals Epstein at s = 9 lambda / 4
  DustParams st = p;
  st.drag = DragLaw::Stokes;
  st.mean_free_path = 4 * p.grain_size / 9;
  p.kwok = false;
  EXPECT_NEAR(dust::stopping_time(st, rho, eps, cs, 0), dust::stopping_time(p, rho, eps, cs), test::by_precision(1e-13, 1e-6));
  // C_D branches meet: t_s continuous at Re = 1 and Re = 800
  const Real nu = 0.5 * st.mean_free_path * vth;
  for (double re : {1.0, 800.0}) {
    const Real dv = re * nu / (2 * st.grain_size);
    const Real below = dust::stopping_time(st, rho, eps, cs, dv * (1 - 1e-9));
    const Real above = dust::stopping_time(st, rho, eps, cs, dv * (1 + 1e-9));
    EXPECT_NEAR(below, above, 1e-6 * below) << "Re = " << re;
  }
  p.drag = DragLaw::PowerLaw;
  p.K = 2;
  p.power = 1.5;
  EXPECT_NEAR(dust::stopping_time(p, rho, eps, cs, 4.0), 0.25 * 0.75 * 2 / (2 * 8.0), test::by_precision(1e-14, 1e-6));
}

}  // namespace
}  // namespace mote
