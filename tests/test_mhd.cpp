// SPMHD (physics/include/mote/physics/mhd/force.hpp), on every execution space:
// - discrete identities: a uniform field in uniform motion on a lattice has dB/dt = 0, div B = 0
//   and no magnetic force; without the tensile correction the total momentum is conserved to
//   round-off;
// - the circularly polarised Alfven wave at 30 degrees in 2D (Toth 2000) after one period: L2 error
//   of the transverse field converging at order >= 1.8;
// - the Orszag-Tang vortex (2D) to t = 0.5: mean h|div B|/|B| below 1e-2, total energy
//   (kinetic + thermal + magnetic) conserved to 1e-3;
// - the divergence blob: with cleaning the divergence energy decays, most at sigma ~ 0.2-0.3;
//   without cleaning (and without resistivity) it stays;
// - bit-identical results on every space.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>

#include "harness.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

class MhdTest : public test::EverySpace {};

double max_abs(const ParticleSet& ps, FieldRef f, int c) {
  double m = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) m = std::max(m, std::fabs(double(ps.data(f, c)[i])));
  return m;
}

// Uniform B = (0.3, -0.2, 0.5) moving at v = (0.4, 0.1) through a uniform periodic lattice: every
// MHD rate is zero to round-off (the induction, stress and cleaning sums of a uniform state
// cancel pair by pair on a lattice).
TEST_P(MhdTest, UniformFieldHasNoRates) {
  auto run = app::run_in_memory(problems::orszagtang_spec(), {"setup.nx=16", "run.nmax=0"}, ex);
  Solver& s = *run.solver;
  ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.data(f.B, 0)[i] = Real(0.3);
    ps.data(f.B, 1)[i] = Real(-0.2);
    ps.data(f.B, 2)[i] = Real(0.5);
    ps.data(f.v, 0)[i] = Real(0.4);
    ps.data(f.v, 1)[i] = Real(0.1);
    ps.data(f.vout, 0)[i] = Real(0.2);
  }
  s.initialise();
  for (int c = 0; c < 3; ++c) EXPECT_LT(max_abs(ps, f.dB, c), 1e-12) << "dB/dt component " << c;
  EXPECT_LT(max_abs(ps, f.divB, 0), 1e-12);
  // float: the magnetic stresses cancel to ~u B^2 / h, measured 4.4e-6
  for (int c = 0; c < 2; ++c)
    EXPECT_LT(max_abs(ps, f.a, c), test::by_precision(1e-12, 5e-5)) << "acceleration component " << c;
  EXPECT_LT(max_abs(ps, f.aout, 0), 1e-12);
  EXPECT_LT(max_abs(ps, f.dpsi, 0), 1e-12);
}

// Without the (non-conservative) tensile correction the magnetic force is antisymmetric pair by
// pair: total momentum, in-plane and out of plane, is conserved to round-off through the
// Orszag-Tang vortex's first 20 steps.
TEST_P(MhdTest, MomentumConservedWithoutTensileCorrection) {
  auto run = app::run_in_memory(problems::orszagtang_spec(),
                                {"setup.nx=24", "run.nmax=20", "mhd.tensile_correction=false"}, ex);
  const Diagnostics d = run.solver->diagnostics();
  EXPECT_EQ(run.solver->nsteps(), 20);
  const double tol = test::by_precision(1e-14, 1e-6);  // float: measured 5.8e-9
  EXPECT_LT(std::fabs(d.mom[0]), tol * d.mom_scale);
  EXPECT_LT(std::fabs(d.mom[1]), tol * d.mom_scale);
}

TEST_P(MhdTest, AlfvenWaveConvergesAtSecondOrder) {
  std::vector<double> err;
  const std::vector<int> nx = {16, 32, 64};
  for (int n : nx) {
    auto run = app::run_in_memory(problems::alfvenwave_spec(), {"setup.nx=" + std::to_string(n)}, ex);
    ASSERT_NEAR(run.solver->time(), 1.0, 1e-12);
    err.push_back(problems::alfvenwave_error(*run.solver, run.scene));
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order = std::log(err[k - 1] / err[k]) / std::log(double(nx[k]) / nx[k - 1]);
    std::printf("alfven wave: nx %d -> %d: L2 %.4g -> %.4g, order %.2f\n", nx[k - 1], nx[k], err[k - 1], err[k], order);
    EXPECT_GE(order, 1.8);
  }
  EXPECT_LT(err.back(), 0.02);
}

