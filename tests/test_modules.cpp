// Tests of the optional hydro modules on every execution space: external forces (uniform gravity,
// point mass), the isothermal and locally isothermal equations of state, the viscosity switches
// (Morris & Monaghan; Cullen & Dehnen), and the 3D Sod tube and 2D/3D sound waves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "mote/physics/external.hpp"
#include "mote/physics/hydro/eos.hpp"
#include "mote/problems/problems.hpp"

namespace mote {
namespace {

using test::EverySpace;

class ModulesTest : public EverySpace {};

// "Model only what a scene requires": a scene without dust allocates no dust field, and each dust
// method only its own (the box of mote-bench, 8^3 particles, isothermal).
TEST(Modules, ScenesAllocateOnlyTheirFields) {
  const ExecutionSpace ex = ExecutionSpace::serial();
  const char* dust_fields[] = {"dustfrac", "tstop", "dustevol", "ddustevol", "dustpred", "deltavxyz", "ddeltav",
                               "deltavpred", "dragrate"};
  auto bytes_and_fields = [&](const std::vector<std::string>& extra, std::vector<std::string>* present) {
    std::vector<std::string> ov = {"setup.nx=8", "hydro.eos=isothermal", "run.nmax=0"};
    ov.insert(ov.end(), extra.begin(), extra.end());
    auto run = app::run_in_memory(problems::box_spec(), ov, ex);
    const ParticleSet& ps = run.solver->particles();
    for (const char* name : dust_fields)
      if (ps.find(name).valid()) present->push_back(name);
    return double(ps.bytes()) / double(ps.size());
  };
  std::vector<std::string> none, tva, full, two, twoi;
  const double b_none = bytes_and_fields({}, &none);
  const double b_tva = bytes_and_fields({"dust.method=tva", "setup.dust_to_gas=1", "dust.ts=0.001"}, &tva);
  const double b_full = bytes_and_fields({"dust.method=one_fluid", "setup.dust_to_gas=1", "dust.ts=0.01"}, &full);
  const double b_two = bytes_and_fields({"dust.method=two_fluid", "setup.dust_to_gas=1", "dust.ts=0.01"}, &two);
  bytes_and_fields({"dust.method=two_fluid", "dust.drag_integration=implicit", "setup.dust_to_gas=1", "dust.ts=0.01"},
                   &twoi);
  std::printf("bytes per particle in fields: none %.0f, tva %.0f, one_fluid %.0f, two_fluid %.0f\n", b_none, b_tva,
              b_full, b_two);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(tva, (std::vector<std::string>{"dustfrac", "tstop", "dustevol", "ddustevol", "dustpred"}));
  EXPECT_EQ(full.size(), 8u);
  EXPECT_EQ(two, (std::vector<std::string>{"tstop"}));
  EXPECT_EQ(twoi, (std::vector<std::string>{"tstop", "dragrate"}));
  EXPECT_LT(b_none, b_tva);
  EXPECT_LT(b_tva, b_full);
  EXPECT_LT(b_two, b_tva);
}

// On a uniform periodic lattice the pressure forces cancel, so every particle accelerates at g.
TEST_P(ModulesTest, UniformGravityOnLatticeGivesG) {
  auto spec = problems::box_spec();
  auto sc = config::Scene::load(app::make_schema(spec), "",
                                {"setup.nx=10", "setup.vrandom=0", "external.gravity=0.1,-0.2,-1.0"});
  auto s = make_solver(spec.configure(sc), ex);
  spec.setup(*s, sc);
  s->initialise();
  const ParticleSet& ps = s->particles();
  const double g[3] = {0.1, -0.2, -1.0};
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (int d = 0; d < 3; ++d)  // float: the pressure forces cancel to 3.9e-7
      ASSERT_NEAR(ps.data(s->fields().a, d)[i], g[d], test::by_precision(1e-12, 1e-5)) << "particle " << i;
  // potential energy -sum m g.x is part of etot
  const Diagnostics dg = s->diagnostics();
  EXPECT_NE(dg.epot, 0.0);
}

TEST(ExternalForces, PointMassIsKeplerian) {
  ExternalForces ext;
  ext.point_mass = true;
  ext.gm = 2.0;
  ext.centre[0] = 1.0;
  const Real x[3] = {1.0, 3.0, 4.0};  // r = 5 from the centre
  Real a[3] = {0, 0, 0};
  const Real phi = external_accel<3>(ext, x, a);
  EXPECT_NEAR(phi, -2.0 / 5.0, test::by_precision(1e-15, 1e-6));
  EXPECT_NEAR(a[0], 0.0, test::by_precision(1e-15, 1e-6));
  EXPECT_NEAR(a[1], -2.0 * 3.0 / 125.0, test::by_precision(1e-15, 1e-6));
  EXPECT_NEAR(a[2], -2.0 * 4.0 / 125.0, test::by_precision(1e-15, 1e-6));
  ext.softening = 1.0;
  Real b[3] = {0, 0, 0};
  EXPECT_NEAR(external_accel<3>(ext, x, b), -2.0 / std::sqrt(26.0), test::by_precision(1e-15, 1e-6));
}

TEST(Eos, IsothermalAndLocallyIsothermal) {  // float bounds: Real rounding, measured <= 7.2e-8
  const Real rho[2] = {2.0, 0.5};
  const Real x0[2] = {3.0, 0.0};
  const Real x1[2] = {4.0, 2.0};
  Real P[2], cs[2];
  EosFunctor iso{Eos::Isothermal, 1.0, 0.3, 0.25, 1.0, 3, rho, nullptr, x0, x1, P, cs};
  for (std::size_t i = 0; i < 2; ++i) iso(i);
  EXPECT_NEAR(cs[0], 0.3, test::by_precision(1e-15, 1e-7));  // Real(0.3)
  EXPECT_NEAR(P[1], 0.09 * 0.5, test::by_precision(1e-15, 1e-6));
  EosFunctor loc{Eos::LocallyIsothermal, 1.0, 0.3, 0.5, 1.0, 3, rho, nullptr, x0, x1, P, cs};
  for (std::size_t i = 0; i < 2; ++i) loc(i);
  EXPECT_NEAR(cs[0], 0.3 * std::pow(5.0, -0.5), test::by_precision(1e-14, 1e-6));  // cylindrical R = 5
  EXPECT_NEAR(cs[1], 0.3 * std::pow(2.0, -0.5), test::by_precision(1e-14, 1e-6));
  EXPECT_NEAR(P[0], cs[0] * cs[0] * 2.0, test::by_precision(1e-14, 1e-6));
  const Real u[1] = {1.5};
  EosFunctor ad{Eos::Adiabatic, 1.4, 1.0, 0.0, 1.0, 3, rho, u, x0, x1, P, cs};
  ad(0);
  EXPECT_NEAR(P[0], 0.4 * 2.0 * 1.5, test::by_precision(1e-15, 1e-6));
  EXPECT_NEAR(cs[0], std::sqrt(1.4 * P[0] / 2.0), test::by_precision(1e-15, 1e-6));
}

// Isothermal sound wave (c_s = 1): converges like the adiabatic one.
TEST_P(ModulesTest, IsothermalSoundWave) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  std::vector<double> err;
  for (int nx : {32, 128}) {
    auto run = app::run_in_memory(problems::soundwave_spec(),
                                  {"setup.nx=" + std::to_string(nx), "hydro.eos=isothermal", "hydro.cs=1"}, ex);
    err.push_back(problems::soundwave_errors(*run.solver, run.scene).l2_v);
  }
  std::printf("isothermal sound wave: L2(v) %.3e -> %.3e\n", err[0], err[1]);
  EXPECT_GE(std::log(err[0] / err[1]) / std::log(4.0), 1.8);
}

// The wave in 2D and 3D slabs on cubic lattices at 32 per wavelength (1D gives 0.047 there;
// measured 2D 0.114, 3D 0.068).
TEST_P(ModulesTest, SoundWaveIn2DAnd3D) {
  MOTE_DOUBLE_PRECISION_ONLY(test::unresolved_wave);
  for (int dim : {2, 3}) {
    auto run = app::run_in_memory(problems::soundwave_spec(),
                                  {"setup.dim=" + std::to_string(dim), "setup.nx=32"}, ex);
    const double e = problems::soundwave_errors(*run.solver, run.scene).l2_v;
    std::printf("sound wave %dD, 32 per wavelength: L2(v) %.3e\n", dim, e);
    EXPECT_LT(e, dim == 2 ? 0.15 : 0.09);
  }
}

// 3D Sod tube (cubic lattices of 20 and 10 particles per unit length, 12960 particles) to
// t = 0.2: L1 errors bounded 30 % above the measured values.
TEST_P(ModulesTest, Sod3D) {
  auto run = app::run_in_memory(problems::sod_spec(), {"setup.dim=3", "setup.nx=20"}, ex);
  const problems::Norms e = problems::sod_errors(*run.solver, run.scene);
  std::printf("sod 3D nx=20: L1 rho %.4f v %.4f P %.4f (%zu particles)\n", e.l1_rho, e.l1_v, e.l1_P,
              run.solver->particles().size());
  EXPECT_LT(e.l1_rho, 0.042);  // measured 0.032
  EXPECT_LT(e.l1_v, 0.122);    // measured 0.094
  EXPECT_LT(e.l1_P, 0.065);    // measured 0.050
}

// Viscosity switches on Sod: the shock is still captured (errors within 30 % of the alpha = 1
// bounds of test_problems), and alpha peaks near alpha_max at the shock and stays >= alpha_min.
TEST_P(ModulesTest, ViscositySwitchesCaptureSod) {
  for (const char* sw : {"morris_monaghan", "cullen_dehnen"}) {
    auto run = app::run_in_memory(problems::sod_spec(), {"setup.nx=400", std::string("visc.switch=") + sw}, ex);
    const problems::Norms e = problems::sod_errors(*run.solver, run.scene);
    const Diagnostics d = run.solver->diagnostics();
    std::printf("sod with %s: L1 rho %.4f v %.4f P %.4f, alpha max %.3f\n", sw, e.l1_rho, e.l1_v, e.l1_P, d.alphamax);
    EXPECT_LT(e.l1_rho, 0.013);
    EXPECT_LT(e.l1_v, 0.036);
    EXPECT_LT(e.l1_P, 0.013);
    EXPECT_GT(d.alphamax, 0.3);
    EXPECT_LE(d.alphamax, 1.0 + 1e-12);
  }
}

// Without compression the switches decay alpha to alpha_min (sound wave of tiny amplitude).
TEST_P(ModulesTest, ViscositySwitchesDecayInSmoothFlow) {
  for (const char* sw : {"morris_monaghan", "cullen_dehnen"}) {
    auto run = app::run_in_memory(problems::soundwave_spec(),
                                  {"setup.nx=32", "run.tmax=3", "visc.alpha=1", "visc.alpha_min=0.05", std::string("visc.switch=") + sw}, ex);
    const Diagnostics d = run.solver->diagnostics();
    std::printf("sound wave with %s: alpha max after three periods %.4f\n", sw, d.alphamax);
    EXPECT_LT(d.alphamax, 0.06);
  }
}

MOTE_INSTANTIATE_EVERY_SPACE(ModulesTest);

}  // namespace
}  // namespace mote
