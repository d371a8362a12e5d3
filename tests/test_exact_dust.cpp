// Tests of the dust exact solutions in mote::exact: DUSTYBOX closed forms against RK4 integration of
// the drag ODEs; DUSTYWAVE against the linearised two-fluid equations (finite differences), the
// initial data, K = 0 and K -> infinity limits, an independent matrix exponential and the
// Benitez-Llambay et al. (2019) eigenvalue; DUSTYDIFFUSE against its PDE; DUSTYSHOCK limits.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <vector>

#include "mote/exact/exact.hpp"

namespace {

using cplx = std::complex<double>;
using mote::exact::DragLaw;
using mote::exact::DustyBox;
using mote::exact::DustyWave;
using mote::exact::DustyWaveSolution;
using mote::exact::DustyWaveState;
using mote::exact::State;

constexpr double pi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------- DUSTYBOX ----

// Drag coefficient written out independently of the library.
double drag_k(const DustyBox& b, double dv) {
  const double a = std::fabs(dv);
  switch (b.law) {
    case DragLaw::ConstantK: return b.K0;
    case DragLaw::ConstantStoppingTime: return b.rho_g * b.rho_d / ((b.rho_g + b.rho_d) * b.t_s);
    case DragLaw::PowerLaw: return b.K0 * std::pow(a, b.exponent);
    case DragLaw::EpsteinKwok: return b.K0 * std::sqrt(1.0 + 9.0 * pi / (128.0 * b.cs * b.cs) * a * a);
  }
  return 0.0;
}

// RK4 on dv_g/dt = K (v_d - v_g)/rho_g, dv_d/dt = -K (v_d - v_g)/rho_d.
void check_box_against_rk4(const DustyBox& b, double t_end, const char* what) {
  const int n = 40000;
  const double dt = t_end / n;
  auto rhs = [&](double vg, double vd, double& dvg, double& dvd) {
    const double dv = vd - vg;
    const double K = drag_k(b, dv);
    dvg = K * dv / b.rho_g;
    dvd = -K * dv / b.rho_d;
  };
  double vg = b.v_g0, vd = b.v_d0;
  const double scale = std::fabs(b.v_d0 - b.v_g0) + std::fabs(b.v_g0) + std::fabs(b.v_d0);
  for (int i = 1; i <= n; ++i) {
    double k1g, k1d, k2g, k2d, k3g, k3d, k4g, k4d;
    rhs(vg, vd, k1g, k1d);
    rhs(vg + 0.5 * dt * k1g, vd + 0.5 * dt * k1d, k2g, k2d);
    rhs(vg + 0.5 * dt * k2g, vd + 0.5 * dt * k2d, k3g, k3d);
    rhs(vg + dt * k3g, vd + dt * k3d, k4g, k4d);
    vg += dt / 6.0 * (k1g + 2.0 * k2g + 2.0 * k3g + k4g);
    vd += dt / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
    if (i % 4000 == 0) {
      const double t = i * dt;
      const auto s = mote::exact::dustybox_state(b, t);
      EXPECT_NEAR(s.delta_v, vd - vg, 1e-10 * scale) << what << " t=" << t;
      EXPECT_NEAR(s.v_g, vg, 1e-10 * scale) << what << " t=" << t;
      EXPECT_NEAR(s.v_d, vd, 1e-10 * scale) << what << " t=" << t;
      const double ke = 0.5 * b.rho_g * vg * vg + 0.5 * b.rho_d * vd * vd;
      EXPECT_NEAR(mote::exact::dustybox_kinetic_energy(b, t), ke, 1e-10 * scale * scale) << what;
    }
  }
}

TEST(DustyBox, LinearDragMatchesRK4) {
  for (double K : {0.0, 0.01, 0.1, 1.0, 10.0}) {
    DustyBox b;
    b.rho_g = 1.0;
    b.rho_d = 0.5;
    b.v_g0 = 0.2;
    b.v_d0 = 1.0;
    b.K0 = K;
    check_box_against_rk4(b, 2.0, "constant K");
  }
  DustyBox b;
  b.law = DragLaw::ConstantStoppingTime;
  b.t_s = 0.3;
  b.rho_d = 2.0;
  b.v_g0 = -0.5;
  check_box_against_rk4(b, 2.0, "constant t_s");
}

TEST(DustyBox, PowerLawMatchesRK4) {
  for (double a : {0.0, 0.4, 1.0, 2.0}) {
    for (double dv0 : {0.3, -2.0}) {
      DustyBox b;
      b.law = DragLaw::PowerLaw;
      b.exponent = a;
      b.K0 = 1.5;
      b.rho_g = 1.0;
      b.rho_d = 0.7;
      b.v_g0 = 0.1;
      b.v_d0 = 0.1 + dv0;
      check_box_against_rk4(b, 2.0, "power law");
    }
  }
}

TEST(DustyBox, EpsteinKwokMatchesRK4) {
  for (double dv0 : {0.05, 1.0, -5.0}) {  // subsonic, transonic, supersonic
    DustyBox b;
    b.law = DragLaw::EpsteinKwok;
    b.K0 = 2.0;
    b.cs = 0.8;
    b.rho_g = 1.0;
    b.rho_d = 1.0;
    b.v_g0 = 0.0;
    b.v_d0 = dv0;
    check_box_against_rk4(b, 2.0, "Epstein-Kwok");
  }
}

TEST(DustyBox, ConservesMomentumAndLimits) {
  DustyBox b;
  b.rho_g = 1.0;
  b.rho_d = 3.0;
  b.v_g0 = 1.0;
  b.v_d0 = -1.0;
  b.K0 = 2.0;
  const double p0 = b.rho_g * b.v_g0 + b.rho_d * b.v_d0;
  for (double t : {0.0, 0.5, 3.0, 100.0}) {
    const auto s = mote::exact::dustybox_state(b, t);
    EXPECT_NEAR(b.rho_g * s.v_g + b.rho_d * s.v_d, p0, 1e-14);
  }
  // t_s = rho_g rho_d/(K rho): Dv(t_s) = Dv0/e.
  const double ts = b.rho_g * b.rho_d / (b.K0 * (b.rho_g + b.rho_d));
  EXPECT_NEAR(mote::exact::dustybox_delta_v(b, ts), -2.0 / std::exp(1.0), 1e-14);
  EXPECT_NEAR(mote::exact::dustybox_delta_v(b, 1e4), 0.0, 1e-300);
  // Energy at late times: only the barycentric part is left.
  const double vbar = mote::exact::dustybox_barycentric_velocity(b);
  EXPECT_NEAR(mote::exact::dustybox_kinetic_energy(b, 1e3), 0.5 * 4.0 * vbar * vbar, 1e-14);
  // Power law with a -> 0 is continuous with the linear law.
  DustyBox p = b;
  p.law = DragLaw::PowerLaw;
  p.exponent = 1e-9;
  EXPECT_NEAR(mote::exact::dustybox_delta_v(p, 0.7), mote::exact::dustybox_delta_v(b, 0.7), 1e-8);
  // Epstein-Kwok at |Dv| << cs is the linear law.
  DustyBox e = b;
  e.law = DragLaw::EpsteinKwok;
  e.v_g0 = 0.0;
  e.v_d0 = 1e-7;
  DustyBox l = e;
  l.law = DragLaw::ConstantK;
  EXPECT_NEAR(mote::exact::dustybox_delta_v(e, 0.7) / mote::exact::dustybox_delta_v(l, 0.7), 1.0, 1e-12);
  DustyBox bad = b;
  bad.rho_d = 0.0;
  EXPECT_THROW(mote::exact::dustybox_delta_v(bad, 1.0), std::domain_error);
  EXPECT_THROW(mote::exact::dustybox_delta_v(b, -1.0), std::domain_error);
}

// ------------------------------------------------------------------------ DUSTYBOX, ONE MODE ----

DustyBox unstable_box() {  // constant K = 0.01, rho_g = rho_d = 1, Dv0 = 1: t_s = 50
  DustyBox b;
  b.K0 = 0.01;
  b.v_g0 = 0.0;
  b.v_d0 = 1.0;
  return b;
}

double rel(cplx got, cplx want, double scale) { return std::abs(got - want) / scale; }

// The seeded dust-density mode of the constant-K box (k = 8 pi, cs = 1) against an independent
// integration of the same linearised equations (/usr/bin/python3, scipy.integrate.solve_ivp, DOP853,
// rtol 1e-12, atol 1e-22, written from the equations in dustybox.hpp): it grows 2.733 times by
// t = 5 and 14.60 times by t = 10; every amplitude agrees to 1e-9 of |rho_d| (measured at most
// 8.1e-11, rho_d at t = 10).
TEST(DustyBox, ModeMatchesAnIndependentIntegration) {
  mote::exact::DustyBoxMode at0{};
  at0.rho_d = 0.5e-4;
  const double k = 8 * pi;
  struct Ref {
    double t;
    cplx rho_g, v_g, rho_d, v_d;
  };
  const Ref refs[] = {
      {5.0, {6.369225691960e-09, -1.812602252506e-09}, {5.877164117128e-09, -2.102639050299e-09},
       {3.650136797419e-05, 1.316854035140e-04}, {-1.402579597213e-06, 2.368849066138e-06}},
      {10.0, {-5.617602851140e-10, 2.036042282862e-08}, {-1.266995532831e-09, 1.759185376372e-08},
       {-3.766268730579e-04, 6.256333680990e-04}, {-1.276127066530e-05, 3.184802323259e-06}}};
  for (const Ref& r : refs) {
    const auto m = mote::exact::dustybox_mode(unstable_box(), 1.0, k, at0, r.t);
    const double scale = std::abs(r.rho_d);
    EXPECT_LT(rel(m.rho_g, r.rho_g, scale), 1e-9) << "t=" << r.t;
    EXPECT_LT(rel(m.v_g, r.v_g, scale), 1e-9) << "t=" << r.t;
    EXPECT_LT(rel(m.rho_d, r.rho_d, scale), 1e-9) << "t=" << r.t;
    EXPECT_LT(rel(m.v_d, r.v_d, scale), 1e-9) << "t=" << r.t;
  }
  EXPECT_NEAR(std::abs(mote::exact::dustybox_mode(unstable_box(), 1.0, k, at0, 10.0).rho_d) / 0.5e-4, 14.605, 1e-3);
}

// Without drift (v_g0 = v_d0) nothing drives the dust: its mode is carried at v0, exp(-i k v0 t),
// and the gas stays unperturbed, for every law (to round-off: no rate is left in the barycentre's
// frame). Without drag (K = 0) a gas mode with no velocity
// is a standing sound wave, rho_g(t) = rho_g(0) cos(k cs t) exp(-i k v_g t), beside drifting dust.
TEST(DustyBox, ModeWithoutDriftOrDragHasClosedForms) {
  const double k = 6 * pi, v0 = 0.3, t = 2.7;
  for (DragLaw law : {DragLaw::ConstantK, DragLaw::ConstantStoppingTime, DragLaw::PowerLaw, DragLaw::EpsteinKwok}) {
    DustyBox b;
    b.law = law;
    b.K0 = 3.0;
    b.t_s = 0.2;
    b.exponent = 1.0;
    b.rho_d = 0.4;
    b.v_g0 = b.v_d0 = v0;
    mote::exact::DustyBoxMode at0{};
    at0.rho_d = 1.0;
    const auto m = mote::exact::dustybox_mode(b, 0.8, k, at0, t);
    EXPECT_LT(rel(m.rho_d, std::polar(1.0, -k * v0 * t), 1.0), 1e-12) << static_cast<int>(law);
    EXPECT_LT(std::abs(m.rho_g) + std::abs(m.v_g) + std::abs(m.v_d), 1e-12) << static_cast<int>(law);
  }
  DustyBox b = unstable_box();
  b.K0 = 0.0;
  mote::exact::DustyBoxMode at0{};
  at0.rho_g = 1.0;
  at0.rho_d = 0.5;
  const double cs = 0.7;
  const auto m = mote::exact::dustybox_mode(b, cs, k, at0, t);
  EXPECT_LT(rel(m.rho_g, std::cos(k * cs * t) * std::polar(1.0, -k * b.v_g0 * t), 1.0), 1e-8);  // measured 2.5e-9 (36 radians)
  EXPECT_LT(rel(m.rho_d, 0.5 * std::polar(1.0, -k * b.v_d0 * t), 1.0), 1e-9);  // measured 3.2e-11
  EXPECT_LT(std::abs(m.v_d), 1e-12);
}

// A uniform velocity U added to both phases only moves the mode: exp(-i k U t) (measured 1e-15).
TEST(DustyBox, ModeIsGalileanInvariant) {
  const double k = 8 * pi, U = -0.45, t = 4.0;
  mote::exact::DustyBoxMode at0{};
  at0.rho_d = 1.0;
  at0.v_g = 0.2;
  const auto m0 = mote::exact::dustybox_mode(unstable_box(), 1.0, k, at0, t);
  DustyBox moved = unstable_box();
  moved.v_g0 += U;
  moved.v_d0 += U;
  const auto m1 = mote::exact::dustybox_mode(moved, 1.0, k, at0, t);
  const cplx shift = std::polar(1.0, -k * U * t);
  const double scale = std::abs(m0.rho_d);
  EXPECT_LT(rel(m1.rho_g, m0.rho_g * shift, scale), 1e-12);
  EXPECT_LT(rel(m1.v_g, m0.v_g * shift, scale), 1e-12);
  EXPECT_LT(rel(m1.rho_d, m0.rho_d * shift, scale), 1e-12);
  EXPECT_LT(rel(m1.v_d, m0.v_d * shift, scale), 1e-12);
}

// The drifting box is unstable where the dust's drag per unit mass falls with the dust density
// (constant K, constant t_s: the mode grows, more at larger k) and not with Epstein drag, whose
// K is proportional to rho_g rho_d (the mode then decays by drag). t_s = 50 and Dv0 = 1 in each.
TEST(DustyBox, ModeGrowsWhereDragPerDustMassFallsWithDustDensity) {
  mote::exact::DustyBoxMode at0{};
  at0.rho_d = 1.0;
  auto growth = [&](const DustyBox& b, double k) { return std::abs(mote::exact::dustybox_mode(b, 1.0, k, at0, 10.0).rho_d); };
  DustyBox ts = unstable_box();
  ts.law = DragLaw::ConstantStoppingTime;
  ts.t_s = 50.0;
  DustyBox ep = unstable_box();
  ep.law = DragLaw::EpsteinKwok;
  ep.K0 = 0.01 / std::sqrt(1.0 + 9.0 * pi / 128.0);  // K = 0.01 at |Dv0| = cs = 1
  const double gk4 = growth(unstable_box(), 8 * pi), gk16 = growth(unstable_box(), 32 * pi);
  const double gt4 = growth(ts, 8 * pi), ge4 = growth(ep, 8 * pi), ge16 = growth(ep, 32 * pi);
  std::printf("dust-density mode growth by t = 10: constant K %.3f (k = 8 pi), %.3f (32 pi); constant t_s %.3f; "
              "Epstein %.3f, %.3f\n", gk4, gk16, gt4, ge4, ge16);
  EXPECT_GT(gk4, 10.0);
  EXPECT_GT(gk16, 10.0 * gk4);
  EXPECT_GT(gt4, 5.0);
  EXPECT_LT(ge4, 1.0);
  EXPECT_LT(ge16, 1.0);
  EXPECT_THROW(mote::exact::dustybox_mode(unstable_box(), 0.0, 1.0, at0, 1.0), std::domain_error);
  EXPECT_THROW(mote::exact::dustybox_mode(unstable_box(), 1.0, 1.0, at0, -1.0), std::domain_error);
}

// --------------------------------------------------------------------------------- DUSTYWAVE ----

DustyWave make_wave(double K) {
  DustyWave w;
  w.rho_g0 = 1.0;
  w.rho_d0 = 0.8;
  w.cs = 1.0;
  w.K = K;
  w.wavenumber = 2.0 * pi;
  w.amp_vg = 1.0;  // linear problem: order-one amplitudes make the tolerances absolute
  w.amp_vd = -0.5;
  w.amp_rhog = 0.7;
  w.amp_rhod = 0.3;
  w.phase = 0.3;
  return w;
}

// Eighth-order central first derivative.
double d8(const std::function<double(double)>& f, double x, double h) {
  static const double c[4] = {4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0};
  double s = 0.0;
  for (int i = 0; i < 4; ++i) s += c[i] * (f(x + (i + 1) * h) - f(x - (i + 1) * h));
  return s / h;
}

TEST(DustyWave, RootsSolveTheCubic) {
  for (double K : {0.0, 1e-6, 0.01, 1.0, 5.6, 100.0, 1000.0, 1e6}) {
    const DustyWave w = make_wave(K);
    const double k = w.wavenumber;
    const double a = K * (1.0 / w.rho_g0 + 1.0 / w.rho_d0), b = k * k * w.cs * w.cs, c = b * K / w.rho_d0;
    for (cplx s : mote::exact::dustywave_dispersion_roots(w.rho_g0, w.rho_d0, w.cs, K, k)) {
      const cplx p = ((s + a) * s + b) * s + c;
      const double scale = std::pow(std::abs(s), 3) + a * std::norm(s) + b * std::abs(s) + c;
      EXPECT_LE(std::abs(p), 1e-14 * scale) << "K=" << K << " s=" << s;
    }
  }
}

TEST(DustyWave, MatchesInitialData) {
  for (double K : {0.0, 0.01, 1.0, 100.0, 1000.0, 1e6}) {
    for (double phase : {0.0, pi / 2, 0.3}) {
      DustyWave w = make_wave(K);
      w.phase = phase;
      const auto sol = mote::exact::solve_dustywave(w);
      for (double x : {0.0, 0.13, 0.5, 0.77}) {
        const DustyWaveState q = sol.sample(x, 0.0);
        const double s = std::sin(w.wavenumber * x + phase);
        EXPECT_NEAR(q.v_g, w.amp_vg * s, 1e-12) << "K=" << K;
        EXPECT_NEAR(q.v_d, w.amp_vd * s, 1e-12) << "K=" << K;
        EXPECT_NEAR(q.drho_g, w.amp_rhog * s, 1e-12) << "K=" << K;
        EXPECT_NEAR(q.drho_d, w.amp_rhod * s, 1e-12) << "K=" << K;
        EXPECT_NEAR(q.rho_g, w.rho_g0 + w.amp_rhog * s, 1e-12);
        EXPECT_NEAR(q.rho_d, w.rho_d0 + w.amp_rhod * s, 1e-12);
      }
    }
  }
}

TEST(DustyWave, SatisfiesLinearisedTwoFluidEquations) {
  for (double K : {0.0, 0.01, 1.0, 100.0, 1000.0}) {
    const DustyWave w = make_wave(K);
    const auto sol = mote::exact::solve_dustywave(w);
    const double ht = 1e-5, hx = 1e-3;
    for (double t : {0.0, 1e-3, 0.05, 0.4, 2.5}) {
      for (double x : {0.05, 0.3, 0.61, 0.9}) {
        auto at_t = [&](int f) { return [&, f](double tt) {
          const DustyWaveState q = sol.sample(x, tt);
          return f == 0 ? q.v_g : f == 1 ? q.v_d : f == 2 ? q.drho_g : q.drho_d; }; };
        auto at_x = [&](int f) { return [&, f](double xx) {
          const DustyWaveState q = sol.sample(xx, t);
          return f == 0 ? q.v_g : f == 1 ? q.v_d : f == 2 ? q.drho_g : q.drho_d; }; };
        const DustyWaveState q = sol.sample(x, t);
        const double dvg_t = d8(at_t(0), t, ht), dvd_t = d8(at_t(1), t, ht);
        const double drg_t = d8(at_t(2), t, ht), drd_t = d8(at_t(3), t, ht);
        const double dvg_x = d8(at_x(0), x, hx), dvd_x = d8(at_x(1), x, hx), drg_x = d8(at_x(2), x, hx);
        const double drag = K * (q.v_g - q.v_d);
        EXPECT_NEAR(drg_t + w.rho_g0 * dvg_x, 0.0, 1e-8) << "gas continuity K=" << K << " t=" << t;
        EXPECT_NEAR(drd_t + w.rho_d0 * dvd_x, 0.0, 1e-8) << "dust continuity K=" << K << " t=" << t;
        EXPECT_NEAR(dvg_t, -w.cs * w.cs * drg_x / w.rho_g0 - drag / w.rho_g0, 1e-8 * (1.0 + std::fabs(drag)))
            << "gas momentum K=" << K << " t=" << t;
        EXPECT_NEAR(dvd_t, drag / w.rho_d0, 1e-8 * (1.0 + std::fabs(drag))) << "dust momentum K=" << K << " t=" << t;
      }
    }
  }
}

TEST(DustyWave, DecoupledIsSoundWavePlusBallisticDust) {
  const DustyWave w = make_wave(0.0);
  const auto sol = mote::exact::solve_dustywave(w);
  const double k = w.wavenumber, c = w.cs;
  for (double t : {0.0, 0.37, 2.0, 9.1}) {
    for (double x : {0.0, 0.21, 0.66}) {
      // Riemann invariants v +- c drho/rho0 move at +-c.
      auto f = [&](double xx) { return std::sin(k * xx + w.phase); };
      auto g = [&](double xx) { return std::cos(k * xx + w.phase); };
      const double wp = (w.amp_vg + c * w.amp_rhog / w.rho_g0) * f(x - c * t);
      const double wm = (w.amp_vg - c * w.amp_rhog / w.rho_g0) * f(x + c * t);
      const DustyWaveState q = sol.sample(x, t);
      EXPECT_NEAR(q.v_g, 0.5 * (wp + wm), 1e-12);
      EXPECT_NEAR(q.drho_g, 0.5 * w.rho_g0 * (wp - wm) / c, 1e-12);
      EXPECT_NEAR(q.v_d, w.amp_vd * f(x), 1e-12);
      EXPECT_NEAR(q.drho_d, w.amp_rhod * f(x) - t * k * w.rho_d0 * w.amp_vd * g(x), 1e-11);
    }
  }
  EXPECT_TRUE(std::isnan(sol.stationary_dust_amplitude.real()));
}

TEST(DustyWave, StationaryDustModeIsConserved) {
  for (double K : {0.01, 1.0, 1000.0}) {
    const DustyWave w = make_wave(K);
    const auto sol = mote::exact::solve_dustywave(w);
    const cplx I(0.0, 1.0);
    const double k = w.wavenumber;
    for (double t : {0.0, 0.3, 4.0}) {
      const auto q = sol.amplitudes(t);
      const cplx C = q.rho_d - (w.rho_d0 / w.rho_g0) * q.rho_g - I * k * w.rho_d0 * w.rho_d0 * q.v_d / K;
      EXPECT_LE(std::abs(C - sol.stationary_dust_amplitude), 1e-10 * std::abs(sol.stationary_dust_amplitude))
          << "K=" << K;
    }
  }
  // Late time, K = 1: every other mode has decayed and rho_d -> rho_d0 + Re[C e^{ikx}] != rho_d0.
  const auto sol = mote::exact::solve_dustywave(make_wave(1.0));
  const auto q = sol.amplitudes(200.0);
  EXPECT_LE(std::abs(q.rho_d - sol.stationary_dust_amplitude), 1e-12);
  EXPECT_GT(std::abs(sol.stationary_dust_amplitude), 0.1);
  EXPECT_LE(std::abs(q.v_g) + std::abs(q.v_d) + std::abs(q.rho_g), 1e-12);
}

// Independent reference: f_hat(t) = exp(M t) f_hat(0) for the 4x4 system in long double,
// by Taylor series with scaling and squaring.
using Mat4 = std::array<std::array<std::complex<long double>, 4>, 4>;
Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int l = 0; l < 4; ++l) c[i][j] += a[i][l] * b[l][j];
  return c;
}
std::array<cplx, 4> expm_reference(const DustyWave& w, const mote::exact::DustyWaveAmplitudes& q0, double t) {
  using CL = std::complex<long double>;
  const long double K = w.K, rg = w.rho_g0, rd = w.rho_d0, k = w.wavenumber, c2 = (long double)w.cs * w.cs;
  const CL I(0.0L, 1.0L);
  Mat4 M{};  // order (v_g, v_d, rho_g, rho_d)
  M[0][0] = -K / rg; M[0][1] = K / rg; M[0][2] = -I * k * c2 / rg;
  M[1][0] = K / rd;  M[1][1] = -K / rd;
  M[2][0] = -I * k * rg;
  M[3][1] = -I * k * rd;
  long double nrm = 0.0L;
  for (auto& row : M) {
    long double r = 0.0L;
    for (auto& x : row) r += std::abs(x);
    nrm = std::max(nrm, r);
  }
  int sq = 0;
  long double scale = (long double)t;
  while (nrm * std::fabs(scale) > 0.25L) { scale *= 0.5L; ++sq; }
  Mat4 A{}, E{}, term{};
  for (int i = 0; i < 4; ++i) for (int j = 0; j < 4; ++j) A[i][j] = M[i][j] * scale;
  for (int i = 0; i < 4; ++i) { E[i][i] = 1.0L; term[i][i] = 1.0L; }
  for (int n = 1; n <= 30; ++n) {
    term = mul(term, A);
    for (int i = 0; i < 4; ++i) for (int j = 0; j < 4; ++j) term[i][j] /= (long double)n;
    for (int i = 0; i < 4; ++i) for (int j = 0; j < 4; ++j) E[i][j] += term[i][j];
  }
  for (int s = 0; s < sq; ++s) E = mul(E, E);
  const std::array<CL, 4> v{CL(q0.v_g), CL(q0.v_d), CL(q0.rho_g), CL(q0.rho_d)};
  std::array<cplx, 4> out{};
  for (int i = 0; i < 4; ++i) {
    CL s = 0.0L;
    for (int j = 0; j < 4; ++j) s += E[i][j] * v[j];
    out[i] = cplx((double)s.real(), (double)s.imag());
  }
  return out;
}