TEST_P(MhdTest, OrszagTangKeepsDivergenceAndEnergy) {
  auto start = app::run_in_memory(problems::orszagtang_spec(), {"setup.nx=64", "run.tmax=0"}, ex);
  const Diagnostics d0 = start.solver->diagnostics();
  auto run = app::run_in_memory(problems::orszagtang_spec(), {"setup.nx=64"}, ex);
  ASSERT_NEAR(run.solver->time(), 0.5, 1e-12);
  EXPECT_NO_THROW(run.solver->check_finite());
  const Diagnostics d = run.solver->diagnostics();
  std::printf("orszag-tang 64^2, t = 0.5: h|div B|/|B| mean %.3g max %.3g; energy %.8g -> %.8g (%.2e); magnetic %.4g -> %.4g\n",
              d.divb_mean, d.divb_max, d0.etot, d.etot, (d.etot - d0.etot) / d0.etot, d0.emag, d.emag);
  EXPECT_LT(d.divb_mean, 1e-2);
  EXPECT_NEAR(d.etot, d0.etot, 1e-3 * d0.etot);
  // the vortex does transfer energy: kinetic to magnetic and heat
  EXPECT_GT(std::fabs(d.ekin - d0.ekin), 0.1 * d0.ekin);
}

TEST_P(MhdTest, CleaningDampsTheDivergenceBlob) {
  auto energy = [&](const std::string& a, const std::string& b) {
    const std::vector<std::string> ov = {"setup.nx=32", a, b};
    auto run = app::run_in_memory(problems::divblob_spec(), ov, ex);
    return problems::divb_energy(*run.solver);
  };
  const double e0 = energy("run.tmax=0", "run.nmax=0");
  const double none = energy("mhd.cleaning=false", "mhd.resistivity=none");
  std::vector<double> sig = {0.0, 0.1, 0.2, 0.3, 0.8, 1.6}, e;
  for (double sg : sig) e.push_back(energy("mhd.sigma=" + std::to_string(sg), "mhd.cleaning=true"));
  std::printf("div blob 64^2 (nx 32 per unit), t = 0.1: div B energy %.3g at t = 0; without cleaning %.3g;", e0, none);
  for (std::size_t k = 0; k < sig.size(); ++k) std::printf(" sigma %.1f: %.3g", sig[k], e[k]);
  std::printf("\n");
  // without cleaning the divergence is only advected
  EXPECT_NEAR(none, e0, 0.02 * e0);
  // cleaning removes it, most at sigma 0.2-0.3 (TP2012: 0.2-0.3 in 2D)
  const std::size_t best = std::min_element(e.begin(), e.end()) - e.begin();
  EXPECT_TRUE(sig[best] == 0.2 || sig[best] == 0.3) << "optimal sigma " << sig[best];
  EXPECT_LT(e[best], 0.2 * e0);
  EXPECT_LT(e[0], 0.9 * e0);  // the hyperbolic part alone already spreads it
}

// Brio-Wu (1.5D, gamma = 2, t = 0.1): L1 distances over |x| <= 0.5 from Mote's own reference at
// 8x the resolution fall at about first order (shocks), and the plateaus match the tabulated
// standard solution (within 7 % at nx = 400, within 3.5 % in the reference run).
TEST_P(MhdTest, BrioWuAgainstReferenceAndPlateaus) {
  static const problems::BrioWuProfile ref = [] {
    auto r = app::run_in_memory(problems::briowu_spec(), {"setup.nx=1600"}, ExecutionSpace::serial());
    return problems::briowu_profile(*r.solver);
  }();
  for (const auto& q : problems::briowu_plateaus(ref)) {
    SCOPED_TRACE("reference " + q.name);
    EXPECT_NEAR(q.measured, q.expected, 0.035 * std::fabs(q.expected));
  }
  std::vector<std::vector<double>> l1;
  for (int nx : {200, 400}) {
    auto run = app::run_in_memory(problems::briowu_spec(), {"setup.nx=" + std::to_string(nx)}, ex);
    ASSERT_NEAR(run.solver->time(), 0.1, 1e-12);
    const auto p = problems::briowu_profile(*run.solver);
    l1.push_back(problems::briowu_l1(p, ref));
    std::printf("brio-wu nx %d: L1 rho %.3g P %.3g vx %.3g vy %.3g By %.3g\n", nx, l1.back()[0], l1.back()[1],
                l1.back()[2], l1.back()[3], l1.back()[4]);
    if (nx == 400)
      for (const auto& q : problems::briowu_plateaus(p)) {
        SCOPED_TRACE(q.name);
        EXPECT_NEAR(q.measured, q.expected, 0.07 * std::fabs(q.expected));
      }
  }
  for (int q = 0; q < 5; ++q) EXPECT_GT(l1[0][q] / l1[1][q], 1.6) << "quantity " << q;
  EXPECT_LT(l1[1][0], 0.012);
}

