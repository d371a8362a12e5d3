// Unit tests of the cell-list neighbour search (core/neighbours.hpp) on every execution space:
// NeighbourList::build against a brute-force O(N^2) search in 1D/2D/3D, periodic, open and mixed
// boxes with varied per-particle radii, including boxes with only two cells per periodic dimension
// (periodic image de-duplication) and sparse open domains; the list is identical (same order) on
// every space; morton_order is a permutation. The cell of a far or non-finite position, and the
// periodic wrap of a position any number of box lengths away.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "harness.hpp"
#include "mote/core/neighbours.hpp"

namespace mote {
namespace {

class NeighbourTest : public test::EverySpace {
 public:
  template <int D>
  void check_list(const test::Positions<D>& p, const std::vector<Real>& rad, const Box<D>& box) {
    check<D>(p, rad, box);
  }

 protected:
  // Builds the list on `ex` and checks it against brute force and against the serial space's list.
  template <int D>
  void check(const test::Positions<D>& p, const std::vector<Real>& rad, const Box<D>& box) {
    const std::size_t n = p.size();
    const auto xp = p.ptrs();
    NeighbourList<D> list;
    list.build(ex, xp.data(), rad.data(), n, box);
    ASSERT_EQ(list.size(), n);

    // (1) as sets per particle: equal to the brute-force search; no self, no duplicates
    const auto ref = test::brute_force_neighbours<D>(p, rad.data(), box);
    std::size_t total = 0, mismatched = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<LocalIndex> got(list.indices() + list.offsets()[i], list.indices() + list.offsets()[i + 1]);
      ASSERT_EQ(got.size(), list.count(i));
      for (LocalIndex j : got) {
        ASSERT_LT(j, n) << "particle " << i;
        EXPECT_NE(std::size_t(j), i) << "self listed as its own neighbour, particle " << i;
      }
      std::vector<LocalIndex> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end())
          << "duplicate neighbour of particle " << i;
      if (sorted != ref[i]) {
        ++mismatched;
        if (mismatched <= 3) {
          ADD_FAILURE() << "particle " << i << ": " << got.size() << " neighbours listed, "
                        << ref[i].size() << " by brute force";
        }
      }
      total += ref[i].size();
    }
    EXPECT_EQ(mismatched, 0u);
    EXPECT_EQ(list.total(), total);
    EXPECT_GT(total, 0u) << "degenerate test: no pairs at all";

    // (2) identical, in the same order, to the list built on the serial space
    NeighbourList<D> ser;
    ser.build(reference(), xp.data(), rad.data(), n, box);
    ASSERT_EQ(ser.total(), list.total());
    EXPECT_EQ(std::memcmp(ser.offsets(), list.offsets(), (n + 1) * sizeof(std::uint64_t)), 0);
    EXPECT_EQ(std::memcmp(ser.indices(), list.indices(), list.total() * sizeof(LocalIndex)), 0);

    // (3) cells are half the smallest radius but never below an eighth of the largest
    // (each particle searches ceil(rad/cell) cells each way)
    const Real rmax = *std::max_element(rad.begin(), rad.end());
    const Real rmin = *std::min_element(rad.begin(), rad.end());
    const CellGrid<D>& g = list.grid();
    for (int d = 0; d < D; ++d) {
      EXPECT_GE(g.ncell[d], 1);
      EXPECT_GE(g.cell[d], std::max(Real(0.5) * rmin, Real(0.125) * rmax) * (1 - 1e-12)) << "dimension " << d;
    }
  }

  // Radii uniform in [lo, hi] x L from a fixed seed.
  static std::vector<Real> radii(std::size_t n, double lo, double hi, double L, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<Real> r(n);
    for (auto& v : r) v = test::uniform(rng, lo * L, hi * L);
    return r;
  }
};

