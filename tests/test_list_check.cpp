// The relative check of a cached neighbour list (physics/step_loops.hpp: CellDisplacementBox,
// RelativeListSlack), on every execution space, in 1D/2D/3D, periodic and open boxes, with varied
// smoothing lengths. Particles are moved from their build positions by a bulk translation, a
// smooth shear/rotation and a random jitter. Asserted against brute force over all pairs:
//  (1) the bound of each particle a is at least |dx_a - dx_b| for every b now within rlist_a;
//  (2) every b now within rlist_a - bound_a of a (the radius the density iteration may grow R h
//      to) is in a's list built at the old positions;
//  (3) where every particle passes the check (R h + bound <= rlist), the list holds every pair now
//      within R max(h_a, h_b), and the absolute check (|dx_a| + max |dx|) would have rebuilt: the
//      bulk motion does not use up the skin.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "harness.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/parallel.hpp"
#include "mote/physics/step_loops.hpp"

namespace mote {
namespace {

class ListCheckTest : public test::EverySpace {
 protected:
  struct Outcome {
    double worst_slack = 0;     // max over particles of R h + bound - rlist
    double worst_absolute = 0;  // the same with the absolute bound |dx_a| + max |dx|
    std::size_t missing = 0;    // pairs now in range but not in the list
    std::size_t violations = 0; // pairs whose |dx_a - dx_b| exceeds a bound
    int wmax = 1;               // the widest block of cells the bound united
  };

  // n particles in the box; h varies by a factor 2; the list is built with radius R h (1 + skin);
  // then every particle moves by bulk + amp * (smooth field) + jitter * (random).
  template <int D>
  Outcome run(const Box<D>& box, std::size_t n, Real bulk, Real amp, Real jitter, std::uint64_t seed,
              Real hratio = 2, Real fling = 0) {
    const test::Positions<D> pb = test::random_positions<D>(n, box, seed);
    std::mt19937_64 rng(seed + 1);
    Real vol = 1;
    for (int d = 0; d < D; ++d) vol *= box.length(d);
    const Real R = 2, skin = Real(0.2);
    const Real h0 = Real(0.6) * std::pow(vol / Real(n), Real(1) / D) * (D == 1 ? 4 : (D == 2 ? 2 : 1.6));
    std::vector<Real> h(n), rl(n);
    for (std::size_t i = 0; i < n; ++i) {
      h[i] = h0 * test::uniform(rng, 0.75, 0.75 * hratio);
      rl[i] = R * h[i] * (1 + skin);
    }
    const auto xbp = pb.ptrs();
    NeighbourList<D> list;
    list.build(ex, xbp.data(), rl.data(), n, box);

    // the move: bulk along (1, 1, 1), a shear/rotation periodic in the box, and jitter
    test::Positions<D> p = pb;
    std::vector<Real> dxs[D];
    for (int d = 0; d < D; ++d) dxs[d].resize(n);
    const Real two_pi = Real(6.283185307179586);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < D; ++d) {
        const int e = (d + 1) % D;
        const Real s = std::sin(two_pi * (pb.x[e][i] - box.lo[e]) / box.length(e));
        Real dx = bulk + amp * s * box.length(d) + jitter * h0 * test::uniform(rng, -1, 1);
        if (i == 0 && d == 0) dx += fling;  // particle 0 thrown far along dimension 0
        Real x = pb.x[d][i] + dx;
        if (box.periodic[d]) x = box.wrap_x(d, x);
        p.x[d][i] = x;
        dxs[d][i] = box.wrap_dx(d, x - pb.x[d][i]);
      }
    const auto xp = p.ptrs();