// Non-ideal MHD on the 1.5D field B_y = A sin(2 pi x) (mote-mhdwave), ideal dissipation off.
struct WaveRun {
  double amplitude, exact;
  long long nderivs, substeps;
};
WaveRun wave(const std::vector<std::string>& more, const ExecutionSpace& ex) {
  std::vector<std::string> ov = {"mhd.resistivity=none"};
  ov.insert(ov.end(), more.begin(), more.end());
  auto r = app::run_in_memory(problems::mhdwave_spec(), ov, ex);
  return {problems::mhdwave_amplitude(*r.solver), problems::mhdwave_exact(r.scene, r.solver->mhd(), r.solver->time()),
          r.solver->nderivs(), r.solver->sts_substeps()};
}

// Ohmic diffusion of the profile (B_x = 0): A exp(-eta k^2 t), the rate within 1 %.
TEST_P(MhdTest, OhmicDecayOfAFieldProfile) {
  const WaveRun w = wave({"setup.Bx=0", "mhd.eta_ohm=0.02", "run.tmax=0.5"}, ex);
  const double k2t = 4 * M_PI * M_PI * 0.02 * 0.5;  // eta k^2 t
  const double rate_err = std::log(w.exact / w.amplitude) / k2t;
  std::printf("ohmic decay: amplitude %.6g, analytic %.6g, relative rate error %.2e\n", w.amplitude, w.exact, rate_err);
  EXPECT_LT(std::fabs(rate_err), 0.01);
}

// Ambipolar diffusion in the strong-coupling form (eta_A = B^2/(gamma_AD rho_i rho) = 0.02)
// damps the standing Alfven wave at g = eta_A k^2 / 2: the measured rate within 2 % of it.
TEST_P(MhdTest, AmbipolarDampsTheAlfvenWave) {
  const WaveRun w = wave({"mhd.gamma_ad=50", "mhd.rho_ion=1", "run.tmax=1"}, ex);
  const double g = 0.5 * 0.02 * 4 * M_PI * M_PI;
  const double rate_err = std::log(w.exact / w.amplitude) / (g * 1.0);
  std::printf("ambipolar wave: amplitude %.6g, analytic %.6g, relative damping-rate error %.2e\n", w.amplitude, w.exact, rate_err);
  EXPECT_LT(std::fabs(rate_err), 0.02);
}

// The Hall term splits the standing wave into the whistler and ion-cyclotron branches
// (w = -d +- sqrt(k^2 v_A^2 + d^2), d = eta_H k^2 / 2); at t = 0.6 the amplitude is within 2 % of A
// of that solution, far from the ideal cos(k v_A t).
TEST_P(MhdTest, HallSplitsTheAlfvenWave) {
  const WaveRun w = wave({"mhd.eta_hall=0.05", "run.tmax=0.6", "setup.nx=64"}, ex);
  const double A = 1e-3, ideal = A * std::cos(2 * M_PI * 0.6);
  std::printf("hall wave: amplitude %.6g, analytic %.6g, ideal %.6g\n", w.amplitude, w.exact, ideal);
  EXPECT_NEAR(w.amplitude, w.exact, 0.02 * A);
  EXPECT_GT(std::fabs(w.exact - ideal), 0.1 * A);
}