TEST(DustyWave, StiffDragMatchesMatrixExponential) {
  for (double K : {1.0, 1000.0, 1e6}) {
    const DustyWave w = make_wave(K);
    const auto sol = mote::exact::solve_dustywave(w);
    for (double t : {1e-7, 1e-4, 0.01, 0.3, 1.0}) {
      const auto q = sol.amplitudes(t);
      const auto r = expm_reference(w, sol.initial, t);
      const std::array<cplx, 4> got{q.v_g, q.v_d, q.rho_g, q.rho_d};
      for (int i = 0; i < 4; ++i)
        EXPECT_LE(std::abs(got[i] - r[i]), 1e-10 * (1.0 + std::abs(r[i]))) << "K=" << K << " t=" << t << " f=" << i;
    }
  }
}

TEST(DustyWave, StrongCouplingLimitIsReducedSoundSpeed) {
  DustyWave w = make_wave(1e6);
  const double ct = w.cs / std::sqrt(1.0 + w.rho_d0 / w.rho_g0);
  const auto s = mote::exact::dustywave_dispersion_roots(w.rho_g0, w.rho_d0, w.cs, w.K, w.wavenumber);
  EXPECT_NEAR(s[1].imag() / (w.wavenumber * ct), 1.0, 1e-6);
  EXPECT_NEAR(s[2].imag() / (w.wavenumber * ct), -1.0, 1e-6);
  const double ts = w.rho_g0 * w.rho_d0 / (w.K * (w.rho_g0 + w.rho_d0));
  EXPECT_LT(s[1].real(), 0.0);
  EXPECT_LT(-s[1].real(), 10.0 * ts * w.wavenumber * w.wavenumber * w.cs * w.cs);
  EXPECT_NEAR(s[0].real() / (-w.K * (1.0 / w.rho_g0 + 1.0 / w.rho_d0)), 1.0, 1e-4);  // relative-velocity decay
  // A coupled standing wave (v_g = v_d, drho_d/rho_d0 = drho_g/rho_g0) follows the one-fluid wave.
  w.amp_vg = w.amp_vd = 0.0;
  w.amp_rhog = 1e-4;
  w.amp_rhod = 1e-4 * w.rho_d0 / w.rho_g0;
  w.phase = pi / 2;  // cos kx
  const auto sol = mote::exact::solve_dustywave(w);
  const double k = w.wavenumber;
  for (double t : {0.1, 0.5}) {
    for (double x : {0.1, 0.4}) {
      const DustyWaveState q = sol.sample(x, t);
      EXPECT_NEAR(q.drho_g, 1e-4 * std::cos(k * x) * std::cos(k * ct * t), 1e-8);
      EXPECT_NEAR(q.v_g, 1e-4 * ct / w.rho_g0 * std::sin(k * x) * std::sin(k * ct * t), 1e-8);
      EXPECT_NEAR(q.v_d, q.v_g, 1e-9);
    }
  }
}

