// Unit test of the two-fluid drag loop (physics/dust/two_fluid.hpp) on every execution space: the
// accelerations, drag heating and smallest pair stopping time of a random 3D gas-dust mixture
// against a direct O(N^2) sum written from PHYSICS.md section 2, for the scalar path (arrays) and
// the SIMD path (the force loop's packed records), with gas ordered before dust as the solver
// orders them and without that ordering; constant t_s, constant K and Epstein with Kwok.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "harness.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/parallel.hpp"
#include "mote/physics/dust/two_fluid.hpp"
#include "mote/physics/hydro/force.hpp"

namespace mote {
namespace {

class DragTest : public test::EverySpace {};

struct Mixture {
  static constexpr int D = 3;
  std::size_t n = 0;
  test::Positions<D> p;
  std::vector<Real> v[D], m, h, rho, omega, P, cs, rad;
  std::vector<std::int8_t> type;
};

// ng gas then nd dust particles (ordered = true) or interleaved, uniform in the periodic unit box,
// with random velocities, masses, h, rho and c_s.
Mixture make_mixture(std::size_t ng, std::size_t nd, bool ordered, std::uint64_t seed) {
  Mixture mx;
  mx.n = ng + nd;
  const Box<3> box = test::cube_box<3>(1.0, true);
  mx.p = test::random_positions<3>(mx.n, box, seed);
  std::mt19937_64 rng(seed + 1);
  for (auto& c : mx.v) c.resize(mx.n);
  for (auto* f : {&mx.m, &mx.h, &mx.rho, &mx.omega, &mx.P, &mx.cs, &mx.rad}) f->resize(mx.n);
  mx.type.resize(mx.n);
  for (std::size_t i = 0; i < mx.n; ++i) {
    // interleaved: three gas in every five (the 300 + 200 of the test)
    const bool gas = ordered ? i < ng : (i % 5 < 3);
    mx.type[i] = gas ? 1 : 7;
    for (int d = 0; d < 3; ++d) mx.v[d][i] = test::uniform(rng, -0.5, 0.5);
    mx.m[i] = test::uniform(rng, 0.8, 1.2) / Real(mx.n);
    mx.h[i] = test::uniform(rng, 0.11, 0.15);
    mx.rho[i] = test::uniform(rng, 0.7, 1.3);
    mx.omega[i] = 1;
    mx.P[i] = mx.rho[i];
    mx.cs[i] = test::uniform(rng, 0.8, 1.2);
    mx.rad[i] = Real(3) * mx.h[i] * Real(1.1);  // M6 support with a skin
  }
  return mx;
}

struct DragOut {
  std::vector<Real> a[3], heat, tsmin;
};

DragOut brute_force(const Mixture& mx, const DustParams& dp, Real sigma_d) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  DragOut o;
  for (auto& c : o.a) c.assign(mx.n, 0);
  o.heat.assign(mx.n, 0);
  o.tsmin.assign(mx.n, std::numeric_limits<Real>::max());
  for (std::size_t a = 0; a < mx.n; ++a)
    for (std::size_t b = 0; b < mx.n; ++b) {
      if (b == a || (mx.type[a] == 1) == (mx.type[b] == 1)) continue;
      const std::size_t g = mx.type[a] == 1 ? a : b, d_ = mx.type[a] == 1 ? b : a;
      double dx[3], r2 = 0, vr = 0, dv2 = 0;
      for (int d = 0; d < 3; ++d) {
        dx[d] = box.wrap_dx(d, mx.p.x[d][a] - mx.p.x[d][b]);
        r2 += dx[d] * dx[d];
      }
      const double hg = mx.h[g], r = std::sqrt(r2), q = r / hg;
      if (q >= M6Kernel::radius) continue;
      for (int d = 0; d < 3; ++d) {
        const double dvd = mx.v[d][a] - mx.v[d][b];
        vr += dvd * dx[d] / r;
        dv2 += dvd * dvd;
      }
      const double Dk = sigma_d / (hg * hg * hg) * q * q * double(M6Kernel::f(Real(q)));
      const double rhomix = double(mx.rho[g]) + mx.rho[d_];
      const double ts = dust::stopping_time(dp, Real(rhomix), Real(mx.rho[d_] / rhomix), mx.cs[g], Real(std::sqrt(dv2)));
      const double coef = 3 * mx.m[b] * Dk / (rhomix * ts);
      for (int d = 0; d < 3; ++d) o.a[d][a] -= Real(coef * vr * dx[d] / r);
      if (mx.type[a] == 1) o.heat[a] += Real(coef * vr * vr);
      o.tsmin[a] = std::min(o.tsmin[a], Real(ts));
    }
  return o;
}

DragOut run_functor(const ExecutionSpace& ex, const Mixture& mx, const DustParams& dp, Real sigma_d, bool simd,
                    LocalIndex ngas) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  NeighbourList<3> list;
  const auto xp = mx.p.ptrs();
  list.build(ex, xp.data(), mx.rad.data(), mx.n, box);
  DragOut o;
  for (auto& c : o.a) c.assign(mx.n, 0);
  o.heat.assign(mx.n, 0);
  o.tsmin.assign(mx.n, 0);
  std::vector<Real> rec;
  TwoFluidDragFunctor<3, M6Kernel> fn;
  for (int d = 0; d < 3; ++d) {
    fn.x[d] = mx.p.x[d].data();
    fn.v[d] = mx.v[d].data();
    fn.acc[d] = o.a[d].data();
  }
  fn.m = mx.m.data();
  fn.h = mx.h.data();
  fn.rho = mx.rho.data();
  fn.cs = mx.cs.data();
  fn.type = mx.type.data();
  fn.ngas = ngas;
  fn.off = list.offsets();
  fn.nbr = list.indices();
  fn.box = box;
  fn.dust = dp;
  fn.sigma_d = sigma_d;
  fn.dudt = o.heat.data();
  fn.tsmin = o.tsmin.data();
#if MOTE_HAVE_SIMD
  if (simd) {
    HydroForceFunctor<3, M6Kernel, DustTerms::None> pk;
    for (int d = 0; d < 3; ++d) {
      pk.x[d] = mx.p.x[d].data();
      pk.v[d] = mx.v[d].data();
    }
    pk.m = mx.m.data();
    pk.h = mx.h.data();
    pk.rho = mx.rho.data();
    pk.omega = mx.omega.data();
    pk.P = mx.P.data();
    pk.cs = mx.cs.data();
    pk.u = nullptr;
    pk.alpha = nullptr;
    pk.alpha_const = 1;
    pk.type = mx.type.data();
    rec.resize(mx.n * pk.stride);
    for (std::size_t a = 0; a < mx.n; ++a) pk.pack(a, rec.data());
    fn.rec = rec.data();
  }
#else
  (void)simd;
#endif
  parallel_for(ex, "dust::drag", mx.n, fn);
  return o;
}