// Super-time-stepping the Ohmic term gives the explicit answer within 1 % at several times fewer
// evaluations (a full derivative evaluation or an STS substep each count one).
TEST_P(MhdTest, SuperTimeSteppingMatchesExplicitSteps) {
  const std::vector<std::string> ov = {"setup.Bx=0", "mhd.eta_ohm=0.2", "run.tmax=0.05"};
  const WaveRun e = wave(ov, ex);
  std::vector<std::string> o2 = ov;
  o2.push_back("mhd.sts=true");
  const WaveRun s = wave(o2, ex);
  const long long ne = e.nderivs + e.substeps, ns = s.nderivs + s.substeps;
  std::printf("STS: explicit %.6g in %lld evaluations, STS %.6g in %lld (%lld steps + %lld substeps), analytic %.6g\n",
              e.amplitude, ne, s.amplitude, ns, s.nderivs, s.substeps, e.exact);
  EXPECT_NEAR(s.amplitude, e.amplitude, 0.01 * std::fabs(e.amplitude));
  EXPECT_LT(3 * ns, ne);
}

// Dust with the field (a 2D slab so that B_y, v_y and the dust drag are in the plane): with
// dust-to-gas 1 and strong drag the Alfven wave travels at B_x / sqrt(rho_g + rho_d), so the
// standing wave's B_y at t = 0.5 is A cos(2 pi 0.5 / sqrt 2) = -0.606 A instead of the gas-only
// -A. The full one fluid and the heavy fluid (t_s = 1e-3) give that within 2 % of A; at t_s = 0.01
// two-fluid (dust particles) and the one fluid agree within 5 % of A.
TEST_P(MhdTest, DustyAlfvenWaveSlowsToTheMixtureSpeed) {
  auto amp = [&](const std::string& method, const std::string& ts) {
    const std::vector<std::string> ov = {"setup.dim=2", "setup.nx=64", "mhd.resistivity=none", "setup.dust_to_gas=1",
                                         "run.tmax=0.5", "dust.method=" + method, "dust.ts=" + ts};
    auto r = app::run_in_memory(problems::mhdwave_spec(), ov, ex);
    return problems::mhdwave_amplitude(*r.solver);
  };
  const double A = 1e-3, tight = A * std::cos(M_PI / std::sqrt(2.0));
  const double one = amp("one_fluid", "0.001"), heavy = amp("heavy", "0.001");
  const double one2 = amp("one_fluid", "0.01"), two2 = amp("two_fluid", "0.01");
  std::printf("dusty alfven wave: tight coupling %.4g; one_fluid %.4g, heavy %.4g (t_s 1e-3); one_fluid %.4g, two_fluid %.4g (t_s 0.01)\n",
              tight, one, heavy, one2, two2);
  EXPECT_NEAR(one, tight, 0.02 * A);
  EXPECT_NEAR(heavy, tight, 0.02 * A);
  EXPECT_NEAR(two2, one2, 0.05 * A);
  EXPECT_GT(std::fabs(two2 + A), 0.3 * A);  // far from the gas-only wave
}

