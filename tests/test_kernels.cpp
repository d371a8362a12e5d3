// Unit tests of the smoothing kernels (physics/kernels.hpp, PHYSICS.md 1.1) for every kernel and
// d = 1, 2, 3: normalisation by radial Simpson quadrature, dW/dr and dW/dh against central finite
// differences of W, continuity at the piece boundaries, and compact support. Kernels are pure
// functions (no execution space), so these are typed tests over the kernels, not over backends.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "harness.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Piece boundaries of f(q) inside the support (excluding 0 and the support radius).
template <class K>
std::vector<double> breaks() {
  if constexpr (std::is_same_v<K, M4Kernel>) return {1.0};
  else if constexpr (std::is_same_v<K, M5Kernel>) return {0.5, 1.5};
  else if constexpr (std::is_same_v<K, M6Kernel>) return {1.0, 2.0};
  else return {};
}

// Geometric factor of the radial measure: dV = geom(r) dr.
template <int D>
double geom(double r) {
  if constexpr (D == 1) return 2.0;
  else if constexpr (D == 2) return 2.0 * kPi * r;
  else return 4.0 * kPi * r * r;
}

// int W dV over the support by composite Simpson with nodes on every piece boundary
// (6000 intervals: the breaks at 1/5, 1/3, 1/2, 3/5, 2/3 of R fall on even nodes).
template <class K, int D>
double integral(double h) {
  using KN = KernelND<K, D>;
  const int n = 6000;
  const double R = K::radius * h, dr = R / n, hinv = 1 / h;
  double s = 0;
  for (int k = 0; k <= n; ++k) {
    const double r = k * dr;
    const double wgt = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    s += wgt * geom<D>(r) * KN::w(Real(r), Real(hinv));
  }
  return s * dr / 3;
}

// Sample radii (in units of h) strictly inside the support, including points next to the breaks.
template <class K>
std::vector<double> sample_q() {
  std::vector<double> q;
  const int n = 400;
  for (int k = 1; k < n; ++k) q.push_back(K::radius * (k + 0.123) / n);
  for (double b : breaks<K>()) {
    q.push_back(b - 1e-3);
    q.push_back(b);
    q.push_back(b + 1e-3);
  }
  return q;
}

template <class K>
class KernelTest : public ::testing::Test {};

using AllKernels =
    ::testing::Types<M4Kernel, M5Kernel, M6Kernel, WendlandC2Kernel, WendlandC4Kernel, WendlandC6Kernel>;
struct KernelNames {
  template <class K>
  static std::string GetName(int) {
    return K::name;
  }
};
TYPED_TEST_SUITE(KernelTest, AllKernels, KernelNames);

template <class K, int D>
void check_normalisation() {
  SCOPED_TRACE(std::string(K::name) + " d=" + std::to_string(D));
  for (double h : {1.0, 0.37, 2.5}) {
    const double I = integral<K, D>(h);
    EXPECT_NEAR(I, 1.0, 1e-6) << "h = " << h;
  }
}

TYPED_TEST(KernelTest, IntegratesToOne) {
  check_normalisation<TypeParam, 1>();
  check_normalisation<TypeParam, 2>();
  check_normalisation<TypeParam, 3>();
}

template <class K, int D>
void check_gradient() {
  SCOPED_TRACE(std::string(K::name) + " d=" + std::to_string(D));
  using KN = KernelND<K, D>;
  for (double h : {1.0, 0.6}) {
    // Central differences of float values lose |W| u / eps to rounding (u the unit roundoff), so
    // float takes a wider step, and a bound the step's truncation and that rounding both meet.
    const double hinv = 1 / h, eps = test::by_precision(1e-5, 3e-3) * h;
    const double tol = test::by_precision(1e-6, 5e-4);
    double gmax = 0;
    for (double q : sample_q<K>()) gmax = std::max(gmax, std::fabs(double(KN::grad(Real(q * h), Real(hinv)))));
    ASSERT_GT(gmax, 0);
    for (double q : sample_q<K>()) {
      const double r = q * h;
      const double fd = (double(KN::w(Real(r + eps), Real(hinv))) - double(KN::w(Real(r - eps), Real(hinv)))) / (2 * eps);
      const double g = KN::grad(Real(r), Real(hinv));
      EXPECT_NEAR(g, fd, tol * gmax) << "q = " << q << " h = " << h;
      EXPECT_LE(g, 1e-14 * gmax) << "F = dW/dr must be <= 0, q = " << q;
    }
    EXPECT_NEAR(double(KN::grad(0, Real(hinv))), 0.0, 1e-14 * gmax) << "dW/dr(0) = 0";
  }
}

TYPED_TEST(KernelTest, RadialDerivativeMatchesFiniteDifferences) {
  check_gradient<TypeParam, 1>();
  check_gradient<TypeParam, 2>();
  check_gradient<TypeParam, 3>();
}

