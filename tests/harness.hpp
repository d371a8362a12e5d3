// Shared test harness of Mote's unit tests: a GoogleTest fixture parameterised over every enabled
// execution space (serial x1; threads and openmp at 1, 2 and 4 threads), so a test body is written
// once and runs on each (STYLE.md 12), plus slow-but-obvious references for the optimised paths
// (STYLE.md 13): seeded random positions, cubic lattices and a brute-force O(N^2) neighbour list.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "mote/core/box.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/types.hpp"

namespace mote::test {

// Precision of the particle fields (MOTE_USE_FLOAT makes Real float). The suite's bounds are
// stated for double; where float cannot meet one, a test gives both, and a test whose problem
// float cannot resolve at all (a linear wave whose amplitude is near float's resolution of the
// positions) skips there, saying why.
inline constexpr bool single_precision = std::is_same_v<Real, float>;

// The bound that applies to this build: `dbl` where Real is double, `flt` where it is float.
constexpr double by_precision(double dbl, double flt) { return single_precision ? flt : dbl; }

// Skips the rest of a test in a float build, with the reason (a linear wave of amplitude 1e-4
// displaces a particle near x ~ 1 by some 130 float spacings: float's errors there are 0.07 to
// 1.5 of the amplitude, against bounds of 0.012 to 0.05).
#define MOTE_DOUBLE_PRECISION_ONLY(reason) \
  if (::mote::test::single_precision) GTEST_SKIP() << "float build: " << reason

// The reason of the linear sound and dusty waves that skip in float.
inline constexpr const char* unresolved_wave = "the linear wave's amplitude, 1e-4, is not resolved by float positions and forces";

// One execution space to run a test body on.
struct SpaceSpec {
  Backend backend = Backend::Serial;
  int threads = 1;
  ExecutionSpace make() const { return ExecutionSpace::create(backend, threads); }
  std::string name() const { return std::string(backend_name(backend)) + "_x" + std::to_string(threads); }
};

// How gtest prints a parameter in failure messages ("threads_x2", not the bytes).
inline void PrintTo(const SpaceSpec& s, std::ostream* os) { *os << s.name(); }

// Every space of this build: serial x1, threads x1/x2/x4, openmp x1/x2/x4 (absent backends dropped).
inline std::vector<SpaceSpec> all_spaces() {
  std::vector<SpaceSpec> out{{Backend::Serial, 1}};
  for (Backend b : {Backend::Threads, Backend::OpenMP}) {
    if (!backend_enabled(b)) continue;
    for (int t : {1, 2, 4}) out.push_back({b, t});
  }
  return out;
}

// Readable instance names: Spaces/Suite.Test/openmp_x2.
struct SpaceName {
  std::string operator()(const ::testing::TestParamInfo<SpaceSpec>& info) const {
    return info.param.name();
  }
};

// Fixture of a test body run once per space: `ex` is a fresh space (with its own profiler).
// Use as
//   class MyTest : public mote::test::EverySpace {};
//   TEST_P(MyTest, Something) { ... ex ... }
//   MOTE_INSTANTIATE_EVERY_SPACE(MyTest);
class EverySpace : public ::testing::TestWithParam<SpaceSpec> {
 protected:
  ExecutionSpace ex = GetParam().make();
  // The reference space against which bit-reproducibility is checked.
  static ExecutionSpace reference() { return ExecutionSpace::serial(); }
  bool is_reference() const { return GetParam().backend == Backend::Serial; }
};

#define MOTE_INSTANTIATE_EVERY_SPACE(Suite)                                            \
  INSTANTIATE_TEST_SUITE_P(Spaces, Suite, ::testing::ValuesIn(::mote::test::all_spaces()), \
                           ::mote::test::SpaceName{})

// Structure-of-arrays positions in D dimensions with the pointer array the core API takes.
template <int D>
struct Positions {
  std::vector<Real> x[D];
  std::size_t size() const { return x[0].size(); }
  void resize(std::size_t n) {
    for (int d = 0; d < D; ++d) x[d].resize(n);
  }
  std::array<const Real*, D> ptrs() const {
    std::array<const Real*, D> p{};
    for (int d = 0; d < D; ++d) p[d] = x[d].data();
    return p;
  }
};

template <int D>
Box<D> make_box(const std::array<double, D>& lo, const std::array<double, D>& hi,
                const std::array<bool, D>& periodic) {
  Box<D> b;
  for (int d = 0; d < D; ++d) {
    b.lo[d] = static_cast<Real>(lo[d]);
    b.hi[d] = static_cast<Real>(hi[d]);
    b.periodic[d] = periodic[d];
  }
  return b;
}

// The unit box [0, L)^D, periodic or open in every dimension.
template <int D>
Box<D> cube_box(double L, bool periodic) {
  std::array<double, D> lo{}, hi{};
  std::array<bool, D> per{};
  for (int d = 0; d < D; ++d) {
    hi[d] = L;
    per[d] = periodic;
  }
  return make_box<D>(lo, hi, per);
}

inline Real uniform(std::mt19937_64& rng, double a, double b) {
  return static_cast<Real>(std::uniform_real_distribution<double>(a, b)(rng));
}

// n positions uniform in the box, from a fixed seed (so every space sees the same set).
template <int D>
Positions<D> random_positions(std::size_t n, const Box<D>& box, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Positions<D> p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < D; ++d) {
      Real v = uniform(rng, box.lo[d], box.hi[d]);
      if (v >= box.hi[d]) v = box.lo[d];  // keep [lo, hi)
      p.x[d][i] = v;
    }
  return p;
}