// Ohmic and artificial-resistivity heating in a dusty adiabatic gas: the field profile (B_x = 0,
// B_y of amplitude 0.5, eta_O = 0.2, to t = 0.05) loses half its magnetic energy to heat, and its
// magnetic pressure drives the mixture. The total energy kinetic + thermal + magnetic must stay
// within 1e-4 of the magnetic energy lost. Measured: no dust 8.3e-8; dust-to-gas 1, heavy fluid
// 7.8e-8, full one fluid 4.6e-6 (the app, whose steps also stop at the output times: 8.4e-8,
// 7.7e-8, 3.8e-6). Before u, the gas's, took the heating over the gas fraction, heavy and full
// lost 0.50 of it; before the full one fluid's induction carried the field with the gas,
// (eps Delta v . grad) B, it lost 1.8e-3.
TEST_P(MhdTest, OhmicHeatingOfDustyGasConservesEnergy) {
  for (const char* method : {"none", "heavy", "one_fluid"}) {
    const std::vector<std::string> ov = {"hydro.eos=adiabatic", "mhd.eta_ohm=0.2", "setup.Bx=0",
                                         "setup.amplitude=0.5", "run.tmax=0.05", "setup.dust_to_gas=1",
                                         std::string("dust.method=") + method};
    auto at_zero = ov;
    at_zero.push_back("run.tmax=0");  // the initial state: the same set-up, stopped at t = 0
    const auto run = app::run_in_memory(problems::mhdwave_spec(), ov, ex);
    const auto& s = run.solver;
    const Diagnostics d0 = app::run_in_memory(problems::mhdwave_spec(), at_zero, ex).solver->diagnostics();
    const Diagnostics d1 = s->diagnostics();
    const double demag = d1.emag - d0.emag, de = d1.etot - d0.etot;
    std::printf("ohmic heating, dust %s: %lld steps, emag %.4e -> %.4e, etherm %+.4e, ekin %.3e, |dE/dE_mag| %.3e\n", method,
                s->nsteps(), d0.emag, d1.emag, d1.etherm - d0.etherm, d1.ekin, std::fabs(de / demag));
    EXPECT_LT(demag, -0.3 * d0.emag) << method;
    EXPECT_LT(std::fabs(de / demag), 1e-4) << method;
  }
}

// MHD rotor (2D, 50 per unit length): runs to t = 0.15 with the field wound up (magnetic energy
// up 5-20 %), mean h|div B|/|B| below 1e-2 and max below 0.2, total energy within 1 %.
TEST_P(MhdTest, RotorRunsStably) {
  auto start = app::run_in_memory(problems::rotor_spec(), {"setup.nx=50", "run.tmax=0"}, ex);
  const Diagnostics d0 = start.solver->diagnostics();
  auto run = app::run_in_memory(problems::rotor_spec(), {"setup.nx=50"}, ex);
  ASSERT_NEAR(run.solver->time(), 0.15, 1e-12);
  EXPECT_NO_THROW(run.solver->check_finite());
  const Diagnostics d = run.solver->diagnostics();
  std::printf("rotor: magnetic energy %.4g -> %.4g, h|div B|/|B| mean %.3g max %.3g, energy %.6g -> %.6g\n", d0.emag, d.emag,
              d.divb_mean, d.divb_max, d0.etot, d.etot);
  EXPECT_GT(d.emag, 1.05 * d0.emag);
  EXPECT_LT(d.emag, 1.2 * d0.emag);
  EXPECT_LT(d.divb_mean, 1e-2);
  EXPECT_LT(d.divb_max, 0.2);
  EXPECT_NEAR(d.etot, d0.etot, 0.01 * d0.etot);
}

// The shipped MHD scene files load with their apps' schemas and run (every item from a scene file).
TEST_P(MhdTest, ShippedSceneFilesRun) {
  const std::string dir = std::string(MOTE_SOURCE_DIR) + "/scenes/";
  {
    const auto spec = problems::mhdwave_spec();
    const config::Scene sc = config::Scene::load(app::make_schema(spec), dir + "ambipolar_wave.toml", {"run.tmax=0.5"});
    const SolverConfig c = spec.configure(sc);
    EXPECT_TRUE(c.mhd.enabled && c.mhd.sts);
    EXPECT_EQ(c.mhd.gamma_ad, Real(50));
    auto s = make_solver(c, ex);
    spec.setup(*s, sc);
    s->initialise();
    while (s->time() < 0.5 - 1e-12) s->step(0.5 - s->time());
    const double a = problems::mhdwave_amplitude(*s), e = problems::mhdwave_exact(sc, s->mhd(), s->time());
    EXPECT_NEAR(a, e, 0.005 * 1e-3);
    EXPECT_GT(s->sts_substeps(), 0);
  }
  {
    const auto spec = problems::orszagtang_spec();
    const config::Scene sc = config::Scene::load(app::make_schema(spec), dir + "orszagtang.toml", {"setup.nx=16"});
    const SolverConfig c = spec.configure(sc);
    EXPECT_TRUE(c.mhd.enabled && c.mhd.cleaning);
    EXPECT_EQ(c.mhd.resistivity, Resistivity::Switch);
  }
}

