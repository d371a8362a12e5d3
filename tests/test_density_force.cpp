// Unit tests of the hydro density and force loops (physics/hydro/{density,force}.hpp through
// make_solver) on every execution space: density on a uniform lattice; rho, Omega, acceleration,
// du/dt and v_sig against a direct O(N^2) sum written from PHYSICS.md 1.2-1.3 at tiny sizes with
// perturbed positions, random velocities and energies and varied masses; momentum and energy
// conservation of the pairwise terms; and bit-identical results on every space.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "harness.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/solver.hpp"

namespace mote {
namespace {

// One small hydro set-up: np^D lattice in [0,1]^D, displaced by up to `jitter` spacings.
struct Case {
  std::string name;
  int dim = 3;
  KernelType kernel = KernelType::M4;
  double hfact = 1.2;
  int np = 8;
  bool periodic[3] = {true, true, true};
  Eos eos = Eos::Adiabatic;
  double jitter = 0.2;     // position perturbation (fraction of the spacing)
  double vamp = 0.4;       // velocity amplitude
  double mvar = 0.3;       // relative mass spread
  std::uint64_t seed = 1;
};

SolverConfig config_of(const Case& c) {
  SolverConfig cfg;
  cfg.hydro.dim = c.dim;
  cfg.hydro.kernel = c.kernel;
  cfg.hydro.hfact = Real(c.hfact);
  cfg.hydro.eos = c.eos;
  cfg.hydro.gamma = Real(5) / 3;
  cfg.hydro.cs0 = 1;
  cfg.hydro.alpha = 1;
  cfg.hydro.beta = 2;
  cfg.hydro.alpha_u = 1;
  cfg.hydro.visc_switch = ViscositySwitch::None;
  for (int d = 0; d < c.dim; ++d) {
    cfg.box_lo.push_back(0.0);
    cfg.box_hi.push_back(1.0);
    cfg.periodic.push_back(c.periodic[d]);
  }
  return cfg;
}

// Builds the solver on `ex` and fills it with the case's particles (same for every space).
template <int D>
std::unique_ptr<Solver> make_case(const Case& c, const ExecutionSpace& ex) {
  auto s = make_solver(config_of(c), ex);
  Box<D> box;
  for (int d = 0; d < D; ++d) {
    box.lo[d] = 0;
    box.hi[d] = 1;
    box.periodic[d] = c.periodic[d];
  }
  const test::Positions<D> lat = test::lattice<D>(c.np, box);
  const std::size_t n = lat.size();
  const double dx = 1.0 / c.np;
  std::mt19937_64 rng(c.seed);
  ParticleSet& ps = s->particles();
  const HydroFields& f = s->fields();
  ps.resize(n);
  const double m0 = 1.0 / double(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps.id[i] = static_cast<std::int64_t>(i);
    for (int d = 0; d < D; ++d) {
      double x = lat.x[d][i] + c.jitter * dx * test::uniform(rng, -1, 1);
      if (c.periodic[d]) x -= std::floor(x);
      ps.data(f.x, d)[i] = Real(x);
      ps.data(f.v, d)[i] = test::uniform(rng, -c.vamp, c.vamp);
    }
    ps.data(f.m)[i] = Real(m0 * (1 + c.mvar * test::uniform(rng, -1, 1)));
    ps.data(f.h)[i] = Real(c.hfact * dx * test::uniform(rng, 0.8, 1.25));  // a rough first guess
    if (f.u.valid()) ps.data(f.u)[i] = test::uniform(rng, 0.5, 1.5);
  }
  return s;
}

std::unique_ptr<Solver> make_case(const Case& c, const ExecutionSpace& ex) {
  switch (c.dim) {
    case 1: return make_case<1>(c, ex);
    case 2: return make_case<2>(c, ex);
    default: return make_case<3>(c, ex);
  }
}

// The solver's particle state, read back after its Morton reordering.
struct State {
  int dim = 0;
  std::vector<double> x[3], v[3], a[3];
  std::vector<double> m, h, u, rho, omega, dudt, vsig;
  std::vector<std::int64_t> id;
  std::size_t size() const { return m.size(); }
};

State read_state(Solver& s) {
  State st;
  st.dim = s.dim();
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const std::size_t n = ps.size();
  auto get = [&](FieldRef r, int comp) {
    const Real* p = ps.data(r, comp);
    return std::vector<double>(p, p + n);
  };
  for (int d = 0; d < st.dim; ++d) {
    st.x[d] = get(f.x, d);
    st.v[d] = get(f.v, d);
    st.a[d] = get(f.a, d);
  }
  st.m = get(f.m, 0);
  st.h = get(f.h, 0);
  st.rho = get(f.rho, 0);
  st.omega = get(f.omega, 0);
  st.vsig = get(f.vsig, 0);
  if (f.u.valid()) {
    st.u = get(f.u, 0);
    st.dudt = get(f.dudt, 0);
  }
  st.id = ps.id;
  return st;
}

// Direct-summation reference, from PHYSICS.md 1.2 (rho, Omega at the given h) and 1.3 (pressure
// force with grad-h terms, viscosity alpha = 1, beta = 2 for approaching pairs, conductivity
// alpha_u = 1 with v_sig^u = sqrt(|P_a - P_b|/rhobar)); rhobar = (rho_a + rho_b)/2.
struct Reference {
  std::vector<double> rho, omega, a[3], dudt, vsig;
};

template <int D, class K>
Reference brute_force(const State& s, const Case& c) {
  using KN = KernelND<K, D>;
  const std::size_t n = s.size();
  const double R = K::radius, gamma = 5.0 / 3.0, cs0 = 1.0, alpha = 1, beta = 2, alpha_u = 1;
  const bool adiabatic = c.eos == Eos::Adiabatic;
  auto sep = [&](std::size_t a, std::size_t b, double* dx) {
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      double t = s.x[d][a] - s.x[d][b];
      if (c.periodic[d]) {  // minimum image in [0,1)
        if (t > 0.5) t -= 1;
        else if (t < -0.5) t += 1;
      }
      dx[d] = t;
      r2 += t * t;
    }
    return std::sqrt(r2);
  };
  Reference ref;
  ref.rho.assign(n, 0);
  ref.omega.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    double rho = 0, dwdh = 0, dx[3];
    const Real hinv = Real(1 / s.h[a]);
    for (std::size_t b = 0; b < n; ++b) {  // includes the self term b = a
      const double r = sep(a, b, dx);
      rho += s.m[b] * KN::w(Real(r), hinv);
      dwdh += s.m[b] * KN::dwdh(Real(r), hinv);
    }
    ref.rho[a] = rho;
    // Omega = 1 - (dh/drho) sum m dW/dh, dh/drho = -h/(d rho)
    ref.omega[a] = 1 + s.h[a] / (D * rho) * dwdh;
  }
  std::vector<double> P(n), cs(n);
  for (std::size_t a = 0; a < n; ++a) {
    if (adiabatic) {
      P[a] = (gamma - 1) * ref.rho[a] * s.u[a];
      cs[a] = std::sqrt(gamma * P[a] / ref.rho[a]);
    } else {
      P[a] = cs0 * cs0 * ref.rho[a];
      cs[a] = cs0;
    }
  }
  for (int d = 0; d < D; ++d) ref.a[d].assign(n, 0);
  ref.dudt.assign(n, 0);
  ref.vsig.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    const double qa = P[a] / (ref.omega[a] * ref.rho[a] * ref.rho[a]);
    double acc[3] = {0, 0, 0}, du_p = 0, du_visc = 0, du_cond = 0, vsigmax = cs[a];
    for (std::size_t b = 0; b < n; ++b) {
      if (b == a) continue;
      double dx[3];
      const double r = sep(a, b, dx);
      if (r >= R * std::max(s.h[a], s.h[b])) continue;
      double rhat[3], vdotr = 0;
      for (int d = 0; d < D; ++d) {
        rhat[d] = dx[d] / r;
        vdotr += (s.v[d][a] - s.v[d][b]) * rhat[d];
      }
      const double Fa = KN::grad(Real(r), Real(1 / s.h[a]));  // dW/dr at h_a (0 beyond support)
      const double Fb = KN::grad(Real(r), Real(1 / s.h[b]));
      const double qb = P[b] / (ref.omega[b] * ref.rho[b] * ref.rho[b]);
      const double mb = s.m[b];
      // dv_a/dt = -sum_b m_b [P_a/(Om_a rho_a^2) F_a + P_b/(Om_b rho_b^2) F_b] rhat
      double fr = -mb * (qa * Fa + qb * Fb);
      // du_a/dt = P_a/(Om_a rho_a^2) sum_b m_b v_ab . grad_a W_ab(h_a)
      du_p += mb * vdotr * Fa;
      const double Fbar = 0.5 * (Fa + Fb), rhobar = 0.5 * (ref.rho[a] + ref.rho[b]);
      if (vdotr < 0) {
        const double vsig = 0.5 * (cs[a] + cs[b] - beta * vdotr);
        fr += mb * alpha * vsig * vdotr / rhobar * Fbar;
        du_visc -= mb * alpha * vsig / (2 * rhobar) * vdotr * vdotr * Fbar;
      }
      if (adiabatic) {
        const double vsigu = std::sqrt(std::fabs(P[a] - P[b]) / rhobar);
        du_cond += mb * alpha_u * vsigu * (s.u[a] - s.u[b]) / rhobar * Fbar;
      }
      for (int d = 0; d < D; ++d) acc[d] += fr * rhat[d];
      vsigmax = std::max(vsigmax, 0.5 * (cs[a] + cs[b] + beta * std::fabs(vdotr)));
    }
    for (int d = 0; d < D; ++d) ref.a[d][a] = acc[d];
    ref.dudt[a] = qa * du_p + du_visc + du_cond;
    ref.vsig[a] = vsigmax;
  }
  return ref;
}