TEST(DustyWave, BenitezLlambayEigenvalue) {
  // BL19 single species: rho_g0 = 1, dust-to-gas eps = rho_d0 = 2.24, t_s = rho_d0/K = 0.4, cs = 1,
  // k = 2 pi; their perturbations go as exp(-omega t), so s = -omega.
  const double eps = 2.24, ts = 0.4, k = 2.0 * pi;
  const auto s = mote::exact::dustywave_dispersion_roots(1.0, eps, 1.0, eps / ts, k);
  const cplx omega_ref(1.915896, -4.410541);
  EXPECT_LE(std::abs(s[1] + omega_ref), 1e-5) << s[1];
  // Their eigenvector, normalised to drho_g = 1 (multigrain dustywave setup).
  DustyWave w;
  w.rho_g0 = 1.0;
  w.rho_d0 = eps;
  w.K = eps / ts;
  const auto sol = mote::exact::solve_dustywave(w);
  const auto& e = sol.modes[1].eigenvector;
  EXPECT_LE(std::abs(e.v_g / e.rho_g - cplx(-0.701960, -0.304924)), 2e-6);
  EXPECT_LE(std::abs(e.v_d / e.rho_g - cplx(-0.221645, 0.368534)), 2e-6);
  EXPECT_LE(std::abs(e.rho_d / e.rho_g - cplx(0.165251, -1.247801)), 2e-6);
}