TEST_P(NeighbourTest, Random1D) {
  for (bool periodic : {true, false}) {
    SCOPED_TRACE(periodic ? "periodic" : "open");
    const Box<1> box = test::make_box<1>({-0.3}, {0.7}, {periodic});
    const auto p = test::random_positions<1>(300, box, 11);
    check<1>(p, radii(300, 0.05, 0.15, 1.0, 12), box);
  }
}

TEST_P(NeighbourTest, Random2D) {
  for (bool periodic : {true, false}) {
    SCOPED_TRACE(periodic ? "periodic" : "open");
    const Box<2> box = test::make_box<2>({0.0, -1.0}, {1.0, 0.5}, {periodic, periodic});
    const auto p = test::random_positions<2>(300, box, 21);
    check<2>(p, radii(300, 0.05, 0.15, 1.0, 22), box);
  }
}

TEST_P(NeighbourTest, Random3D) {
  for (bool periodic : {true, false}) {
    SCOPED_TRACE(periodic ? "periodic" : "open");
    const Box<3> box = test::make_box<3>({0.0, 0.0, 0.0}, {1.0, 1.2, 0.9}, {periodic, periodic, periodic});
    const auto p = test::random_positions<3>(300, box, 31);
    check<3>(p, radii(300, 0.05, 0.15, 1.0, 32), box);
  }
}

TEST_P(NeighbourTest, MixedPeriodicity) {
  {
    const Box<2> box = test::make_box<2>({0.0, 0.0}, {1.0, 1.0}, {true, false});
    check<2>(test::random_positions<2>(300, box, 41), radii(300, 0.05, 0.15, 1.0, 42), box);
  }
  {
    const Box<3> box = test::make_box<3>({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, {false, true, true});
    check<3>(test::random_positions<3>(300, box, 43), radii(300, 0.05, 0.15, 1.0, 44), box);
  }
}

// Box only slightly larger than 2 x the largest radius: two cells per periodic dimension, so the
// 3 x 3 x 3 stencil would visit the same cell twice without de-duplication.
TEST_P(NeighbourTest, FewCellsPerPeriodicDimension) {
  {
    const Box<1> box = test::cube_box<1>(1.0, true);
    const auto p = test::random_positions<1>(60, box, 51);
    check<1>(p, radii(60, 0.30, 0.48, 1.0, 52), box);
  }
  {
    const Box<2> box = test::cube_box<2>(1.0, true);
    const auto p = test::random_positions<2>(120, box, 53);
    check<2>(p, radii(120, 0.30, 0.48, 1.0, 54), box);
  }
  {
    const Box<3> box = test::cube_box<3>(1.0, true);
    const auto p = test::random_positions<3>(150, box, 55);
    auto rad = radii(150, 0.30, 0.45, 1.0, 56);
    rad[17] = Real(0.499);  // just below half the box
    check<3>(p, rad, box);
  }
  {
    // two cells in x and y, many in z
    const Box<3> box = test::make_box<3>({0.0, 0.0, 0.0}, {1.0, 1.0, 4.0}, {true, true, true});
    const auto p = test::random_positions<3>(200, box, 57);
    check<3>(p, radii(200, 0.2, 0.45, 1.0, 58), box);
  }
}

// Uniform radius on a lattice: each particle sees exactly the lattice points within the radius.
TEST_P(NeighbourTest, LatticeWithExactCounts) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  const auto p = test::lattice<3>(8, box);
  // radius between the second (sqrt 2) and third (sqrt 3) shells, in units of the spacing 1/8
  const std::vector<Real> rad(p.size(), Real(1.6 / 8));
  check<3>(p, rad, box);
  NeighbourList<3> list;
  const auto xp = p.ptrs();
  list.build(ex, xp.data(), rad.data(), p.size(), box);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(list.count(i), 18u) << i;  // 6 + 12
}