TEST_P(DragTest, MatchesBruteForceSum) {
  DustParams lin_ts, lin_k, eps;
  lin_ts.drag = DragLaw::ConstantTs;
  lin_ts.ts = Real(0.05);
  lin_k.drag = DragLaw::ConstantK;
  lin_k.K = 7;
  eps.drag = DragLaw::Epstein;
  eps.grain_size = Real(0.03);
  eps.grain_density = 3;
  eps.kwok = true;
  const Real sigma_d = Real(double_hump_norm<M6Kernel>(3));
  for (bool ordered : {true, false})
    for (const DustParams* dp : {&lin_ts, &lin_k, &eps})
      for (bool simd : {false, true}) {
        const Mixture mx = make_mixture(300, 200, ordered, 5);
        const DragOut ref = brute_force(mx, *dp, sigma_d);
        const DragOut got = run_functor(ex, mx, *dp, sigma_d, simd, ordered ? LocalIndex(300) : LocalIndex(0));
        double scale = 0, worst = 0, worst_heat = 0, heat_scale = 0;
        const double tol = test::by_precision(1e-12, 1e-5);  // float: measured <= 3.7e-7
        for (std::size_t a = 0; a < mx.n; ++a)
          for (int d = 0; d < 3; ++d) scale = std::max(scale, std::fabs(double(ref.a[d][a])));
        for (std::size_t a = 0; a < mx.n; ++a) heat_scale = std::max(heat_scale, double(ref.heat[a]));
        for (std::size_t a = 0; a < mx.n; ++a) {
          for (int d = 0; d < 3; ++d) worst = std::max(worst, std::fabs(double(got.a[d][a]) - ref.a[d][a]));
          worst_heat = std::max(worst_heat, std::fabs(double(got.heat[a]) - ref.heat[a]));
          ASSERT_NEAR(got.tsmin[a], ref.tsmin[a], tol * std::fabs(ref.tsmin[a])) << "particle " << a;
        }
        ASSERT_GT(scale, 0);
        EXPECT_LT(worst, tol * scale) << "law " << int(dp->drag) << (simd ? " simd" : " scalar")
                                        << (ordered ? " ordered" : " interleaved");
        EXPECT_LT(worst_heat, tol * heat_scale) << "law " << int(dp->drag) << (simd ? " simd" : " scalar");
      }
}

MOTE_INSTANTIATE_EVERY_SPACE(DragTest);

}  // namespace
}  // namespace mote
