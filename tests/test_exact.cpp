// Tests of mote::exact: Riemann solvers against Toro (2009) Table 4.3 and the jump conditions,
// conservation of the sampled Riemann fans, linear sound waves against the linearised Euler
// equations, the Sedov-Taylor solution (xi0, strong-shock values, energy and mass), error norms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "mote/exact/exact.hpp"

namespace {

using mote::exact::RiemannSolution;
using mote::exact::State;

constexpr double pi = 3.14159265358979323846;

// Relative closeness to a tabulated value quoted to ~6 significant digits.
void expect_rel(double value, double expected, double rel, const char* what) {
  EXPECT_NEAR(value, expected, rel * std::fabs(expected)) << what;
}

struct Integrals {
  double mass, momentum, energy;
};

// Midpoint-rule integrals of rho, rho v and E = rho v^2/2 + P/(gamma-1) of the sampled solution.
Integrals integrate(const RiemannSolution& s, double a, double b, double t, int n, double gamma) {
  Integrals in{0, 0, 0};
  const double dx = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    const State q = s.sample(a + (i + 0.5) * dx, t);
    in.mass += q.rho * dx;
    in.momentum += q.rho * q.v * dx;
    in.energy += (0.5 * q.rho * q.v * q.v + q.P / (gamma - 1.0)) * dx;
  }
  return in;
}

// Fluxes of mass, momentum and energy (per unit area) of a uniform state.
Integrals flux(const State& q, double gamma) {
  const double e = 0.5 * q.rho * q.v * q.v + q.P / (gamma - 1.0);
  return {q.rho * q.v, q.rho * q.v * q.v + q.P, (e + q.P) * q.v};
}

// Conserved content of the domain [a, b] at time t from the initial data and boundary fluxes.
Integrals expected_integrals(const State& l, const State& r, double x0, double a, double b,
                             double t, double gamma) {
  const double el = 0.5 * l.rho * l.v * l.v + l.P / (gamma - 1.0);
  const double er = 0.5 * r.rho * r.v * r.v + r.P / (gamma - 1.0);
  const Integrals fl = flux(l, gamma), fr = flux(r, gamma);
  return {l.rho * (x0 - a) + r.rho * (b - x0) + t * (fl.mass - fr.mass),
          l.rho * l.v * (x0 - a) + r.rho * r.v * (b - x0) + t * (fl.momentum - fr.momentum),
          el * (x0 - a) + er * (b - x0) + t * (fl.energy - fr.energy)};
}

// Rankine-Hugoniot: mass, momentum and energy fluxes equal in the frame of a shock moving at S.
void expect_adiabatic_jump(const State& a, const State& b, double S, double gamma) {
  const double wa = a.v - S, wb = b.v - S;
  const double ha = gamma / (gamma - 1.0) * a.P / a.rho, hb = gamma / (gamma - 1.0) * b.P / b.rho;
  EXPECT_NEAR(a.rho * wa, b.rho * wb, 1e-10 * (1 + std::fabs(a.rho * wa)));
  EXPECT_NEAR(a.rho * wa * wa + a.P, b.rho * wb * wb + b.P, 1e-10 * (1 + a.P + b.P));
  EXPECT_NEAR(ha + 0.5 * wa * wa, hb + 0.5 * wb * wb, 1e-10 * (1 + ha + hb));
}

// ------------------------------------------------------------------ adiabatic Riemann problems