// Radius equal to the lattice spacing 0.1 (not a binary fraction) in a periodic box: pairs sit on
// the search boundary, where r_ij rounds differently seen from i (and its periodic image shift) and
// from j. The list must still be symmetric, free of duplicates and the same on every space.
TEST_P(NeighbourTest, PairsOnTheSearchBoundaryStaySymmetric) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  const auto p = test::lattice<3>(10, box);
  std::vector<Real> rad(p.size(), Real(0.1));
  for (std::size_t i = 0; i < rad.size(); i += 3) rad[i] = Real(0.1) * (1 + 4 * std::numeric_limits<Real>::epsilon());
  NeighbourList<3> list;
  const auto xp = p.ptrs();
  list.build(ex, xp.data(), rad.data(), p.size(), box);
  std::set<std::pair<LocalIndex, LocalIndex>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (auto k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k) {
      EXPECT_TRUE(pairs.insert({LocalIndex(i), list.indices()[k]}).second) << "duplicate in the list of " << i;
      if (k > list.offsets()[i]) {
        EXPECT_LT(list.indices()[k - 1], list.indices()[k]) << "unsorted list of " << i;
      }
    }
  }
  for (const auto& ij : pairs) EXPECT_TRUE(pairs.count({ij.second, ij.first})) << ij.first << "," << ij.second;
  NeighbourList<3> ser;
  ser.build(reference(), xp.data(), rad.data(), p.size(), box);
  ASSERT_EQ(ser.total(), list.total());
  EXPECT_EQ(std::memcmp(ser.indices(), list.indices(), list.total() * sizeof(LocalIndex)), 0);
}

// The pairs (i, j) of a list, each at most once (a duplicate fails the test), and how many of them
// are listed on one side only.
template <int D>
std::size_t one_sided_pairs(const NeighbourList<D>& list, std::size_t n) {
  std::set<std::pair<LocalIndex, LocalIndex>> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k)
      EXPECT_TRUE(pairs.insert({LocalIndex(i), list.indices()[k]}).second) << "duplicate in the list of " << i;
  std::size_t missing = 0;
  for (const auto& ij : pairs) missing += pairs.count({ij.second, ij.first}) ? 0 : 1;
  return missing;
}

// Periodic lattices whose spacing is the search radius, where the pair across the boundary rounds
// to either side of it depending on which side shifts the other's image: in double, with np points
// on [0, 1) and rad = 1/np, the last and first points are r^2 < rad^2 apart seen from the first
// (x_0 - (x_last - 1)) and r^2 >= rad^2 seen from the last (x_last - (x_0 + 1)) for np = 5, 6,
// 13, 15 and others (in float for other np and boxes). The list must hold the pair on both sides
// (it did not before the extras' test kept a rounding margin: the first listed the last, the last
// did not list the first), in 1D and as the rows of a 3D lattice, with boxes not starting at zero.
TEST_P(NeighbourTest, PeriodicPairSeenInsideFromOneSideOnlyIsListedOnBoth) {
  std::size_t asymmetric_rounding = 0;  // cases where the two sides do round apart (the test bites)
  for (const double lo : {0.0, -0.5, 3.0})
    for (const int np : {5, 6, 7, 9, 12, 13, 14, 15, 20, 26}) {
      SCOPED_TRACE("lo " + std::to_string(lo) + " np " + std::to_string(np));
      const Real spacing = Real(1.0 / np);
      {
        const Box<1> box = test::make_box<1>({lo}, {lo + 1.0}, {true});
        const auto p = test::lattice<1>(np, box);
        const Real a = p.x[0][np - 1], b = p.x[0][0];
        const Real from_last = a - (b + box.length(0)), from_first = b - (a - box.length(0));
        if ((from_last * from_last < spacing * spacing) != (from_first * from_first < spacing * spacing))
          ++asymmetric_rounding;
        const std::vector<Real> rad(p.size(), spacing);
        NeighbourList<1> list;
        const auto xp = p.ptrs();
        list.build(ex, xp.data(), rad.data(), p.size(), box);
        EXPECT_EQ(one_sided_pairs(list, p.size()), 0u) << "pairs listed on one side only (1D)";
      }
      const Box<3> box = test::make_box<3>({lo, lo, lo}, {lo + 1.0, lo + 1.0, lo + 1.0}, {true, true, true});
      const auto p = test::lattice<3>(np, box);
      const std::vector<Real> rad(p.size(), spacing);
      NeighbourList<3> list, ser;
      const auto xp = p.ptrs();
      list.build(ex, xp.data(), rad.data(), p.size(), box);
      EXPECT_EQ(one_sided_pairs(list, p.size()), 0u) << "pairs listed on one side only (3D)";
      ser.build(reference(), xp.data(), rad.data(), p.size(), box);
      ASSERT_EQ(ser.total(), list.total());
      EXPECT_EQ(std::memcmp(ser.indices(), list.indices(), list.total() * sizeof(LocalIndex)), 0);
    }
  EXPECT_GT(asymmetric_rounding, 0u) << "no lattice here rounds apart from the two sides: the test tests nothing";
}