    // the reference displacement u: the centre of the displacements' bounding box
    Real u[D];
    for (int d = 0; d < D; ++d) {
      const auto mm = std::minmax_element(dxs[d].begin(), dxs[d].end());
      u[d] = Real(0.5) * (*mm.first + *mm.second);
    }
    Real maxdisp = 0, maxabs = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Real r2 = 0, a2 = 0;
      for (int d = 0; d < D; ++d) {
        r2 += (dxs[d][i] - u[d]) * (dxs[d][i] - u[d]);
        a2 += dxs[d][i] * dxs[d][i];
      }
      maxdisp = std::max(maxdisp, std::sqrt(r2));
      maxabs = std::max(maxabs, std::sqrt(a2));
    }
    const CellGrid<D>& g = list.grid();
    const std::size_t nc = g.ncells();
    std::vector<Real> boxes[4 * D];  // the cells' boxes (lo, hi), then those of the blocks
    for (auto& b : boxes) b.resize(nc);
    loops::CellDisplacementBox<D> cb;
    loops::RelativeListSlack<D> sl;
    for (int d = 0; d < D; ++d) {
      cb.x[d] = sl.x[d] = xp[d];
      cb.xb[d] = sl.xb[d] = xbp[d];
      cb.lo[d] = boxes[d].data();
      cb.hi[d] = boxes[D + d].data();
      sl.lo[d] = boxes[d].data();
      sl.hi[d] = boxes[D + d].data();
      sl.width[d] = 1;
    }
    cb.box = sl.box = box;
    cb.start = list.cell_starts();
    cb.parts = list.cell_particles();
    parallel_for(ex, "test::boxes", nc, cb);
    sl.grid = g;
    sl.h = h.data();
    sl.rlist = rl.data();
    sl.R = R;
    for (int d = 0; d < D; ++d) sl.u[d] = u[d];
    sl.maxdisp = maxdisp;
    sl.r = 2 * maxdisp;

    // the blocks, as the solvers take them: the bound from them is the cells' one by one where
    // every range spans at least the block width (periodic), and no smaller where an open edge
    // cuts a range short
    loops::RelativeListSlack<D> sw = sl;
    loops::window_widths(g, *std::min_element(rl.begin(), rl.end()) + 2 * maxdisp, sw.width);
    // (the cells' boxes copied first: the passes overwrite both sets)
    std::vector<Real> work[4 * D];
    for (int k = 0; k < 4 * D; ++k) work[k] = boxes[k];
    loops::unite_blocks(g, work, sw, [&](const loops::CellWindowUnion<D>& wu) { parallel_for(ex, "test::blocks", nc, wu); });
    bool all_periodic = true;
    for (int d = 0; d < D; ++d) all_periodic = all_periodic && box.periodic[d];
    int wmax = 1;
    for (int d = 0; d < D; ++d) wmax = std::max(wmax, sw.width[d]);

    std::vector<double> slack(n);
    std::vector<Real> valid(n, -loops::kRealBig);  // no earlier bound: the slack is the relative one
    sw.out = slack.data();
    sw.valid = valid.data();
    parallel_for(ex, "test::slack", n, sw);

    Outcome o;
    o.wmax = wmax;
    o.worst_slack = -1e300;
    o.worst_absolute = -1e300;
    std::vector<Real> bound(n);
    for (std::size_t i = 0; i < n; ++i) {
      bound[i] = sw.bound(i);
      const Real cells = sl.bound(i);
      if (all_periodic) {
        EXPECT_EQ(bound[i], cells) << "particle " << i;
      } else {
        EXPECT_GE(bound[i], cells) << "particle " << i;
      }
      EXPECT_EQ(valid[i], rl[i] - bound[i]) << "particle " << i;
      EXPECT_EQ(slack[i], double(R * h[i] - (rl[i] - bound[i]))) << "particle " << i;
      o.worst_slack = std::max(o.worst_slack, slack[i]);
      Real r2 = 0;
      for (int d = 0; d < D; ++d) r2 += dxs[d][i] * dxs[d][i];
      o.worst_absolute = std::max(o.worst_absolute, double(R * h[i] + std::sqrt(r2) + maxabs - rl[i]));
    }
    for (std::size_t a = 0; a < n; ++a) {
      const LocalIndex* nb = list.indices() + list.offsets()[a];
      const LocalIndex* ne = list.indices() + list.offsets()[a + 1];
      for (std::size_t b = 0; b < n; ++b) {
        if (a == b) continue;
        const Real r2 = test::dist2(p, box, a, b);
        if (r2 >= rl[a] * rl[a]) continue;
        Real q2 = 0;
        for (int d = 0; d < D; ++d) {
          const Real q = dxs[d][a] - dxs[d][b];
          q2 += q * q;
        }
        // (1) the bound holds for every b within rlist_a of a now
        if (std::sqrt(q2) > bound[a] * (1 + Real(1e-12))) ++o.violations;
        // (2) b within the radius the list is complete to now (rlist_a - bound_a, the density
        // iteration's limit) is in a's list, and so is b within R max(h_a, h_b) where the check
        // passed
        const Real rv = rl[a] - bound[a];
        const Real rr = R * std::max(h[a], h[b]);
        const bool needed = (rv > 0 && r2 < rv * rv) || (o.worst_slack <= 0 && r2 < rr * rr);
        if (needed && !std::binary_search(nb, ne, static_cast<LocalIndex>(b))) ++o.missing;
      }
    }
    return o;
  }