Reference brute_force(const State& s, const Case& c) {
  return visit_kernel(c.kernel, [&](auto kern) {
    using K = decltype(kern);
    switch (c.dim) {
      case 1: return brute_force<1, K>(s, c);
      case 2: return brute_force<2, K>(s, c);
      default: return brute_force<3, K>(s, c);
    }
  });
}

// max |a - b| / max |b|.
double rel_err(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double e = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) e = std::max(e, std::fabs(a[i] - b[i]));
  const double s = test::max_abs(b);
  return s > 0 ? e / s : e;
}

std::vector<Case> small_cases() {
  std::vector<Case> cs;
  {
    Case c;
    c.name = "1D periodic M6";
    c.dim = 1;
    c.kernel = KernelType::M6;
    c.np = 40;
    c.seed = 11;
    cs.push_back(c);
  }
  {
    Case c;
    c.name = "1D open M4";
    c.dim = 1;
    c.kernel = KernelType::M4;
    c.np = 32;
    c.periodic[0] = false;
    c.seed = 12;
    cs.push_back(c);
  }
  {
    Case c;
    c.name = "2D periodic-x open-y WendlandC4";
    c.dim = 2;
    c.kernel = KernelType::WendlandC4;
    c.hfact = 1.3;
    c.np = 12;
    c.periodic[1] = false;
    c.seed = 21;
    cs.push_back(c);
  }
  {
    Case c;
    c.name = "2D periodic M5 isothermal";
    c.dim = 2;
    c.kernel = KernelType::M5;
    c.np = 12;
    c.eos = Eos::Isothermal;
    c.seed = 22;
    cs.push_back(c);
  }
  {
    Case c;
    c.name = "3D periodic M4";
    c.dim = 3;
    c.kernel = KernelType::M4;
    c.np = 8;
    c.seed = 31;
    cs.push_back(c);
  }
  {
    Case c;
    c.name = "3D open WendlandC2";
    c.dim = 3;
    c.kernel = KernelType::WendlandC2;
    c.hfact = 1.3;
    c.np = 7;
    c.periodic[0] = c.periodic[1] = c.periodic[2] = false;
    c.seed = 32;
    cs.push_back(c);
  }
  return cs;
}