// Sparse open domain (two distant clusters): the grid is coarsened to keep cells ~ n.
TEST_P(NeighbourTest, SparseOpenDomain) {
  const Box<3> box = test::cube_box<3>(1.0, false);
  auto p = test::random_positions<3>(300, box, 61);
  for (std::size_t i = 150; i < 300; ++i)
    for (int d = 0; d < 3; ++d) p.x[d][i] += Real(100);
  const auto rad = radii(300, 0.05, 0.15, 1.0, 62);
  check<3>(p, rad, box);
  NeighbourList<3> list;
  const auto xp = p.ptrs();
  list.build(ex, xp.data(), rad.data(), p.size(), box);
  EXPECT_LE(list.grid().ncells(), 4 * p.size() + 64);
}

TEST_P(NeighbourTest, VariedRadiiUseTheLargerOfThePair) {
  // a big particle sees small ones that do not reach it, and is listed by them too
  const Box<2> box = test::cube_box<2>(1.0, false);
  auto p = test::random_positions<2>(200, box, 71);
  std::vector<Real> rad(200, Real(0.02));
  rad[5] = Real(0.3);
  check<2>(p, rad, box);
  NeighbourList<2> list;
  const auto xp = p.ptrs();
  list.build(ex, xp.data(), rad.data(), p.size(), box);
  // symmetry: j lists i iff i lists j
  std::set<std::pair<LocalIndex, LocalIndex>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k)
      pairs.insert({LocalIndex(i), list.indices()[k]});
  for (const auto& ij : pairs) EXPECT_TRUE(pairs.count({ij.second, ij.first})) << ij.first << "," << ij.second;
}

TEST_P(NeighbourTest, RejectsRadiusOfHalfThePeriodicBox) {
  const Box<2> box = test::cube_box<2>(1.0, true);
  const auto p = test::random_positions<2>(50, box, 81);
  std::vector<Real> rad(50, Real(0.1));
  rad[3] = Real(0.5);
  NeighbourList<2> list;
  const auto xp = p.ptrs();
  EXPECT_THROW(list.build(ex, xp.data(), rad.data(), p.size(), box), std::runtime_error);
}

template <int D>
void check_morton(const ExecutionSpace& ex, const Box<D>& box, std::size_t n, std::uint64_t seed) {
  const auto p = test::random_positions<D>(n, box, seed);
  const std::vector<Real> rad(n, Real(0.07));
  const auto xp = p.ptrs();
  const CellGrid<D> g = NeighbourList<D>::make_grid(ex, xp.data(), rad.data(), n, box);
  const auto order = NeighbourList<D>::morton_order(ex, xp.data(), n, g);
  ASSERT_EQ(order.size(), n);
  std::vector<int> seen(n, 0);
  for (LocalIndex k : order) {
    ASSERT_LT(k, n);
    ++seen[k];
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << i;
  const ExecutionSpace ser = ExecutionSpace::serial();
  const CellGrid<D> gs = NeighbourList<D>::make_grid(ser, xp.data(), rad.data(), n, box);
  EXPECT_EQ(NeighbourList<D>::morton_order(ser, xp.data(), n, gs), order);
  // particles of one cell are contiguous in the order
  std::vector<std::size_t> cell(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t lin = 0;
    for (int d = D - 1; d >= 0; --d) lin = lin * g.ncell[d] + g.coord(d, p.x[d][order[k]]);
    cell[k] = lin;
  }
  std::set<std::size_t> closed;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && cell[k] != cell[k - 1]) closed.insert(cell[k - 1]);
    EXPECT_FALSE(closed.count(cell[k])) << "cell " << cell[k] << " split in the Morton order";
  }
}