  // A move the check must accept: the list then is complete, and the absolute check rejects it.
  template <int D>
  void expect_accepted(const Box<D>& box, std::size_t n) {
    const Outcome o = run<D>(box, n, Real(0.15) * box.length(0), Real(0.0002), Real(0.02), 11 + D);
    EXPECT_EQ(o.violations, 0u);
    ASSERT_LE(o.worst_slack, 0) << "the relative check should keep the list for a bulk move";
    EXPECT_GT(o.worst_absolute, 0) << "the absolute check was expected to rebuild";
    EXPECT_EQ(o.missing, 0u) << "the check kept a list that misses pairs";
  }
  // Moves large enough to spend the skin: the bound still holds pair by pair.
  template <int D>
  void expect_bounded(const Box<D>& box, std::size_t n) {
    for (Real amp : {Real(0.01), Real(0.05)}) {
      const Outcome o = run<D>(box, n, Real(0.3) * box.length(0), amp, Real(0.5), 23 + D);
      EXPECT_EQ(o.violations, 0u) << "amplitude " << amp;
      EXPECT_EQ(o.missing, 0u) << "amplitude " << amp;
    }
  }
};

TEST_P(ListCheckTest, Periodic1D) {
  const Box<1> box = test::cube_box<1>(1.0, true);
  expect_accepted<1>(box, 300);
  expect_bounded<1>(box, 300);
}
TEST_P(ListCheckTest, Periodic2D) {
  const Box<2> box = test::cube_box<2>(1.0, true);
  expect_accepted<2>(box, 1200);
  expect_bounded<2>(box, 1200);
}
TEST_P(ListCheckTest, Periodic3D) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  expect_accepted<3>(box, 2000);
  expect_bounded<3>(box, 2000);
  // h within 20 %: every range spans two cells or more, so the solvers unite blocks of cells
  const Outcome o = run<3>(box, 2000, Real(0.3), Real(0.01), Real(0.5), 31, Real(1.2));
  EXPECT_GT(o.wmax, 1) << "the blocks of cells were not exercised";
  EXPECT_EQ(o.violations, 0u);
  EXPECT_EQ(o.missing, 0u);
}
TEST_P(ListCheckTest, OpenAndMixed3D) {
  expect_accepted<3>(test::cube_box<3>(1.0, false), 2000);
  expect_bounded<3>(test::cube_box<3>(1.0, false), 2000);
  const Box<3> mixed = test::make_box<3>({0, -0.5, 0}, {1, 0.5, 0.5}, {true, false, true});
  expect_bounded<3>(mixed, 3000);
}

// A particle thrown farther than int's range of cells from its build position in an open
// dimension (a particle that went nowhere near the others, so that no Courant limit held it): the
// reach of every particle's range of cells is then far outside the grid, and is clamped to its
// edge cells before it becomes an int (the conversion of a value outside int's range is undefined
// behaviour, caught by scripts/memory_ub_check.sh). The check must still rebuild, and bound every
// pair.
TEST_P(ListCheckTest, ParticleThrownFarInAnOpenBox) {
  for (const Real fling : {Real(1e13), Real(-1e13)}) {
    const Outcome o1 = run<1>(test::cube_box<1>(1.0, false), 300, 0, Real(0.001), Real(0.3), 41, 2, fling);
    const Outcome o3 = run<3>(test::cube_box<3>(1.0, false), 2000, 0, Real(0.001), Real(0.3), 43, 2, fling);
    for (const Outcome& o : {o1, o3}) {
      EXPECT_GT(o.worst_slack, 0) << "the check kept a list after a particle left, fling " << fling;
      EXPECT_EQ(o.violations, 0u) << "fling " << fling;
      EXPECT_EQ(o.missing, 0u) << "fling " << fling;
    }
  }
}

MOTE_INSTANTIATE_EVERY_SPACE(ListCheckTest);

}  // namespace
}  // namespace mote
