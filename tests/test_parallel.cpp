// Unit tests of the parallel patterns (core/parallel.hpp) on every execution space: parallel_for
// visits each index once, parallel_reduce and parallel_scan match serial loops (and their floating-
// point results are bit-identical to the serial space's), and every launch label reaches the profiler.
#include <atomic>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "harness.hpp"
#include "mote/core/parallel.hpp"

namespace mote {
namespace {

class ParallelTest : public test::EverySpace {};

const std::size_t kSizes[] = {0, 1, 2, 31, 1023, 1024, 1025, 4097, 100000};

std::vector<double> random_doubles(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  // mixed magnitudes so that the summation order shows in the last bits
  for (auto& x : v) x = u(rng) * std::pow(10.0, 6.0 * u(rng));
  return v;
}

TEST_P(ParallelTest, ForVisitsEveryIndexOnce) {
  for (std::size_t n : kSizes) {
    std::unique_ptr<std::atomic<int>[]> hits(new std::atomic<int>[n + 1]);
    for (std::size_t i = 0; i <= n; ++i) hits[i] = 0;
    parallel_for(ex, "test::for", n, [&](std::size_t i) {
      if (i < n) hits[i].fetch_add(1, std::memory_order_relaxed);
      else hits[n].fetch_add(1, std::memory_order_relaxed);  // out of range: must never happen
    });
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) bad += hits[i] != 1;
    EXPECT_EQ(bad, 0u) << "n = " << n;
    EXPECT_EQ(hits[n].load(), 0) << "index >= n visited, n = " << n;
  }
}

TEST_P(ParallelTest, ForWritesDisjointOutput) {
  const std::size_t n = 54321;
  std::vector<std::uint64_t> out(n, 0);
  parallel_for(ex, "test::for", n, [&](std::size_t i) { out[i] = 3 * i + 1; });
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out[i], 3 * i + 1) << i;
}

TEST_P(ParallelTest, ReduceSumOfIntegersIsExact) {
  for (std::size_t n : kSizes) {
    const std::int64_t s = parallel_reduce<Sum<std::int64_t>>(
        ex, "test::reduce", n, [](std::size_t i, std::int64_t& acc) { acc += std::int64_t(i) * i; });
    std::int64_t ref = 0;
    for (std::size_t i = 0; i < n; ++i) ref += std::int64_t(i) * i;
    EXPECT_EQ(s, ref) << "n = " << n;
  }
}

TEST_P(ParallelTest, ReduceSumOfDoublesIsBitIdenticalToSerial) {
  const ExecutionSpace ser = reference();
  for (std::size_t n : kSizes) {
    const std::vector<double> v = random_doubles(n, 42 + n);
    auto body = [&](std::size_t i, double& acc) { acc += v[i]; };
    const double s = parallel_reduce<Sum<double>>(ex, "test::reduce", n, body);
    const double ref = parallel_reduce<Sum<double>>(ser, "test::reduce", n, body);
    EXPECT_EQ(std::memcmp(&s, &ref, sizeof s), 0) << "n = " << n << ": " << s << " vs " << ref;
    // and it is the sum (to rounding) of a plain serial loop
    long double exact = 0, mag = 0;
    for (double x : v) {
      exact += x;
      mag += std::fabs(x);
    }
    EXPECT_LE(std::fabs(double(s - exact)), 1e-12 * double(mag) + 1e-300) << "n = " << n;
  }
}

TEST_P(ParallelTest, ReduceMinMaxMatchSerial) {
  for (std::size_t n : kSizes) {
    const std::vector<double> v = random_doubles(n, 7 + n);
    const double mn = parallel_reduce<Min<double>>(
        ex, "test::min", n, [&](std::size_t i, double& m) { m = v[i] < m ? v[i] : m; });
    const double mx = parallel_reduce<Max<double>>(
        ex, "test::max", n, [&](std::size_t i, double& m) { m = v[i] > m ? v[i] : m; });
    if (n == 0) {
      EXPECT_EQ(mn, std::numeric_limits<double>::max());
      EXPECT_EQ(mx, std::numeric_limits<double>::lowest());
      continue;
    }
    EXPECT_EQ(mn, *std::min_element(v.begin(), v.end())) << "n = " << n;
    EXPECT_EQ(mx, *std::max_element(v.begin(), v.end())) << "n = " << n;
    // integer index of the minimum (Min<size_t> over a predicate, as check_finite uses it)
    const std::size_t imin = static_cast<std::size_t>(std::min_element(v.begin(), v.end()) - v.begin());
    const std::size_t found = parallel_reduce<Min<std::size_t>>(
        ex, "test::min", n, [&](std::size_t i, std::size_t& m) { if (v[i] == mn && i < m) m = i; });
    EXPECT_EQ(found, imin) << "n = " << n;
  }
}