class DensityForceTest : public test::EverySpace {};

// (a) Uniform 16^3 periodic lattice, spacing 1/16, M4, hfact 1.2, rho0 = 1, at rest.
TEST_P(DensityForceTest, UniformLatticeDensity) {
  Case c;
  c.dim = 3;
  c.np = 16;
  c.jitter = 0;
  c.vamp = 0;
  c.mvar = 0;
  auto s = make_case<3>(c, ex);
  for (std::size_t i = 0; i < s->particles().size(); ++i) {
    s->particles().data(s->fields().u)[i] = 1;
    s->particles().data(s->fields().h)[i] = Real(1.2 / 16);  // same start: same iterations
  }
  s->initialise();
  const State st = read_state(*s);
  ASSERT_EQ(st.size(), 4096u);
  double amax = 0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    EXPECT_NEAR(st.rho[i], 1.0, 1e-3) << "particle " << st.id[i];
    EXPECT_NEAR(st.omega[i], 1.0, 3e-2) << "particle " << st.id[i];
    EXPECT_NEAR(st.rho[i], st.rho[0], test::by_precision(1e-12, 1e-6)) << "lattice symmetry, particle " << st.id[i];
    // h = hfact (m/rho)^(1/d) to the Newton-Raphson tolerance
    EXPECT_NEAR(st.h[i], 1.2 * std::cbrt(st.m[i] / st.rho[i]), 1e-5 * st.h[i]);
    for (int d = 0; d < 3; ++d) amax = std::max(amax, std::fabs(st.a[d][i]));
  }
  // uniform pressure: the forces cancel (scale P/(rho h) ~ 9; float measured 1.7e-6)
  EXPECT_LT(amax, test::by_precision(1e-10, 1e-5));
}