TEST(ExactRiemann, SodStarStateMatchesToro) {
  const auto s = mote::exact::solve_riemann_adiabatic({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  expect_rel(s.p_star, 0.30313, 2e-5, "p*");
  expect_rel(s.v_star, 0.92745, 2e-5, "v*");
  expect_rel(s.rho_star_left, 0.42632, 2e-5, "rho*L");
  expect_rel(s.rho_star_right, 0.26557, 2e-5, "rho*R");
  EXPECT_FALSE(s.left_is_shock);
  EXPECT_TRUE(s.right_is_shock);
  // Toro sec. 4.3.3: fan head -1.18322, tail -0.0702745 (rounded), shock 1.75216.
  expect_rel(s.left_head_speed, -1.18322, 2e-5, "head");
  EXPECT_NEAR(s.left_tail_speed, -0.07027, 1e-4);
  expect_rel(s.right_head_speed, 1.75216, 2e-5, "shock");
}

TEST(ExactRiemann, ToroTestsStarPressureAndVelocity) {
  struct Case {
    State l, r;
    double p, v;
  };
  // Toro (2009) Tables 4.1 and 4.3, gamma = 1.4.
  const Case cases[] = {
      {{1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 0.00189, 0.0},                        // 123 problem
      {{1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 460.894, 19.5975},                 // left blast
      {{1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, 46.0950, -6.19633},                 // right blast
      {{5.99924, 19.5975, 460.894}, {5.99242, -6.19633, 46.0950}, 1691.64, 8.68975},  // collision
  };
  for (const auto& c : cases) {
    const auto s = mote::exact::solve_riemann_adiabatic(c.l, c.r, 1.4);
    expect_rel(s.p_star, c.p, c.p < 0.01 ? 3e-3 : 1e-5, "p*");
    if (c.v == 0.0) {
      EXPECT_NEAR(s.v_star, 0.0, 1e-12);
    } else {
      expect_rel(s.v_star, c.v, 1e-5, "v*");
    }
  }
}

TEST(ExactRiemann, StarStateSolvesPressureEquationToTolerance) {
  // Iterating to 1e-12 relative: a fresh solve of a mirrored problem agrees to that level.
  const State l{1.0, 0.3, 2.0}, r{0.2, -0.4, 0.05};
  const auto s = mote::exact::solve_riemann_adiabatic(l, r, 5.0 / 3.0);
  const auto m = mote::exact::solve_riemann_adiabatic({r.rho, -r.v, r.P}, {l.rho, -l.v, l.P}, 5.0 / 3.0);
  EXPECT_NEAR(s.p_star, m.p_star, 1e-11 * s.p_star);
  EXPECT_NEAR(s.v_star, -m.v_star, 1e-11 * (1 + std::fabs(s.v_star)));
  EXPECT_NEAR(s.rho_star_left, m.rho_star_right, 1e-11 * s.rho_star_left);
  EXPECT_LT(s.iterations, 50);
}

TEST(ExactRiemann, SodSampledRegionsAndFan) {
  const double gamma = 1.4, t = 0.2, x0 = 0.5;
  const State l{1.0, 0.0, 1.0}, r{0.125, 0.0, 0.1};
  const auto s = mote::exact::solve_riemann_adiabatic(l, r, gamma, x0);
  auto at = [&](double S) { return s.sample(x0 + S * t, t); };

  const State ql = at(-1.5), qr = at(2.0);
  EXPECT_DOUBLE_EQ(ql.rho, 1.0);
  EXPECT_DOUBLE_EQ(qr.P, 0.1);
  const State sl = at(0.5 * (s.left_tail_speed + s.v_star));
  EXPECT_DOUBLE_EQ(sl.rho, s.rho_star_left);
  EXPECT_DOUBLE_EQ(sl.P, s.p_star);
  const State sr = at(0.5 * (s.v_star + s.right_head_speed));
  EXPECT_DOUBLE_EQ(sr.rho, s.rho_star_right);
  EXPECT_DOUBLE_EQ(sr.v, s.v_star);

  // Inside the fan: the C- characteristic v - c = S, the Riemann invariant
  // v + 2c/(gamma-1) and the entropy P/rho^gamma are those of the left state.
  const double cl = std::sqrt(gamma * l.P / l.rho);
  for (double frac : {0.1, 0.37, 0.5, 0.83}) {
    const double S = s.left_head_speed + frac * (s.left_tail_speed - s.left_head_speed);
    const State q = at(S);
    const double c = std::sqrt(gamma * q.P / q.rho);
    EXPECT_NEAR(q.v - c, S, 1e-12);
    EXPECT_NEAR(q.v + 2 * c / (gamma - 1), 2 * cl / (gamma - 1), 1e-12);
    EXPECT_NEAR(q.P / std::pow(q.rho, gamma), l.P / std::pow(l.rho, gamma), 1e-12);
    EXPECT_LT(q.rho, l.rho);
    EXPECT_GT(q.rho, s.rho_star_left);
  }
  // The fan is continuous at its head and tail.
  EXPECT_NEAR(at(s.left_head_speed + 1e-12).rho, l.rho, 1e-9);
  EXPECT_NEAR(at(s.left_tail_speed - 1e-12).rho, s.rho_star_left, 1e-9);
  // Shock: Rankine-Hugoniot between the right state and the star state.
  expect_adiabatic_jump(r, {s.rho_star_right, s.v_star, s.p_star}, s.right_head_speed, gamma);
  // Fan value at x = 0.3 (S = -1) from Toro eq. 4.56 written out by hand.
  const double base = 2 / (gamma + 1) + (gamma - 1) / ((gamma + 1) * cl) * (0.0 - (-1.0));
  const State q = s.sample(x0 - 1.0 * t, t);
  EXPECT_NEAR(q.rho, std::pow(base, 2 / (gamma - 1)), 1e-13);
  EXPECT_NEAR(q.v, 2 / (gamma + 1) * (cl - 1.0), 1e-13);
}

TEST(ExactRiemann, RightFanAndLeftShockByMirror) {
  // Toro test 4 has a left shock and a right rarefaction: check both wave families.
  const double gamma = 1.4;
  const State l{1.0, 0.0, 0.01}, r{1.0, 0.0, 100.0};
  const auto s = mote::exact::solve_riemann_adiabatic(l, r, gamma);
  EXPECT_TRUE(s.left_is_shock);
  EXPECT_FALSE(s.right_is_shock);
  expect_adiabatic_jump(l, {s.rho_star_left, s.v_star, s.p_star}, s.left_head_speed, gamma);
  const double cr = std::sqrt(gamma * r.P / r.rho);
  for (double frac : {0.2, 0.6, 0.9}) {
    const double S = s.right_tail_speed + frac * (s.right_head_speed - s.right_tail_speed);
    const State q = s.sample_speed(S);
    const double c = std::sqrt(gamma * q.P / q.rho);
    EXPECT_NEAR(q.v + c, S, 1e-10 * cr);
    EXPECT_NEAR(q.v - 2 * c / (gamma - 1), -2 * cr / (gamma - 1), 1e-10 * cr);
    EXPECT_NEAR(q.P / std::pow(q.rho, gamma), r.P / std::pow(r.rho, gamma), 1e-10 * r.P);
  }
}

TEST(ExactRiemann, SampledProfileConservesMassMomentumEnergy) {
  struct Case {
    State l, r;
    double gamma, t;
  };
  const Case cases[] = {
      {{1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4, 0.2},
      {{1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 1.4, 0.15},
      {{1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 1.4, 0.012},
      {{5.99924, 19.5975, 460.894}, {5.99242, -6.19633, 46.0950}, 1.4, 0.035},
      {{1.0, 0.0, 1.0}, {0.125, 0.0, 0.125}, 5.0 / 3.0, 0.2},
  };
  const double a = -1.0, b = 1.0, x0 = 0.1;
  for (const auto& c : cases) {
    const auto s = mote::exact::solve_riemann_adiabatic(c.l, c.r, c.gamma, x0);
    // All waves must stay inside the domain for the boundary-flux balance to hold.
    ASSERT_GT(x0 + s.left_head_speed * c.t, a);
    ASSERT_LT(x0 + s.right_head_speed * c.t, b);
    const Integrals got = integrate(s, a, b, c.t, 400000, c.gamma);
    const Integrals want = expected_integrals(c.l, c.r, x0, a, b, c.t, c.gamma);
    const double scale_m = std::fabs(want.mass), scale_e = std::fabs(want.energy);
    EXPECT_NEAR(got.mass, want.mass, 2e-5 * scale_m);
    EXPECT_NEAR(got.momentum, want.momentum, 2e-5 * (scale_e + scale_m));
    EXPECT_NEAR(got.energy, want.energy, 2e-5 * scale_e);
  }
}

TEST(ExactRiemann, ColdStreamsGiveNohShocks) {
  // Two cold streams colliding at |v| = 1, gamma = 5/3: rho* = 4, P* = 4/3, shocks at -+1/3.
  const auto s = mote::exact::solve_riemann_adiabatic({1.0, 1.0, 0.0}, {1.0, -1.0, 0.0}, 5.0 / 3.0);
  EXPECT_NEAR(s.p_star, 4.0 / 3.0, 1e-11);
  EXPECT_NEAR(s.v_star, 0.0, 1e-12);
  EXPECT_NEAR(s.rho_star_left, 4.0, 1e-10);
  EXPECT_NEAR(s.right_head_speed, 1.0 / 3.0, 1e-11);
}

TEST(ExactRiemann, VacuumGenerationThrows) {
  EXPECT_THROW(mote::exact::solve_riemann_adiabatic({1.0, -5.0, 0.4}, {1.0, 5.0, 0.4}, 1.4),
               std::domain_error);
  EXPECT_THROW(mote::exact::solve_riemann_adiabatic({1.0, 0.0, 1.0}, {0.0, 0.0, 1.0}, 1.4),
               std::domain_error);
  EXPECT_THROW(mote::exact::solve_riemann_adiabatic({1.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, 1.0),
               std::domain_error);
  // Just below the vacuum threshold it still converges.
  const double c = std::sqrt(1.4 * 0.4);
  const double vcrit = 2 * c / 0.4;  // each side moves away at vcrit/2 * 2 = 2c/(gamma-1)
  const auto s = mote::exact::solve_riemann_adiabatic({1.0, -0.99 * vcrit, 0.4}, {1.0, 0.99 * vcrit, 0.4}, 1.4);
  EXPECT_GT(s.p_star, 0.0);
  EXPECT_LT(s.p_star, 1e-6);
}

TEST(ExactRiemann, DustyShockStrongCouplingIsReducedSoundSpeedGas) {
  // PHYSICS.md §7 DUSTYSHOCK, K -> infinity with dust-to-gas ratio 1: the mixture (rho_g + rho_d,
  // P) is a gamma-law gas whose sound speed is c_s/sqrt(2); the solver is used unchanged.
  const double gamma = 5.0 / 3.0;
  const auto gas = mote::exact::solve_riemann_adiabatic({1.0, 0.0, 1.0}, {0.125, 0.0, 0.125}, gamma);
  const auto mix = mote::exact::solve_riemann_adiabatic({2.0, 0.0, 1.0}, {0.25, 0.0, 0.125}, gamma);
  EXPECT_NEAR(mix.p_star, gas.p_star, 1e-12);
  EXPECT_NEAR(mix.v_star, gas.v_star / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(mix.right_head_speed, gas.right_head_speed / std::sqrt(2.0), 1e-12);
}

// ---------------------------------------------------------------- isothermal Riemann problems

TEST(ExactRiemannIsothermal, ShockAndRarefactionJumpConditions) {
  const double c = 0.8;
  const State l{1.0, 0.2, 0.0}, r{0.125, -0.1, 0.0};
  const auto s = mote::exact::solve_riemann_isothermal(l, r, c);
  ASSERT_FALSE(s.left_is_shock);
  ASSERT_TRUE(s.right_is_shock);
  EXPECT_DOUBLE_EQ(s.rho_star_left, s.rho_star_right);
  EXPECT_NEAR(s.p_star, c * c * s.rho_star_left, 1e-14);
  // Rarefaction: v + c ln rho constant from the left state to the star state.
  EXPECT_NEAR(l.v + c * std::log(l.rho), s.v_star + c * std::log(s.rho_star_left), 1e-12);
  // Shock frame: rho1 w1 = rho2 w2 and rho1 w1^2 + c^2 rho1 = rho2 w2^2 + c^2 rho2.
  const double S = s.right_head_speed;
  const double w1 = r.v - S, w2 = s.v_star - S;
  EXPECT_NEAR(r.rho * w1, s.rho_star_right * w2, 1e-12);
  EXPECT_NEAR(r.rho * w1 * w1 + c * c * r.rho, s.rho_star_right * w2 * w2 + c * c * s.rho_star_right,
              1e-12);
  EXPECT_GT(S, s.v_star);  // the shock moves into the right state
  // Fan: v - c = S and v + c ln rho constant at interior points.
  for (double frac : {0.25, 0.5, 0.75}) {
    const double Sf = s.left_head_speed + frac * (s.left_tail_speed - s.left_head_speed);
    const State q = s.sample_speed(Sf);
    EXPECT_NEAR(q.v - c, Sf, 1e-12);
    EXPECT_NEAR(q.v + c * std::log(q.rho), l.v + c * std::log(l.rho), 1e-12);
    EXPECT_NEAR(q.P, c * c * q.rho, 1e-14);
  }
}

TEST(ExactRiemannIsothermal, LeftShockRightFan) {
  const double c = 1.0;
  const State l{0.3, 0.0, 0.0}, r{2.0, 0.0, 0.0};
  const auto s = mote::exact::solve_riemann_isothermal(l, r, c);
  ASSERT_TRUE(s.left_is_shock);
  ASSERT_FALSE(s.right_is_shock);
  const double S = s.left_head_speed, w1 = l.v - S, w2 = s.v_star - S;
  EXPECT_NEAR(l.rho * w1, s.rho_star_left * w2, 1e-12);
  EXPECT_NEAR(l.rho * w1 * w1 + l.rho, s.rho_star_left * w2 * w2 + s.rho_star_left, 1e-12);
  EXPECT_NEAR(r.v - c * std::log(r.rho), s.v_star - c * std::log(s.rho_star_right), 1e-12);
  const State q = s.sample_speed(0.5 * (s.right_tail_speed + s.right_head_speed));
  EXPECT_NEAR(q.v + c, 0.5 * (s.right_tail_speed + s.right_head_speed), 1e-12);
}

TEST(ExactRiemannIsothermal, SymmetricProblemsHaveZeroStarVelocity) {
  const double c = 1.0;
  for (double v : {-3.0, -0.5, 0.5, 4.0}) {
    const auto s = mote::exact::solve_riemann_isothermal({1.5, v, 0}, {1.5, -v, 0}, c);
    EXPECT_NEAR(s.v_star, 0.0, 1e-12) << v;
    EXPECT_EQ(s.left_is_shock, v > 0.0);
    EXPECT_EQ(s.right_is_shock, v > 0.0);
    EXPECT_NEAR(s.left_head_speed, -s.right_head_speed, 1e-12);
    if (v < 0.0) {  // two fans: rho* = rho exp(v/c) from the Riemann invariant
      EXPECT_NEAR(s.rho_star_left, 1.5 * std::exp(v / c), 1e-12);
    }
  }
}

TEST(ExactRiemannIsothermal, SampledProfileConservesMassAndMomentum) {
  const double c = 0.7, x0 = 0.0, t = 0.3, a = -1.0, b = 1.0;
  const State l{1.0, 0.3, 0}, r{0.1, -0.2, 0};
  const auto s = mote::exact::solve_riemann_isothermal(l, r, c, x0);
  double m = 0, p = 0;
  const int n = 400000;
  const double dx = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    const State q = s.sample(a + (i + 0.5) * dx, t);
    m += q.rho * dx;
    p += q.rho * q.v * dx;
  }
  const double m_want = l.rho * (x0 - a) + r.rho * (b - x0) + t * (l.rho * l.v - r.rho * r.v);
  const double p_want = l.rho * l.v * (x0 - a) + r.rho * r.v * (b - x0) +
                        t * ((l.rho * l.v * l.v + c * c * l.rho) - (r.rho * r.v * r.v + c * c * r.rho));
  EXPECT_NEAR(m, m_want, 2e-5 * m_want);
  EXPECT_NEAR(p, p_want, 2e-5 * (m_want + std::fabs(p_want)));
}

// ------------------------------------------------------------------------------ sound waves

TEST(ExactSoundWave, SatisfiesLinearisedEulerEquations) {
  mote::exact::SoundWave w;
  w.rho0 = 1.3;
  w.cs = 0.9;
  w.amplitude = 1e-3;
  w.wavenumber = 2 * pi / 0.7;
  const double gamma = 5.0 / 3.0, e = 1e-5;
  auto q = [&](double x, double t) { return mote::exact::sound_wave_adiabatic(w, gamma, x, t); };
  for (double x : {0.0, 0.11, 0.42}) {
    const double t = 0.3;
    const auto dxq = [&](auto get) { return (get(q(x + e, t)) - get(q(x - e, t))) / (2 * e); };
    const auto dtq = [&](auto get) { return (get(q(x, t + e)) - get(q(x, t - e))) / (2 * e); };
    auto rho = [](const mote::exact::WaveState& s) { return s.rho; };
    auto v = [](const mote::exact::WaveState& s) { return s.v; };
    auto P = [](const mote::exact::WaveState& s) { return s.P; };
    auto u = [](const mote::exact::WaveState& s) { return s.u; };
    const double scale = w.amplitude * w.wavenumber;
    EXPECT_NEAR(dtq(rho) + w.rho0 * dxq(v), 0.0, 1e-6 * scale);     // continuity
    EXPECT_NEAR(w.rho0 * dtq(v) + dxq(P), 0.0, 1e-6 * scale);       // momentum
    const auto s = q(x, t);
    const double p0 = w.rho0 * w.cs * w.cs / gamma;
    EXPECT_NEAR(gamma * p0 / w.rho0, w.cs * w.cs, 1e-14);           // c^2 = gamma P0/rho0
    EXPECT_NEAR(dtq(u), p0 / (w.rho0 * w.rho0) * dtq(rho), 1e-6 * scale);  // du = P/rho^2 drho
    EXPECT_NEAR(s.u, p0 / ((gamma - 1) * w.rho0) * (1 + (gamma - 1) * (s.rho / w.rho0 - 1)), 1e-14);
  }
  // Travels in +x at c: the state repeats after one period and is shifted by c t.
  const auto a = q(0.2, 0.0), b = q(0.2 + w.cs * 0.37, 0.37), c = q(0.2, 0.7 / w.cs);
  EXPECT_NEAR(a.rho, b.rho, 1e-14);
  EXPECT_NEAR(a.v, c.v, 1e-14);
  EXPECT_NEAR(a.v, w.cs * (a.rho / w.rho0 - 1), 1e-14);
}

TEST(ExactSoundWave, Isothermal) {
  mote::exact::SoundWave w;
  w.amplitude = 0.01;
  for (double x : {0.0, 0.125, 0.3}) {
    const auto s = mote::exact::sound_wave_isothermal(w, x, 0.1);
    const double arg = w.wavenumber * (x - w.cs * 0.1);
    EXPECT_NEAR(s.rho, 1.0 + 0.01 * std::sin(arg), 1e-15);
    EXPECT_NEAR(s.v, 0.01 * std::sin(arg), 1e-15);
    EXPECT_NEAR(s.P, s.rho, 1e-15);
  }
}

// --------------------------------------------------------------------------------- Sedov

TEST(ExactSedov, Xi0FromEnergyConservation) {
  EXPECT_NEAR(mote::exact::SedovSolution(5.0 / 3.0, 3).xi0(), 1.152, 1e-3);
  EXPECT_NEAR(mote::exact::SedovSolution(1.4, 3).xi0(), 1.033, 1e-3);
  // Cylindrical gamma = 1.4: E = alpha rho0 R^4/t^2 with alpha = 0.984 (Kamm & Timmes 2007).
  EXPECT_NEAR(mote::exact::SedovSolution(1.4, 2).xi0(), std::pow(0.984, -0.25), 1e-3);
}

TEST(ExactSedov, ShockValuesAreStrongShockJump) {
  for (int d = 1; d <= 3; ++d) {
    for (double gamma : {1.4, 5.0 / 3.0}) {
      const double E = 2.5, rho0 = 0.8, t = 0.7;
      const mote::exact::SedovSolution sed(gamma, d, E, rho0);
      const double R = sed.shock_radius(t), Rdot = sed.shock_speed(t);
      EXPECT_NEAR(R, sed.xi0() * std::pow(E * t * t / rho0, 1.0 / (d + 2)), 1e-14);
      const State q = sed.sample(R * (1 - 1e-12), t);
      EXPECT_NEAR(q.rho, rho0 * (gamma + 1) / (gamma - 1), 1e-9);
      EXPECT_NEAR(q.v, 2 / (gamma + 1) * Rdot, 1e-9);
      EXPECT_NEAR(q.P, 2 / (gamma + 1) * rho0 * Rdot * Rdot, 1e-9);
      const State out = sed.sample(R * 1.0001, t);
      EXPECT_EQ(out.rho, rho0);
      EXPECT_EQ(out.v, 0.0);
      // Centre: v -> (2/(d+2)) r/(gamma t) (linear), rho -> 0, P -> finite.
      const double r = 1e-4 * R;
      const State c = sed.sample(r, t);
      EXPECT_NEAR(c.v / (2.0 / (d + 2) * r / (gamma * t)), 1.0, 1e-3);
      EXPECT_LT(c.rho, 1e-5 * rho0);
      EXPECT_GT(c.P, 0.1 * q.P);
    }
  }
}

TEST(ExactSedov, ProfileEnergyAndMassIntegrateToInputs) {
  for (int d = 1; d <= 3; ++d) {
    for (double gamma : {1.4, 5.0 / 3.0}) {
      const double E = 2.5, rho0 = 0.8, t = 0.7;
      const mote::exact::SedovSolution sed(gamma, d, E, rho0);
      const double R = sed.shock_radius(t);
      const double sigma = d == 1 ? 2.0 : (d == 2 ? 2 * pi : 4 * pi);
      const int n = 200000;
      double energy = 0, mass = 0;
      for (int i = 0; i < n; ++i) {  // midpoint rule on [0, R]
        const double r = (i + 0.5) * R / n;
        const State q = sed.sample(r, t);
        const double dv = sigma * std::pow(r, d - 1) * R / n;
        energy += (0.5 * q.rho * q.v * q.v + q.P / (gamma - 1)) * dv;
        mass += q.rho * dv;
      }
      EXPECT_NEAR(energy, E, 1e-3 * E) << "d=" << d << " gamma=" << gamma;
      const double swept = rho0 * sigma * std::pow(R, d) / d;
      EXPECT_NEAR(mass, swept, 1e-3 * swept) << "d=" << d << " gamma=" << gamma;
    }
  }
}

TEST(ExactSedov, InvalidInputThrows) {
  EXPECT_THROW(mote::exact::SedovSolution(1.0, 3), std::domain_error);
  EXPECT_THROW(mote::exact::SedovSolution(1.4, 4), std::domain_error);
  EXPECT_THROW(mote::exact::SedovSolution(1.4, 3, -1.0), std::domain_error);
  // gamma > 7 in 3D leaves a central vacuum (not the standard case): refused, not wrong.
  EXPECT_THROW(mote::exact::SedovSolution(10.0, 3), std::domain_error);
}

// --------------------------------------------------------------------------------- norms

TEST(ExactNorms, L1L2LinfWithMaskAndWeights) {
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> q{1.0, 3.0, 2.0, 6.0};
  auto zero = [](double) { return 0.0; };
  EXPECT_DOUBLE_EQ(mote::exact::l1_error(x, q, zero), 3.0);
  EXPECT_DOUBLE_EQ(mote::exact::l2_error(x, q, zero), std::sqrt((1 + 9 + 4 + 36) / 4.0));
  EXPECT_DOUBLE_EQ(mote::exact::linf_error(x, q, zero), 6.0);
  EXPECT_DOUBLE_EQ(mote::exact::l1_error(x, q, zero, 0.5, 2.5), 2.5);  // points 1 and 2 only
  const std::vector<double> w{1.0, 0.0, 0.0, 3.0};
  EXPECT_DOUBLE_EQ(mote::exact::l1_error_weighted(x, q, w, zero), (1.0 + 18.0) / 4.0);
  EXPECT_DOUBLE_EQ(mote::exact::l2_error_weighted(x, q, w, zero), std::sqrt((1.0 + 108.0) / 4.0));
  auto lin = [](double xx) { return 2.0 * xx; };
  const auto e = mote::exact::error_norms(x, q, {}, lin);
  EXPECT_EQ(e.count, 4u);
  EXPECT_DOUBLE_EQ(e.l1, (1.0 + 1.0 + 2.0 + 0.0) / 4.0);
  EXPECT_TRUE(std::isnan(mote::exact::l1_error(x, q, zero, 10.0, 20.0)));
  EXPECT_THROW(mote::exact::l1_error(x, std::vector<double>{1.0}, zero), std::invalid_argument);
}

TEST(ExactNorms, ConvergenceOrder) {
  EXPECT_NEAR(mote::exact::convergence_order(100, 1e-2, 200, 2.5e-3), 2.0, 1e-12);
  EXPECT_NEAR(mote::exact::convergence_order(64, 3e-3, 128, 1.5e-3), 1.0, 1e-12);
  // Norms of a sampled sine against its exact value converge at the sampling-error order.
  auto exact = [](double xx) { return std::sin(2 * pi * xx); };
  auto err = [&](int n) {
    std::vector<double> x(n), q(n);
    for (int i = 0; i < n; ++i) {  // value taken from the left node: first-order error
      x[i] = (i + 0.5) / n;
      q[i] = exact(static_cast<double>(i) / n);
    }
    return mote::exact::l1_error(x, q, exact);
  };
  EXPECT_NEAR(mote::exact::convergence_order(100, err(100), 200, err(200)), 1.0, 1e-2);
}

}  // namespace