template <class K, int D>
void check_dwdh() {
  SCOPED_TRACE(std::string(K::name) + " d=" + std::to_string(D));
  using KN = KernelND<K, D>;
  for (double h : {1.0, 0.6}) {
    const double eps = test::by_precision(1e-5, 3e-3) * h, tol = test::by_precision(1e-6, 5e-4);  // as above
    std::vector<double> qs = sample_q<K>();
    qs.push_back(0.0);
    double dmax = 0;
    for (double q : qs) dmax = std::max(dmax, std::fabs(double(KN::dwdh(Real(q * h), Real(1 / h)))));
    ASSERT_GT(dmax, 0);
    for (double q : qs) {
      const double r = q * h;
      const double fd =
          (double(KN::w(Real(r), Real(1 / (h + eps)))) - double(KN::w(Real(r), Real(1 / (h - eps))))) / (2 * eps);
      EXPECT_NEAR(double(KN::dwdh(Real(r), Real(1 / h))), fd, tol * dmax) << "q = " << q << " h = " << h;
    }
  }
}

TYPED_TEST(KernelTest, SmoothingLengthDerivativeMatchesFiniteDifferences) {
  check_dwdh<TypeParam, 1>();
  check_dwdh<TypeParam, 2>();
  check_dwdh<TypeParam, 3>();
}

template <class K, int D>
void check_continuity() {
  SCOPED_TRACE(std::string(K::name) + " d=" + std::to_string(D));
  using KN = KernelND<K, D>;
  const double h = 0.8, hinv = 1 / h, delta = 1e-10;
  const double w0 = KN::w(0, Real(hinv));
  ASSERT_GT(w0, 0);
  double gmax = 0;
  for (double q : sample_q<K>()) gmax = std::max(gmax, std::fabs(double(KN::grad(Real(q * h), Real(hinv)))));
  std::vector<double> bs = breaks<K>();
  bs.push_back(K::radius);
  for (double b : bs) {
    const double r = b * h;
    const double wl = KN::w(Real(r - delta), Real(hinv)), wr = KN::w(Real(r + delta), Real(hinv));
    EXPECT_NEAR(wl, wr, 1e-8 * w0) << "W jumps at q = " << b;
    const double gl = KN::grad(Real(r - delta), Real(hinv)), gr = KN::grad(Real(r + delta), Real(hinv));
    EXPECT_NEAR(gl, gr, 1e-8 * gmax) << "dW/dr jumps at q = " << b;
    const double dl = KN::dwdh(Real(r - delta), Real(hinv)), dr = KN::dwdh(Real(r + delta), Real(hinv));
    EXPECT_NEAR(dl, dr, 1e-8 * std::fabs(double(KN::dwdh(0, Real(hinv))))) << "dW/dh jumps at q = " << b;
  }
  // W is positive and non-increasing inside the support
  double prev = w0;
  for (int k = 1; k < 1000; ++k) {
    const double w = KN::w(Real(K::radius * h * k / 1000.0), Real(hinv));
    EXPECT_GT(w, 0) << "k = " << k;
    EXPECT_LE(w, prev * (1 + 1e-14)) << "k = " << k;
    prev = w;
  }
}

TYPED_TEST(KernelTest, ContinuousAtPieceBoundaries) {
  check_continuity<TypeParam, 1>();
  check_continuity<TypeParam, 2>();
  check_continuity<TypeParam, 3>();
}

template <class K, int D>
void check_support() {
  SCOPED_TRACE(std::string(K::name) + " d=" + std::to_string(D));
  using KN = KernelND<K, D>;
  for (double h : {1.0, 0.3}) {
    const double hinv = 1 / h;
    const double r = K::radius;
    for (double q : {r, r * (1 + 1e-12), r + 0.25, r * 2, 1e3}) {
      // The kernel sees q as Real(r) Real(1/h), which rounds below the support radius for some h
      // in float (and r (1 + 1e-12) is r there): step r up to where it is at or beyond it.
      Real rq = Real(q * h);
      while (rq * Real(hinv) < Real(K::radius)) rq = std::nextafter(rq, std::numeric_limits<Real>::infinity());
      EXPECT_EQ(double(KN::w(rq, Real(hinv))), 0.0) << "q = " << q;
      EXPECT_EQ(double(KN::grad(rq, Real(hinv))), 0.0) << "q = " << q;
      EXPECT_EQ(double(KN::dwdh(rq, Real(hinv))), 0.0) << "q = " << q;
    }
  }
  EXPECT_EQ(double(KN::radius), double(K::radius));
  EXPECT_EQ(double(KN::norm), double(K::sigma(D)));
}

TYPED_TEST(KernelTest, ZeroBeyondSupport) {
  check_support<TypeParam, 1>();
  check_support<TypeParam, 2>();
  check_support<TypeParam, 3>();
}