// (b) density and force loops against the direct O(N^2) sum.
TEST_P(DensityForceTest, MatchesBruteForceSum) {
  for (const Case& c : small_cases()) {
    SCOPED_TRACE(c.name);
    auto s = make_case(c, ex);
    s->initialise();
    const State st = read_state(*s);
    const std::size_t n = st.size();
    // the solver reordered the particles: every id still present once
    std::vector<int> seen(n, 0);
    for (std::int64_t id : st.id) {
      ASSERT_GE(id, 0);
      ASSERT_LT(std::size_t(id), n);
      ++seen[std::size_t(id)];
    }
    for (int k : seen) ASSERT_EQ(k, 1);

    const Reference ref = brute_force(st, c);
    const double tol = test::by_precision(1e-12, 1e-5);  // float: measured <= 1.1e-6 (a), 3.1e-7 (rest)
    EXPECT_LT(rel_err(st.rho, ref.rho), tol) << "rho";
    EXPECT_LT(rel_err(st.omega, ref.omega), tol) << "Omega";
    for (int d = 0; d < c.dim; ++d) EXPECT_LT(rel_err(st.a[d], ref.a[d]), tol) << "a[" << d << "]";
    std::vector<double> amag(n);
    for (std::size_t i = 0; i < n; ++i) {
      double r = 0;
      for (int d = 0; d < c.dim; ++d) r += ref.a[d][i] * ref.a[d][i];
      amag[i] = std::sqrt(r);
    }
    EXPECT_GT(test::max_abs(amag), 0.1) << "degenerate test: no forces";
    if (c.eos == Eos::Adiabatic) {
      EXPECT_LT(rel_err(st.dudt, ref.dudt), tol) << "du/dt";
      EXPECT_GT(test::max_abs(ref.dudt), 0.01) << "degenerate test: no heating";
    }
    EXPECT_LT(rel_err(st.vsig, ref.vsig), tol) << "vsigmax";
    // the converged h satisfies h = hfact (m/rho)^(1/d)
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(st.h[i], c.hfact * std::pow(st.m[i] / st.rho[i], 1.0 / c.dim), 2e-5 * st.h[i]);
  }
}