TEST(DustyWave, KineticEnergyMatchesQuadrature) {
  for (double K : {0.0, 1.0, 100.0}) {
    DustyWave w = make_wave(K);
    w.wavenumber = 4.0 * pi;  // wavelength 1/2
    const auto sol = mote::exact::solve_dustywave(w);
    const double lambda = 2.0 * pi / w.wavenumber;
    for (double t : {0.0, 0.2, 1.5}) {
      const int n = 64;  // periodic trapezoid rule: exact for the quadratic in sin/cos
      double eg = 0.0, ed = 0.0;
      for (int i = 0; i < n; ++i) {
        const DustyWaveState q = sol.sample(lambda * i / n, t);
        eg += 0.5 * w.rho_g0 * q.v_g * q.v_g * lambda / n;
        ed += 0.5 * w.rho_d0 * q.v_d * q.v_d * lambda / n;
      }
      const auto e = sol.kinetic_energy(t);
      EXPECT_NEAR(e.gas, eg, 1e-13);
      EXPECT_NEAR(e.dust, ed, 1e-13);
      EXPECT_NEAR(e.total, eg + ed, 1e-13);
    }
  }
  // Energy budget: d/dt [kinetic + int cs^2 drho_g^2/(2 rho_g0) dx] = -K int (v_g - v_d)^2 dx.
  for (double K : {0.0, 1.0, 100.0}) {
    const DustyWave w = make_wave(K);
    const auto sol = mote::exact::solve_dustywave(w);
    const double lambda = 2.0 * pi / w.wavenumber;
    auto energy = [&](double t) {
      const auto q = sol.amplitudes(t);
      return sol.kinetic_energy(t).total + 0.25 * lambda * w.cs * w.cs * std::norm(q.rho_g) / w.rho_g0;
    };
    for (double t : {0.0, 0.1, 1.0}) {
      const auto q = sol.amplitudes(t);
      const double dissipation = 0.5 * lambda * K * std::norm(q.v_g - q.v_d);
      EXPECT_NEAR(d8(energy, t, 1e-4), -dissipation, 1e-9 * (1.0 + dissipation)) << "K=" << K << " t=" << t;
    }
  }
}