TEST_P(NeighbourTest, MortonOrderIsAPermutation) {
  check_morton<1>(ex, test::cube_box<1>(1.0, true), 300, 91);
  check_morton<2>(ex, test::cube_box<2>(1.0, false), 300, 92);
  check_morton<3>(ex, test::cube_box<3>(1.0, true), 300, 93);
  check_morton<3>(ex, test::cube_box<3>(1.0, true), 0, 94);
  check_morton<3>(ex, test::cube_box<3>(1.0, true), 1, 95);
}

TEST_P(NeighbourTest, TinySets) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  for (std::size_t n : {std::size_t(1), std::size_t(2)}) {
    auto p = test::random_positions<3>(n, box, 100 + n);
    if (n == 2) {
      p.x[0][1] = p.x[0][0] + Real(0.05);
      if (p.x[0][1] >= 1) p.x[0][1] -= 1;
      p.x[1][1] = p.x[1][0];
      p.x[2][1] = p.x[2][0];
    }
    const std::vector<Real> rad(n, Real(0.1));
    NeighbourList<3> list;
    const auto xp = p.ptrs();
    list.build(ex, xp.data(), rad.data(), n, box);
    ASSERT_EQ(list.size(), n);
    EXPECT_EQ(list.total(), n == 1 ? 0u : 2u);
  }
}

// The solver's case: particles in Morton order (each cell a contiguous index range, so every list
// comes out sorted without a sort) with radii differing by up to 1.9x, so the cells are sized by
// the largest radius and most cells' candidates are cut to the reach of their own particles.
template <int D>
void check_morton_ordered(NeighbourTest& t, const ExecutionSpace& ex, const Box<D>& box, std::size_t n,
                          std::uint64_t seed, double rlo, double rhi) {
  const auto p0 = test::random_positions<D>(n, box, seed);
  std::mt19937_64 rng(seed + 1);
  std::vector<Real> rad0(n);
  for (auto& v : rad0) v = test::uniform(rng, rlo, rhi);
  const auto x0 = p0.ptrs();
  const CellGrid<D> g = NeighbourList<D>::make_grid(ex, x0.data(), rad0.data(), n, box);
  const auto order = NeighbourList<D>::morton_order(ex, x0.data(), n, g);
  test::Positions<D> p;
  p.resize(n);
  std::vector<Real> rad(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int d = 0; d < D; ++d) p.x[d][k] = p0.x[d][order[k]];
    rad[k] = rad0[order[k]];
  }
  t.check_list<D>(p, rad, box);
  NeighbourList<D> list;
  const auto xp = p.ptrs();
  list.build(ex, xp.data(), rad.data(), n, box);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_TRUE(std::is_sorted(list.indices() + list.offsets()[i], list.indices() + list.offsets()[i + 1]))
        << "list of particle " << i << " not in index order";
}