// The constrained cleaning (conjugate div B and grad psi): its hyperbolic part moves energy between
// the field and psi and conserves the sum E + E_psi (to 1 % of what it moved); the parabolic part
// (sigma > 0) only removes energy. Divergence blob, no resistivity.
TEST_P(MhdTest, CleaningConservesOrDissipatesEnergy) {
  auto run = [&](const std::string& sigma) {
    auto r = app::run_in_memory(problems::divblob_spec(), {"setup.nx=32", "mhd.resistivity=none", "mhd.sigma=" + sigma}, ex);
    return r.solver->diagnostics();
  };
  auto r0 = app::run_in_memory(problems::divblob_spec(), {"setup.nx=32", "run.tmax=0"}, ex);
  const Diagnostics d0 = r0.solver->diagnostics(), h = run("0"), p = run("0.3");
  const double moved = d0.emag - h.emag;
  const double drift = (h.etot + h.epsi) - (d0.etot + d0.epsi), lost = (p.etot + p.epsi) - (d0.etot + d0.epsi);
  std::printf("cleaning energy: sigma 0 moves %.3g from the field to psi, E + E_psi changes by %.2e; sigma 0.3 changes it by %.3g\n",
              moved, drift, lost);
  EXPECT_GT(moved, 0);
  EXPECT_NEAR(h.epsi, moved, 0.05 * moved);
  EXPECT_LT(std::fabs(drift), 0.01 * moved);
  EXPECT_LT(lost, -0.5 * moved);
}

// The 3D slab outruns any useful skin (neighbourhoods close in by 0.06-0.1 R h a step), so after
// its first check the list takes the fast skin (next_skin): the lists then hold the pairs within
// 1.01 R max(h_a, h_b) instead of 1.1 R max(h_a, h_b), about (1.01/1.1)^3 = 0.77 of the entries,
// and the fast skin still leaves room for h to grow within each step: no step needs a second
// build from its density iteration, so there is at most one build per step.
TEST_P(MhdTest, OrszagTangSlabTakesTheFastSkinAndBuildsOncePerStep) {
  const std::vector<std::string> ov = {"setup.nx=16", "setup.nz=8"};
  std::vector<std::string> first = ov, run = ov;
  first.push_back("run.nmax=0");
  run.push_back("run.nmax=12");
  auto start = app::run_in_memory(problems::orszagtang_spec(), first, ex);
  auto slab = app::run_in_memory(problems::orszagtang_spec(), run, ex);
  const double n = double(slab.solver->particles().size());
  const double entries0 = double(start.solver->neighbour_pairs()) / n;
  const double entries = double(slab.solver->neighbour_pairs()) / n;
  std::printf("orszag-tang slab 16x16x8, 12 steps: %lld list builds; %.1f list entries per particle at the "
              "configured skin, %.1f at the fast one (ratio %.3f)\n",
              slab.solver->nrebuilds(), entries0, entries, entries / entries0);
  ASSERT_EQ(slab.solver->nsteps(), 12);
  EXPECT_LE(slab.solver->nrebuilds(), slab.solver->nsteps() + 1);  // + the initial build
  EXPECT_NEAR(entries / entries0, std::pow(1.01 / 1.1, 3), 0.05);
}

// Every space gives the serial bits (Orszag-Tang, 10 steps, with resistivity switch and cleaning).
TEST_P(MhdTest, BitIdenticalToSerial) {
  const std::vector<std::string> ov = {"setup.nx=24", "run.nmax=10"};
  auto ref = app::run_in_memory(problems::orszagtang_spec(), ov, ExecutionSpace::serial());
  auto got = app::run_in_memory(problems::orszagtang_spec(), ov, ex);
  const ParticleSet &a = ref.solver->particles(), &b = got.solver->particles();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.id, b.id);
  const HydroFields& f = ref.solver->fields();
  for (FieldRef fr : {f.x, f.v, f.B, f.psi, f.u, f.alphaB, f.vout}) {
    const int nc = a.info(fr).ncomp;
    for (int c = 0; c < nc; ++c)
      for (std::size_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(a.data(fr, c)[i], b.data(fr, c)[i]) << a.info(fr).name << "[" << c << "] of particle " << i;
  }
}

MOTE_INSTANTIATE_EVERY_SPACE(MhdTest);

}  // namespace
}  // namespace mote