TEST(KernelChoice, NamesParseAndVisit) {
  const KernelType all[] = {KernelType::M4,         KernelType::M5,         KernelType::M6,
                            KernelType::WendlandC2, KernelType::WendlandC4, KernelType::WendlandC6};
  for (KernelType k : all) {
    EXPECT_EQ(parse_kernel(kernel_name(k)), k);
    const std::string visited = visit_kernel(k, [](auto kern) { return std::string(decltype(kern)::name); });
    EXPECT_EQ(visited, kernel_name(k));
  }
  EXPECT_EQ(double(kernel_radius(KernelType::M4)), 2.0);
  EXPECT_EQ(double(kernel_radius(KernelType::M5)), 2.5);
  EXPECT_EQ(double(kernel_radius(KernelType::M6)), 3.0);
  EXPECT_EQ(double(kernel_radius(KernelType::WendlandC4)), 2.0);
  EXPECT_THROW(parse_kernel("gaussian"), std::invalid_argument);
}


#if defined(MOTE_HAVE_TRANSPOSE8) || defined(MOTE_HAVE_TRANSPOSE4)
// N records out of order, `stride` doubles apart from `offset` into a pool of distinct values
// (so unaligned, and no slot equals another).
template <int N>
struct ScatteredRecordsN {
  std::vector<Real> pool;
  const Real* rec[N];
  ScatteredRecordsN(int stride, int offset) : pool(static_cast<std::size_t>(N * stride + offset + 8)) {
    for (std::size_t i = 0; i < pool.size(); ++i) pool[i] = Real(0.5) + Real(i) * Real(1.25);
    for (int l = 0; l < N; ++l) rec[l] = pool.data() + offset + stride * ((3 * l + 1) % N);  // 3 is prime to N
  }
  // rows 0 .. nrows of out (row j at out + j * ld) hold slot j of the N records; rows nrows ..
  // maxrows are untouched (still -1)
  void expect_rows(const Real* out, std::size_t ld, int nrows, int maxrows) const {
    for (int j = 0; j < maxrows; ++j)
      for (int l = 0; l < N; ++l) {
        const Real want = j < nrows ? rec[l][j] : Real(-1);
        EXPECT_EQ(out[j * ld + l], want) << "nrows " << nrows << " slot " << j << " record " << l;
      }
  }
};
#endif

#if defined(MOTE_HAVE_TRANSPOSE8)
using ScatteredRecords = ScatteredRecordsN<8>;

// The record transposes of the AVX-512 pair loops against slot-by-slot copies: every slot count
// 1..8, records at unaligned addresses, rows of a padded buffer; exact (pure data movement).
TEST(Transpose8, MatchesSlotBySlotCopy) {
  const ScatteredRecords r(13, 1);
  for (int nrows = 1; nrows <= 8; ++nrows) {
    constexpr std::size_t ld = 24;
    alignas(64) Real out[8 * ld];
    for (Real& o : out) o = Real(-1);
    transpose8_rows(r.rec, nrows, out, ld);
    r.expect_rows(out, ld, nrows, 8);
  }
}

TEST(Transpose8x4, MatchesSlotBySlotCopy) {  // the density's (x, m) records
  const ScatteredRecords r(5, 3);
  __m512d out[4];
  transpose8x4(r.rec, out);
  for (int s = 0; s < 4; ++s) {
    alignas(64) Real lanes[8];
    _mm512_store_pd(lanes, out[s]);
    for (int l = 0; l < 8; ++l) EXPECT_EQ(lanes[l], r.rec[l][s]) << "slot " << s << " record " << l;
  }
}
#elif defined(MOTE_HAVE_TRANSPOSE4)
// The AVX2 counterparts, four records against slot-by-slot copies; exact (pure data movement).
using ScatteredRecords4 = ScatteredRecordsN<4>;

TEST(Transpose4, MatchesSlotBySlotCopy) {  // every row count 1..16 of 16-slot records, rows past nrows untouched
  const ScatteredRecords4 r(16, 1);
  for (int nrows = 1; nrows <= 16; ++nrows) {
    constexpr std::size_t ld = 12;
    alignas(64) Real out[16 * ld];
    for (Real& o : out) o = Real(-1);
    transpose4_rows(r.rec, nrows, out, ld);
    r.expect_rows(out, ld, nrows, 16);
  }
}

TEST(Transpose4x4, MatchesSlotBySlotCopy) {  // the density's (x, m) records, and a block at slot 4
  const ScatteredRecords4 r(9, 3);
  for (int s0 : {0, 4}) {
    __m256d out[4];
    transpose4x4(r.rec, s0, out);
    for (int s = 0; s < 4; ++s) {
      alignas(32) Real lanes[4];
      _mm256_store_pd(lanes, out[s]);
      for (int l = 0; l < 4; ++l) EXPECT_EQ(lanes[l], r.rec[l][s0 + s]) << "slot " << s0 + s << " record " << l;
    }
  }
}
#endif

}  // namespace
}  // namespace mote