TEST_P(NeighbourTest, MortonOrderedWithVariedRadii) {
  check_morton_ordered<3>(*this, ex, test::cube_box<3>(1.0, true), 3000, 111, 0.05, 0.095);
  check_morton_ordered<3>(*this, ex, test::cube_box<3>(1.0, false), 2000, 112, 0.04, 0.075);
  check_morton_ordered<2>(*this, ex, test::cube_box<2>(1.0, true), 1500, 113, 0.03, 0.057);
  check_morton_ordered<1>(*this, ex, test::cube_box<1>(1.0, true), 400, 114, 0.01, 0.019);
  // few cells per periodic dimension: the minimum image, no cut in that dimension
  check_morton_ordered<3>(*this, ex, test::cube_box<3>(1.0, true), 800, 115, 0.2, 0.3);
}

// The radix-sorted order is the comparison sort's: ascending (group, cell key), ties in index
// order, with and without groups (two-fluid: gas 1, dust 7).
TEST_P(NeighbourTest, MortonOrderIsTheSortedKeyOrder) {
  const Box<3> box = test::cube_box<3>(1.0, true);
  const std::size_t n = 5000;
  const auto p = test::random_positions<3>(n, box, 121);
  const std::vector<Real> rad(n, Real(0.03));
  const auto xp = p.ptrs();
  const CellGrid<3> g = NeighbourList<3>::make_grid(ex, xp.data(), rad.data(), n, box);
  std::vector<std::int8_t> group(n);
  for (std::size_t i = 0; i < n; ++i) group[i] = (i % 3 == 0) ? 7 : 1;
  for (const std::int8_t* gr : {static_cast<const std::int8_t*>(nullptr), static_cast<const std::int8_t*>(group.data())}) {
    std::vector<std::tuple<int, std::uint64_t, LocalIndex>> ref(n);
    for (std::size_t i = 0; i < n; ++i) {
      int c[3];
      for (int d = 0; d < 3; ++d) c[d] = g.coord(d, p.x[d][i]);
      ref[i] = {gr ? gr[i] : 0, morton_key<3>(c), static_cast<LocalIndex>(i)};
    }
    std::sort(ref.begin(), ref.end());
    const auto order = NeighbourList<3>::morton_order(ex, xp.data(), n, g, gr);
    ASSERT_EQ(order.size(), n);
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(order[k], std::get<2>(ref[k])) << "position " << k;
  }
}

// One particle far out along x from a cluster: the grid, capped at 4 n + 64 cells, coarsens x
// (the long dimension) and keeps the cluster's cells across y and z. Halving every dimension at
// once had left one cell across them (the whole cluster in one row of cells); at 1e13 away the
// cell count along x also exceeds int's range before it is clamped.
TEST_P(NeighbourTest, FarParticleKeepsTheClusterCells) {
  const Box<3> box = test::cube_box<3>(1.0, false);
  for (const Real far : {Real(1e4), Real(1e13)}) {
    auto p = test::random_positions<3>(2000, box, 71);
    p.x[0][7] = far;
    const auto rad = radii(2000, 0.1, 0.15, 1.0, 72);
    check<3>(p, rad, box);
    NeighbourList<3> list;
    const auto xp = p.ptrs();
    list.build(ex, xp.data(), rad.data(), p.size(), box);
    const CellGrid<3>& g = list.grid();
    EXPECT_LE(g.ncells(), 4 * p.size() + 64);
    EXPECT_GE(g.ncell[1], 6) << "far " << far;
    EXPECT_GE(g.ncell[2], 6) << "far " << far;
  }
}

MOTE_INSTANTIATE_EVERY_SPACE(NeighbourTest);

// More particles than 32-bit particle and cell indices hold are refused before anything is
// binned (the grid's rule, which the device list shares), with the count and the limit.
TEST(CellGrid, RefusesMoreParticlesThanItsIndicesHold) {
  const Box<3> box = test::cube_box<3>(1.0, false);
  const Real lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const std::size_t cap = NeighbourList<3>::max_particles;
  EXPECT_GT(cap, std::size_t(1) << 29);
  EXPECT_LE(4 * cap + 64, std::size_t(std::numeric_limits<LocalIndex>::max()));
  const CellGrid<3> g = NeighbourList<3>::grid_for(Real(0.01), Real(0.01), lo, hi, cap, box);
  EXPECT_LE(g.ncells(), 4 * cap + 64);
  try {
    NeighbourList<3>::grid_for(Real(0.01), Real(0.01), lo, hi, cap + 1, box);
    ADD_FAILURE() << "no error for " << cap + 1 << " particles";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(cap + 1) + " particles"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(cap)), std::string::npos) << e.what();
  }
}