TEST_P(ParallelTest, ScanEqualsSerialExclusiveScan) {
  for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(1023),
                        std::size_t(1024), std::size_t(1025), std::size_t(2048), std::size_t(100000)}) {
    std::mt19937_64 rng(n + 3);
    std::vector<std::uint64_t> c(n);
    for (auto& x : c) x = rng() % 100;
    std::vector<std::uint64_t> out(n + 1, ~std::uint64_t(0));
    std::unique_ptr<std::atomic<int>[]> finals(new std::atomic<int>[n + 1]);
    for (std::size_t i = 0; i <= n; ++i) finals[i] = 0;
    const std::uint64_t total = parallel_scan<std::uint64_t>(
        ex, "test::scan", n, [&](std::size_t i, std::uint64_t& partial, bool final) {
          if (final) {
            out[i] = partial;
            finals[i].fetch_add(1, std::memory_order_relaxed);
          }
          partial += c[i];
        });
    std::uint64_t run = 0;
    std::size_t bad = 0, badfinal = 0;
    for (std::size_t i = 0; i < n; ++i) {
      bad += out[i] != run;
      badfinal += finals[i] != 1;
      run += c[i];
    }
    EXPECT_EQ(bad, 0u) << "n = " << n;
    EXPECT_EQ(badfinal, 0u) << "final pass must visit each index once, n = " << n;
    EXPECT_EQ(total, run) << "n = " << n;
    EXPECT_EQ(out[n], ~std::uint64_t(0)) << "wrote past the end, n = " << n;
  }
}

TEST_P(ParallelTest, ScanOfDoublesIsBitIdenticalToSerial) {
  const ExecutionSpace ser = reference();
  const std::size_t n = 5000;
  const std::vector<double> v = random_doubles(n, 99);
  auto run = [&](const ExecutionSpace& e, std::vector<double>& out) {
    out.assign(n, 0.0);
    return parallel_scan<double>(e, "test::scan", n, [&](std::size_t i, double& partial, bool final) {
      if (final) out[i] = partial;
      partial += v[i];
    });
  };
  std::vector<double> a, b;
  const double ta = run(ex, a), tb = run(ser, b);
  EXPECT_EQ(std::memcmp(&ta, &tb, sizeof ta), 0);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), n * sizeof(double)), 0);
  // and close to a sequential exclusive scan
  long double s = 0, mag = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_LE(std::fabs(double(a[i] - s)), 1e-12 * double(mag) + 1e-300) << i;
    s += v[i];
    mag += std::fabs(v[i]);
  }
}

TEST_P(ParallelTest, LabelsReachTheProfiler) {
  Profiler* prof = ex.profiler();
  ASSERT_NE(prof, nullptr);
  prof->clear();
  std::vector<int> out(3000);
  for (int k = 0; k < 3; ++k)
    parallel_for(ex, "test::label_for", out.size(), [&](std::size_t i) { out[i] = int(i); });
  parallel_for(ex, "test::label_empty", 0, [&](std::size_t) {});
  (void)parallel_reduce<Sum<int>>(ex, "test::label_reduce", out.size(),
                                  [&](std::size_t i, int& s) { s += out[i] & 1; });
  (void)parallel_scan<int>(ex, "test::label_scan", out.size(),
                           [&](std::size_t, int& p, bool) { p += 1; });
  const auto& e = prof->entries();
  ASSERT_TRUE(e.count("test::label_for"));
  EXPECT_EQ(e.at("test::label_for").calls, 3);
  ASSERT_TRUE(e.count("test::label_empty"));
  EXPECT_EQ(e.at("test::label_empty").calls, 1);
  ASSERT_TRUE(e.count("test::label_reduce"));
  EXPECT_EQ(e.at("test::label_reduce").calls, 1);
  ASSERT_TRUE(e.count("test::label_scan"));
  EXPECT_EQ(e.at("test::label_scan").calls, 1);
  for (const auto& kv : e) EXPECT_GE(kv.second.seconds, 0.0) << kv.first;
  EXPECT_EQ(e.size(), 4u);
  // another space keeps its own timers
  const ExecutionSpace other = test::SpaceSpec{GetParam().backend, GetParam().threads}.make();
  EXPECT_TRUE(other.profiler()->entries().empty());
}

TEST_P(ParallelTest, SpaceReportsItsBackendAndThreads) {
  EXPECT_EQ(ex.backend(), GetParam().backend);
  EXPECT_EQ(ex.concurrency(), GetParam().threads);
  EXPECT_EQ(ex.describe(), std::string(backend_name(GetParam().backend)) + " x" +
                               std::to_string(GetParam().threads));
  EXPECT_TRUE(backend_enabled(ex.backend()));
}

MOTE_INSTANTIATE_EVERY_SPACE(ParallelTest);

TEST(ExecutionSpaceTest, BackendNamesRoundTrip) {
  for (Backend b : {Backend::Serial, Backend::Threads, Backend::OpenMP, Backend::Cuda})
    EXPECT_EQ(parse_backend(backend_name(b)), b);
  EXPECT_THROW(parse_backend("opencl"), std::invalid_argument);
  for (Backend b : {Backend::Threads, Backend::OpenMP, Backend::Cuda})
    if (!backend_enabled(b)) {
      EXPECT_THROW(ExecutionSpace::create(b, 1), std::invalid_argument);
    }
  EXPECT_FALSE(test::all_spaces().empty());
  EXPECT_EQ(ExecutionSpace::serial().concurrency(), 1);
  EXPECT_EQ(ExecutionSpace::create(Backend::Serial, 8).concurrency(), 1);
}

}  // namespace
}  // namespace mote