// Pairwise-antisymmetric forces: sum m a = 0; sum m (v.a + du/dt) = 0 (viscous heating balances
// the kinetic-energy loss, conductivity only moves u between particles).
TEST_P(DensityForceTest, ConservesMomentumAndEnergy) {
  for (const Case& c : small_cases()) {
    SCOPED_TRACE(c.name);
    auto s = make_case(c, ex);
    s->initialise();
    const State st = read_state(*s);
    const std::size_t n = st.size();
    const double tol = test::by_precision(1e-13, 1e-6);  // float: measured <= 4.9e-8
    for (int d = 0; d < c.dim; ++d) {
      double mom = 0, scale = 0;
      for (std::size_t i = 0; i < n; ++i) {
        mom += st.m[i] * st.a[d][i];
        scale += st.m[i] * std::fabs(st.a[d][i]);
      }
      ASSERT_GT(scale, 0);
      EXPECT_LT(std::fabs(mom), tol * scale) << "sum m a[" << d << "]";
    }
    if (c.eos == Eos::Adiabatic) {
      double de = 0, scale = 0;
      for (std::size_t i = 0; i < n; ++i) {
        double va = 0;
        for (int d = 0; d < c.dim; ++d) va += st.v[d][i] * st.a[d][i];
        de += st.m[i] * (va + st.dudt[i]);
        scale += st.m[i] * (std::fabs(va) + std::fabs(st.dudt[i]));
      }
      EXPECT_LT(std::fabs(de), tol * scale) << "dE/dt";
    }
  }
}

// (c) the same state on every space: identical bits, after initialise() and after a few steps.
TEST_P(DensityForceTest, BitIdenticalAcrossSpaces) {
  auto same = [](const std::vector<double>& a, const std::vector<double>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    std::size_t bad = 0;
    for (std::size_t i = 0; i < a.size(); ++i) bad += std::memcmp(&a[i], &b[i], sizeof(double)) != 0;
    EXPECT_EQ(bad, 0u) << what << " differs from the serial space in " << bad << " particles";
  };
  auto compare = [&](const State& a, const State& b) {
    EXPECT_EQ(a.id, b.id) << "particle order";
    for (int d = 0; d < a.dim; ++d) {
      same(a.x[d], b.x[d], "x");
      same(a.v[d], b.v[d], "v");
      same(a.a[d], b.a[d], "a");
    }
    same(a.h, b.h, "h");
    same(a.rho, b.rho, "rho");
    same(a.omega, b.omega, "omega");
    same(a.u, b.u, "u");
    same(a.dudt, b.dudt, "dudt");
    same(a.vsig, b.vsig, "vsigmax");
  };
  for (const Case& c : small_cases()) {
    SCOPED_TRACE(c.name);
    auto s = make_case(c, ex);
    auto r = make_case(c, reference());
    s->initialise();
    r->initialise();
    compare(read_state(*s), read_state(*r));
    EXPECT_EQ(s->dt(), r->dt());
    for (int k = 0; k < 3; ++k) {
      s->step();
      r->step();
    }
    compare(read_state(*s), read_state(*r));
    EXPECT_EQ(s->time(), r->time());
  }
}

// (d) A set-up that places particles outside a periodic box (periodic images, one of them more
// than a box length away) gets the same state as one that places them inside: initialise()
// maps them back. The lattice sits at dyadic cell centres, so the shifts are exact.
TEST_P(DensityForceTest, PositionsOutsideThePeriodicBoxAreWrapped) {
  Case c;
  c.dim = 3;
  c.np = 8;
  c.jitter = 0;
  c.seed = 41;
  auto s = make_case<3>(c, ex);
  auto r = make_case<3>(c, ex);
  ParticleSet& ps = s->particles();
  const HydroFields& f = s->fields();
  const double shift[3][3] = {{1, 0, 0}, {0, -1, 0}, {2, 0, -3}};
  for (std::size_t i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) ps.data(f.x, d)[i] += Real(shift[i][d]);
  ASSERT_GT(ps.data(f.x, 0)[0], Real(1));
  s->initialise();
  r->initialise();
  const State a = read_state(*s), b = read_state(*r);
  ASSERT_EQ(a.id, b.id) << "particle order";
  for (int d = 0; d < 3; ++d) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_GE(a.x[d][i], 0.0) << "particle " << a.id[i];
      ASSERT_LT(a.x[d][i], 1.0) << "particle " << a.id[i];
    }
    EXPECT_EQ(a.x[d], b.x[d]);
    EXPECT_EQ(a.a[d], b.a[d]);
  }
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.dudt, b.dudt);
}

MOTE_INSTANTIATE_EVERY_SPACE(DensityForceTest);

}  // namespace
}  // namespace mote