// A position far outside the grid, or not finite, takes an edge cell and never reaches the
// conversion to int outside int's range (undefined behaviour, caught by
// scripts/memory_ub_check.sh; on x86 it gave INT_MIN and so cell 0 by accident, on a GPU it
// saturates): the cell search of a step
// whose positions went bad must still end, so that the step's check of finite values reports them.
TEST(CellGrid, FarAndNonFinitePositionsTakeAnEdgeCell) {
  CellGrid<1> g;
  g.lo[0] = -0.5;
  g.cell[0] = 0.1;
  g.ncell[0] = 10;
  const Real inf = std::numeric_limits<Real>::infinity();
  const std::vector<std::pair<Real, int>> cases = {
      {Real(-1e30), 0}, {Real(-0.55), 0}, {Real(-0.45), 0}, {Real(0.05), 5},  {Real(0.49), 9},
      {Real(0.55), 9},   {Real(1e30), 9}, {inf, 9},         {-inf, 0},       {Real(std::nan("")), 0}};
  for (const auto& [x, c] : cases) EXPECT_EQ(g.coord(0, x), c) << "x = " << x;
}

// floor_to_range: floor(s) within [lo, hi], clamped before the conversion to int; a NaN gives lo.
TEST(CellGrid, FloorToRangeClampsBeforeTheConversion) {
  const Real inf = std::numeric_limits<Real>::infinity();
  const std::vector<std::pair<Real, int>> cases = {
      {Real(-1e300), -3}, {-inf, -3},        {Real(-3.5), -3}, {Real(-2.5), -3}, {Real(-2), -2},
      {Real(-0.5), -1},   {Real(0), 0},      {Real(4.99), 4},  {Real(7), 7},     {Real(7.5), 7},
      {Real(3e9), 7},     {Real(1e300), 7},  {inf, 7},         {Real(std::nan("")), -3}};
  for (const auto& [s, c] : cases) EXPECT_EQ(floor_to_range(s, -3, 7), c) << "s = " << s;
}

// Periodic wrapping brings any finite position into [lo, hi), however many box lengths away, and
// leaves an infinite or NaN one as it is for the step's check of finite values to report. A
// position a whole number of box lengths below lo, two or more, used to come back as hi.
TEST(Box, WrapBringsAnyFinitePositionIntoTheBox) {
  Box<1> box;
  box.lo[0] = -0.5;
  box.hi[0] = 1.5;
  box.periodic[0] = true;
  const double L = 2;
  for (const double x : {-0.5, 1.0, 1.5, -4.5, -6.5, -2.75, 3.5, 5.25, 1e6 + 0.25, -1e6 + 0.25}) {
    const Real w = box.wrap_x(0, Real(x));
    EXPECT_GE(w, box.lo[0]) << "x = " << x;
    EXPECT_LT(w, box.hi[0]) << "x = " << x;
    const double k = (x - double(w)) / L;
    EXPECT_NEAR(k, std::round(k), 1e-9) << "x = " << x << " came back as " << w;
  }
  const Real inf = std::numeric_limits<Real>::infinity();
  EXPECT_EQ(box.wrap_x(0, inf), inf);
  EXPECT_EQ(box.wrap_x(0, -inf), -inf);
  EXPECT_TRUE(std::isnan(box.wrap_x(0, Real(std::nan("")))));
  box.periodic[0] = false;
  EXPECT_EQ(box.wrap_x(0, Real(-4.5)), Real(-4.5)) << "an open dimension does not wrap";
}

}  // namespace
}  // namespace mote