TEST(DustyWave, ComplexInitialDataAndErrors) {
  DustyWave w = make_wave(3.0);
  const mote::exact::DustyWaveAmplitudes a{cplx(0.2, -0.1), cplx(0.0, 0.4), cplx(-0.3, 0.0), cplx(0.1, 0.1)};
  const auto sol = mote::exact::solve_dustywave(w, a);
  const double k = w.wavenumber, x = 0.17;
  const DustyWaveState q = sol.sample(x, 0.0);
  EXPECT_NEAR(q.v_g, 0.2 * std::cos(k * x) + 0.1 * std::sin(k * x), 1e-13);
  EXPECT_NEAR(q.v_d, -0.4 * std::sin(k * x), 1e-13);
  EXPECT_NEAR(q.drho_d, 0.1 * std::cos(k * x) - 0.1 * std::sin(k * x), 1e-13);
  w.K = -1.0;
  EXPECT_THROW(mote::exact::solve_dustywave(w), std::domain_error);
  w.K = 1.0;
  w.cs = 0.0;
  EXPECT_THROW(mote::exact::solve_dustywave(w), std::domain_error);
}

// ------------------------------------------------------------------------------ DUSTYDIFFUSE ----

double d4(const std::function<double(double)>& f, double x, double h) {
  return (8.0 * (f(x + h) - f(x - h)) - (f(x + 2 * h) - f(x - 2 * h))) / (12.0 * h);
}