// Cubic lattice with np points per dimension in the box, at cell centres (spacing L_d / np).
// Index order: dimension 0 fastest.
template <int D>
Positions<D> lattice(int np, const Box<D>& box) {
  std::size_t n = 1;
  for (int d = 0; d < D; ++d) n *= static_cast<std::size_t>(np);
  Positions<D> p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = i;
    for (int d = 0; d < D; ++d) {
      const std::size_t c = k % static_cast<std::size_t>(np);
      k /= static_cast<std::size_t>(np);
      const double dx = (double(box.hi[d]) - double(box.lo[d])) / np;
      p.x[d][i] = static_cast<Real>(box.lo[d] + (c + 0.5) * dx);
    }
  }
  return p;
}

// Minimum-image separation component, written independently of Box::wrap_dx.
template <int D>
Real min_image(const Box<D>& box, int d, Real dx) {
  if (!box.periodic[d]) return dx;
  const Real L = box.hi[d] - box.lo[d];
  while (dx > L / 2) dx -= L;
  while (dx < -L / 2) dx += L;
  return dx;
}

// Squared distance between particles i and j (minimum image in periodic dimensions).
template <int D>
Real dist2(const Positions<D>& p, const Box<D>& box, std::size_t i, std::size_t j) {
  Real r2 = 0;
  for (int d = 0; d < D; ++d) {
    const Real dx = min_image(box, d, p.x[d][i] - p.x[d][j]);
    r2 += dx * dx;
  }
  return r2;
}

// Brute-force O(N^2) neighbour sets: every j != i with r_ij < max(rad_i, rad_j), ascending j.
template <int D>
std::vector<std::vector<LocalIndex>> brute_force_neighbours(const Positions<D>& p, const Real* rad,
                                                            const Box<D>& box) {
  const std::size_t n = p.size();
  std::vector<std::vector<LocalIndex>> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const Real rr = std::max(rad[i], rad[j]);
      if (dist2(p, box, i, j) < rr * rr) out[i].push_back(static_cast<LocalIndex>(j));
    }
  return out;
}

// max_i |a_i|, the scale for relative comparisons.
inline double max_abs(const std::vector<double>& a) {
  double m = 0;
  for (double v : a) m = std::max(m, std::fabs(v));
  return m;
}

}  // namespace mote::test