TEST(DustyDiffuse, SatisfiesPorousMediumEquation) {
  for (int d : {1, 2, 3}) {
    mote::exact::DustyDiffuse p;
    p.dim = d;
    const double eta = p.t_s * p.cs * p.cs;
    for (double t : {0.05, 0.5, 3.0, 10.0}) {
      const double R = mote::exact::dustydiffuse_support_radius(p, t);
      for (double fr : {0.1, 0.35, 0.6, 0.85}) {
        const double r = fr * R;
        auto eps_t = [&](double tt) { return mote::exact::dustydiffuse_epsilon(p, r, tt); };
        auto flux = [&](double rr) {
          auto e = [&](double q) { return mote::exact::dustydiffuse_epsilon(p, q, t); };
          return std::pow(rr, d - 1) * eta * e(rr) * d4(e, rr, 1e-3 * R);
        };
        const double lhs = d4(eps_t, t, 1e-3);
        const double rhs = d4(flux, r, 1e-3 * R) / std::pow(r, d - 1);
        EXPECT_NEAR(lhs, rhs, 1e-6 * std::fabs(rhs) + 1e-12) << "d=" << d << " t=" << t << " r/R=" << fr;
      }
    }
  }
}

TEST(DustyDiffuse, InitialProfileAndConservation) {
  for (int d : {1, 2, 3}) {
    mote::exact::DustyDiffuse p;
    p.dim = d;
    EXPECT_NEAR(mote::exact::dustydiffuse_support_radius(p, 0.0), p.r_c, 1e-15);
    for (double r : {0.0, 0.1, 0.2, 0.3})
      EXPECT_NEAR(mote::exact::dustydiffuse_epsilon(p, r, 0.0), std::max(0.0, p.eps0 * (1.0 - r * r / (p.r_c * p.r_c))),
                  1e-15);
    const double omega = d == 1 ? 2.0 : d == 2 ? 2.0 * pi : 4.0 * pi;
    // 4-point Gauss-Legendre on 16 panels of [0, R] (eps r^(d-1) is a polynomial there).
    const double xg[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    const double wg[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    double m0 = 0.0;
    for (double t : {0.0, 0.7, 4.0, 10.0}) {
      const double R = mote::exact::dustydiffuse_support_radius(p, t);
      double m = 0.0;
      const int panels = 16;
      for (int i = 0; i < panels; ++i) {
        const double a = R * i / panels, h = R / panels;
        for (int g = 0; g < 4; ++g) {
          const double r = a + 0.5 * h * (1.0 + xg[g]);
          m += 0.5 * h * wg[g] * omega * std::pow(r, d - 1) * mote::exact::dustydiffuse_epsilon(p, r, t);
        }
      }
      if (t == 0.0) m0 = m;
      EXPECT_NEAR(m, m0, 1e-13 * m0) << "d=" << d << " t=" << t;
      EXPECT_NEAR(mote::exact::dustydiffuse_total(p, t), m, 1e-13 * m0) << "d=" << d;
      EXPECT_EQ(mote::exact::dustydiffuse_epsilon(p, 1.001 * R, t), 0.0);
    }
  }
}

TEST(DustyDiffuse, ThreeDimensionalFormOfPhysicsNotes) {
  mote::exact::DustyDiffuse p;  // eps0 = 0.1, r_c = 0.25, t_s = 0.1, cs = 1, d = 3
  const double eta = p.t_s * p.cs * p.cs, B = p.r_c * p.r_c / p.eps0, A = p.eps0 * std::pow(B, 0.6);
  for (double t : {0.0, 1.0, 10.0})
    for (double r : {0.0, 0.15, 0.3}) {
      const double T = B + 10.0 * eta * t;
      EXPECT_NEAR(mote::exact::dustydiffuse_epsilon(p, r, t), std::max(A * std::pow(T, -0.6) - r * r / T, 0.0), 1e-15);
    }
  p.dim = 4;
  EXPECT_THROW(mote::exact::dustydiffuse_epsilon(p, 0.0, 0.0), std::domain_error);
}

// -------------------------------------------------------------------------------- DUSTYSHOCK ----

TEST(DustyShock, CoupledAdiabaticIsMixtureRiemannProblem) {
  const double gamma = 5.0 / 3.0;
  const State gl{1.0, 0.0, 1.0}, gr{0.125, 0.0, 0.1};
  const auto s = mote::exact::solve_dustyshock_coupled_adiabatic(gl, gr, 1.0, 0.125, gamma);
  const auto m = mote::exact::solve_riemann_adiabatic({2.0, 0.0, 1.0}, {0.25, 0.0, 0.1}, gamma);
  EXPECT_NEAR(s.riemann.p_star, m.p_star, 1e-14);
  // Left rarefaction head at the reduced sound speed c_s/sqrt(1 + d2g) = sqrt(gamma P/rho_g)/sqrt(2).
  EXPECT_NEAR(s.riemann.left_head_speed, -std::sqrt(gamma * gl.P / gl.rho) / std::sqrt(2.0), 1e-14);
  for (double x : {-0.4, -0.1, 0.05, 0.2, 0.3, 0.45}) {
    const auto q = s.sample(x, 0.2);
    const State r = m.sample(x, 0.2);
    EXPECT_NEAR(q.rho_g, 0.5 * r.rho, 1e-14);
    EXPECT_NEAR(q.rho_d, 0.5 * r.rho, 1e-14);
    EXPECT_EQ(q.v_g, q.v_d);
    EXPECT_NEAR(q.v_g, r.v, 1e-14);
    EXPECT_NEAR(q.P, r.P, 1e-14);
  }
  EXPECT_THROW(mote::exact::solve_dustyshock_coupled_adiabatic(gl, gr, 0.125, 0.125, gamma), std::domain_error);
}

TEST(DustyShock, CoupledIsothermalUsesReducedSoundSpeed) {
  const double cs = 1.0;
  const State gl{1.0, 0.0, 1.0}, gr{0.125, 0.0, 0.125};
  const auto s = mote::exact::solve_dustyshock_coupled_isothermal(gl, gr, 3.0, 0.375, cs);  // d2g = 3
  EXPECT_NEAR(s.riemann.left_head_speed, -cs / 2.0, 1e-14);
  for (double x : {-0.3, 0.0, 0.1, 0.3}) {
    const auto q = s.sample(x, 0.2);
    EXPECT_NEAR(q.rho_d, 3.0 * q.rho_g, 1e-13);
    EXPECT_NEAR(q.P, cs * cs * q.rho_g, 1e-13);  // the gas pressure of the isothermal gas
  }
}

TEST(DustyShock, DecoupledIsGasSodWithStillDust) {
  const double gamma = 5.0 / 3.0;
  const State gl{1.0, 0.0, 1.0}, gr{0.125, 0.0, 0.1};
  const auto s = mote::exact::solve_dustyshock_decoupled_adiabatic(gl, gr, 0.125, 0.125, gamma);
  const auto g = mote::exact::solve_riemann_adiabatic(gl, gr, gamma);
  for (double x : {-0.4, -0.1, 0.05, 0.2, 0.3, 0.45}) {
    const auto q = s.sample(x, 0.2);
    const State r = g.sample(x, 0.2);
    EXPECT_EQ(q.rho_g, r.rho);
    EXPECT_EQ(q.v_g, r.v);
    EXPECT_EQ(q.P, r.P);
    EXPECT_EQ(q.rho_d, 0.125);
    EXPECT_EQ(q.v_d, 0.0);
  }
  const auto step = mote::exact::solve_dustyshock_decoupled_isothermal(gl, gr, 1.0, 0.5, 1.0);
  EXPECT_EQ(step.sample(-0.01, 0.2).rho_d, 1.0);
  EXPECT_EQ(step.sample(0.01, 0.2).rho_d, 0.5);
}

}  // namespace
