// Tests of the device backend (backends/cuda, physics/cuda/loops.cu): the runtime reports why no
// device is usable (runs everywhere); with a GPU, the patterns (radix sort, scan, reductions)
// against host references, and one evaluation of the density, hydro force and MHD loops on the
// device against the same functors on the CPU (serial space), relative 1e-12 in double, on a
// jittered periodic 3D box. Without a GPU the device tests skip with the runtime's reason.
// ctest label: device.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "device_harness.hpp"
#include "harness.hpp"
#include "mote/backends/build_config.hpp"
#include "mote/backends/device.hpp"
#include "mote/backends/device_fields.hpp"
#include "mote/backends/device_for.hpp"
#include "mote/backends/device_neighbours.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/parallel.hpp"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/mhd/force.hpp"

namespace mote {
namespace {

TEST(DeviceRuntime, SaysWhyNoDeviceIsUsed) {
  const int n = device::count();
  EXPECT_GE(n, 0);
  EXPECT_FALSE(device::why().empty());
#if !defined(MOTE_TEST_DEVICE_BUILT)
  EXPECT_FALSE(device::built());
  EXPECT_THROW(device::allocate(8), std::runtime_error);
#endif
  std::cout << "device backend built: " << device::built() << ", devices: " << n << " (" << device::why() << ")\n";
}

// The count of device memory: an array adds its bytes while it lives and the peak keeps the most;
// a request the device cannot meet throws, naming its size, and leaves the count as it was (on a
// GPU with the pool, after the pool has handed its cached memory back and the request is retried).
TEST(DeviceRuntime, CountsTheMemoryItsArraysHold) {
  MOTE_REQUIRE_DEVICE();
  const std::size_t base = device::memory_use().bytes;
  device::reset_memory_peak();
  EXPECT_EQ(device::memory_use().peak_bytes, base);
  {
    device::Array<double> a(1000);
    device::Array<std::uint32_t> b(10);
    EXPECT_EQ(device::memory_use().bytes, base + 8040);
    a = device::Array<double>(10);  // made before the old one goes: 8120 bytes for a moment
    EXPECT_EQ(device::memory_use().bytes, base + 120);
    device::Array<double> empty(0);
    EXPECT_EQ(device::memory_use().bytes, base + 120);
  }
  EXPECT_EQ(device::memory_use().bytes, base);
  EXPECT_EQ(device::memory_use().peak_bytes, base + 8120);
  const std::size_t huge = std::size_t(1) << 52;  // 4 PiB
  try {
    device::Array<unsigned char> too_big(huge);
    ADD_FAILURE() << "an array of 4 PiB was allocated";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("allocate " + std::to_string(huge) + " bytes"), std::string::npos) << e.what();
  }
  EXPECT_EQ(device::memory_use().bytes, base);
  device::Array<double> after(1000);  // the device still serves requests
  EXPECT_EQ(device::memory_use().bytes, base + 8000);
  std::cout << "device memory pooled: " << device::pooled() << "\n";
}

// The runtime's switches (MOTE_DEVICE_POOL, MOTE_DEVICE_SYNC) take 0 or 1; unset or empty, their
// default; anything else is refused with the variable's name.
TEST(DeviceRuntime, SwitchesTakeZeroOrOne) {
#if defined(MOTE_TEST_DEVICE_BUILT)
  const char* key = "MOTE_TEST_DEVICE_SWITCH";
  unsetenv(key);
  EXPECT_TRUE(device::detail::env_switch(key, true));
  EXPECT_FALSE(device::detail::env_switch(key, false));
  setenv(key, "", 1);
  EXPECT_TRUE(device::detail::env_switch(key, true));
  setenv(key, "0", 1);
  EXPECT_FALSE(device::detail::env_switch(key, true));
  setenv(key, "1", 1);
  EXPECT_TRUE(device::detail::env_switch(key, false));
  setenv(key, "off", 1);
  try {
    device::detail::env_switch(key, true);
    ADD_FAILURE() << key << "=off was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "environment variable MOTE_TEST_DEVICE_SWITCH: expected 0 or 1, got 'off'");
  }
  unsetenv(key);
#else
  GTEST_SKIP() << device::why();
#endif
}

#if MOTE_DEVICE_EMULATION
// The emulation runs a loop in the order MOTE_EMULATION_LOOPS asks (device_for.hpp), read at each
// launch: forward, reverse, or interleaved over 4 threads (index i on the thread of i mod 4, each
// index once, the loop's writes seen after it returns); anything else is refused with the
// variable's name. scripts/device_emulation.sh runs the device tests reversed as well, and
// scripts/device_race_check.sh over threads under ThreadSanitizer.
TEST(DeviceEmulation, LoopsRunInTheOrderAsked) {
  const char* key = "MOTE_EMULATION_LOOPS";
  const ScopedEnv restore(key, "forward");  // put back as it was however the test ends
  constexpr std::size_t n = 103;
  std::vector<std::size_t> order;
  auto record = [&](const char* value) {
    setenv(key, value, 1);
    order.clear();
    device::parallel_for(n, [&](std::size_t i) { order.push_back(i); });
  };
  std::vector<std::size_t> up(n);
  std::iota(up.begin(), up.end(), std::size_t(0));
  record("forward");
  EXPECT_EQ(order, up);
  record("");
  EXPECT_EQ(order, up);
  record("reverse");
  EXPECT_EQ(order, std::vector<std::size_t>(up.rbegin(), up.rend()));

  setenv(key, "threads", 1);
  std::vector<std::thread::id> by(n);
  std::vector<int> visits(n, 0);
  device::parallel_for(n, [&](std::size_t i) {  // each iteration writes its own slots only
    by[i] = std::this_thread::get_id();
    ++visits[i];
  });
  EXPECT_EQ(visits, std::vector<int>(n, 1));
  for (std::size_t i = 4; i < n; ++i) EXPECT_EQ(by[i], by[i % 4]) << i;
  for (std::size_t a = 0; a < 4; ++a)
    for (std::size_t b = a + 1; b < 4; ++b) EXPECT_NE(by[a], by[b]);
  EXPECT_EQ(by[0], std::this_thread::get_id());  // the caller takes the first share

  setenv(key, "sideways", 1);
  try {
    device::parallel_for(n, [](std::size_t) {});
    ADD_FAILURE() << "MOTE_EMULATION_LOOPS=sideways was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MOTE_EMULATION_LOOPS"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sideways"), std::string::npos) << e.what();
  }
}
#endif

TEST(DevicePatterns, SortScanAndReduceMatchTheHost) {
  MOTE_REQUIRE_DEVICE();
  std::mt19937_64 rng(3);
  const std::size_t n = 100003;
  std::vector<std::uint64_t> keys(n);
  std::vector<std::uint32_t> vals(n);
  for (std::size_t i = 0; i < n; ++i) {
    keys[i] = rng() % 5000;  // ties: the sort must be stable
    vals[i] = static_cast<std::uint32_t>(i);
  }
  device::Array<std::uint64_t> dk(keys);
  device::Array<std::uint32_t> dv(vals);
  device::sort_pairs(dk.data(), dv.data(), n);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  EXPECT_EQ(dv.host(), order);

  std::vector<std::uint32_t> cnt(n);
  for (auto& c : cnt) c = static_cast<std::uint32_t>(rng() % 100);
  device::Array<std::uint32_t> dc(cnt);
  device::Array<std::uint64_t> doff(n + 1);
  device::exclusive_scan(dc.data(), doff.data(), n);
  std::vector<std::uint64_t> off(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) off[i + 1] = off[i] + cnt[i];
  EXPECT_EQ(doff.host(), off);
  cnt[n / 3] = 4000000000u;  // counts beyond the 31 bits of an int
  dc.upload(cnt.data(), n);
  EXPECT_EQ(device::reduce_max(dc.data(), n), 4000000000u);
  EXPECT_EQ(device::reduce_max(dc.data(), 0), 0u);

  std::vector<double> v(n);
  for (auto& x : v) x = test::uniform(rng, -1, 1);
  device::Array<double> dd(v);
  const double s1 = device::reduce_sum(dd.data(), n), s2 = device::reduce_sum(dd.data(), n);
  EXPECT_EQ(s1, s2);  // a fixed tree: the same bits every time
  double ref = 0, vmax = v[0];
  for (double x : v) ref += x, vmax = std::max(vmax, x);
  EXPECT_NEAR(s1, ref, 1e-12 * n);
  EXPECT_EQ(device::reduce_max(dd.data(), n), vmax);
}

// A jittered periodic 12^3 box with varied masses, velocities, energies and a smooth field; the
// neighbour list and the first density pass on the CPU.
struct Box3 {
  std::size_t n = 0;
  Box<3> box;
  std::vector<Real> x[3], v[3], B[3], m, h, rlist, u, P, cs, rho, omega, psi, alphaB, zero;
  NeighbourList<3> list;
  Box3() {
    for (int d = 0; d < 3; ++d) {
      box.lo[d] = 0;
      box.hi[d] = 1;
      box.periodic[d] = true;
    }
    const int np = 12;
    const auto lat = test::lattice<3>(np, box);
    n = lat.size();
    std::mt19937_64 rng(7);
    for (int d = 0; d < 3; ++d) x[d].resize(n), v[d].resize(n), B[d].resize(n);
    m.resize(n), h.resize(n), u.resize(n), zero.assign(n, 0), psi.resize(n), alphaB.resize(n);
    const Real dx = Real(1) / np;
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) {
        Real xi = lat.x[d][i] + Real(0.2) * dx * test::uniform(rng, -1, 1);
        x[d][i] = xi - std::floor(xi);
        v[d][i] = test::uniform(rng, -0.4, 0.4);
      }
      B[0][i] = Real(0.3) * std::sin(2 * M_PI * x[1][i]);
      B[1][i] = Real(0.3) * std::sin(2 * M_PI * x[2][i]) + Real(0.1);
      B[2][i] = Real(0.2) * std::cos(2 * M_PI * x[0][i]);
      m[i] = Real((1 + 0.3 * test::uniform(rng, -1, 1)) / n);
      h[i] = Real(1.2) * dx * test::uniform(rng, 0.9, 1.1);
      u[i] = test::uniform(rng, 0.5, 1.5);
      psi[i] = Real(0.01) * test::uniform(rng, -1, 1);
      alphaB[i] = test::uniform(rng, 0, 1);
    }
    rlist.resize(n);
    for (std::size_t i = 0; i < n; ++i) rlist[i] = 2 * h[i] * Real(1.5);
    const Real* xp[3] = {x[0].data(), x[1].data(), x[2].data()};
    list.build(ExecutionSpace::serial(), xp, rlist.data(), n, box);
  }
};

// Device copies of host arrays, kept alive for a test.
struct Mirror {
  std::vector<device::Array<Real>> reals;
  std::vector<device::Array<std::uint8_t>> bytes;
  device::Array<std::uint64_t> off;
  device::Array<LocalIndex> nbr;
  Real* of(const std::vector<Real>& v) { return reals.emplace_back(v).data(); }
  Real* blank(std::size_t n) { return reals.emplace_back(std::vector<Real>(n, Real(0))).data(); }
  // the list on the device, pointed to by f.off and f.nbr
  template <class F>
  void list(const NeighbourList<3>& l, F& f) {
    off = device::Array<std::uint64_t>(l.offsets(), l.size() + 1);
    nbr = device::Array<LocalIndex>(l.indices(), l.total());
    f.off = off.data(), f.nbr = nbr.data();
  }
};

std::vector<Real> host_copy(const Real* dev, std::size_t n) {
  std::vector<Real> h(n);
  device::to_host(h.data(), dev, n * sizeof(Real));
  return h;
}

void expect_close(const std::vector<Real>& dev, const std::vector<Real>& cpu, double rel, const char* what) {
  ASSERT_EQ(dev.size(), cpu.size());
  double scale = 0, worst = 0;
  for (Real c : cpu) scale = std::max(scale, std::fabs(double(c)));
  for (std::size_t i = 0; i < cpu.size(); ++i) worst = std::max(worst, std::fabs(double(dev[i]) - double(cpu[i])));
  EXPECT_LE(worst, rel * scale) << what << ": max |device - cpu| " << worst << " against max |cpu| " << scale;
  std::cout << what << ": max |device - cpu| / max |cpu| = " << (scale > 0 ? worst / scale : worst) << "\n";
}

// The density loop over the box's host arrays, writing h, rho, Omega and the status given.
DensityFunctor<3, M4Kernel> density_functor(Box3& s, Real* h, Real* rho, Real* omega, std::uint8_t* st) {
  DensityFunctor<3, M4Kernel> f;
  for (int d = 0; d < 3; ++d) f.x[d] = s.x[d].data();
  f.m = s.m.data(), f.rlist = s.rlist.data(), f.off = s.list.offsets(), f.nbr = s.list.indices(), f.box = s.box;
  f.hfact = Real(1.2), f.tol = Real(1e-10), f.maxit = 50;
  f.h = h, f.rho = rho, f.omega = omega, f.status = st;
  return f;
}

TEST(DeviceLoops, DensityMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  Box3 s;
  std::vector<Real> h = s.h, rho(s.n), omega(s.n);
  std::vector<std::uint8_t> st(s.n);
  const DensityFunctor<3, M4Kernel> f = density_functor(s, h.data(), rho.data(), omega.data(), st.data());
  Mirror mr;
  DensityFunctor<3, M4Kernel> g = f;
  for (int d = 0; d < 3; ++d) g.x[d] = mr.of(s.x[d]);
  g.m = mr.of(s.m), g.rlist = mr.of(s.rlist), g.h = mr.of(s.h), g.rho = mr.blank(s.n), g.omega = mr.blank(s.n);
  mr.list(s.list, g);
  device::Array<std::uint8_t> dst(s.n);
  g.status = dst.data();
  parallel_for(ExecutionSpace::serial(), "density", s.n, f);
  device::parallel_for(s.n, g);
  EXPECT_EQ(dst.host(), st);
  expect_close(host_copy(g.h, s.n), h, 1e-12, "h");
  expect_close(host_copy(g.rho, s.n), rho, 1e-12, "rho");
  expect_close(host_copy(g.omega, s.n), omega, 1e-12, "omega");
}

// The CPU's density, then P and c_s of an ideal gas, shared by the force tests.
void cpu_density(Box3& s) {
  s.rho.assign(s.n, 0), s.omega.assign(s.n, 0);
  std::vector<std::uint8_t> st(s.n);
  parallel_for(ExecutionSpace::serial(), "density", s.n,
               density_functor(s, s.h.data(), s.rho.data(), s.omega.data(), st.data()));
  s.P.resize(s.n), s.cs.resize(s.n);
  for (std::size_t i = 0; i < s.n; ++i) {
    s.P[i] = Real(2) / 3 * s.rho[i] * s.u[i];
    s.cs[i] = std::sqrt(Real(5) / 3 * s.P[i] / s.rho[i]);
  }
}

using ForceM4 = HydroForceFunctor<3, M4Kernel, DustTerms::None>;

// The hydro force functor on the CPU arrays of s, writing into out (a, du/dt, v_sig, div v).
struct ForceOut {
  std::vector<Real> a[3], dudt, vsig, divv;
  explicit ForceOut(std::size_t n) {
    for (auto& c : a) c.assign(n, 0);
    dudt.assign(n, 0), vsig.assign(n, 0), divv.assign(n, 0);
  }
};
ForceM4 cpu_force(Box3& s, ForceOut& o, const Real* alpha) {
  ForceM4 f;
  for (int d = 0; d < 3; ++d) f.x[d] = s.x[d].data(), f.v[d] = s.v[d].data(), f.acc[d] = o.a[d].data();
  f.m = s.m.data(), f.h = s.h.data(), f.rho = s.rho.data(), f.omega = s.omega.data(), f.P = s.P.data();
  f.cs = s.cs.data(), f.u = s.u.data(), f.alpha = alpha, f.alpha_const = 1, f.beta = 2, f.alpha_u = 1;
  f.off = s.list.offsets(), f.nbr = s.list.indices(), f.box = s.box;
  f.dudt = o.dudt.data(), f.vsigmax = o.vsig.data(), f.divv_out = o.divv.data();
  return f;
}

// The record path one pair at a time (the device's form of it) against the array path, both on
// the CPU: the same sums to rounding (the support tests on 1/h, 2/(rho_a + rho_b)), with a
// constant and a per-particle viscosity parameter. Runs in every build.
TEST(HydroForceRecords, ScalarRecordPathMatchesTheArrayPath) {
  Box3 s;
  cpu_density(s);
  std::mt19937_64 rng(11);
  std::vector<Real> alpha(s.n);
  for (auto& x : alpha) x = test::uniform(rng, 0.1, 1);
  for (const Real* al : {static_cast<const Real*>(nullptr), static_cast<const Real*>(alpha.data())}) {
    ForceOut ref(s.n), got(s.n);
    ForceM4 f = cpu_force(s, ref, al);
    parallel_for(ExecutionSpace::serial(), "force", s.n, f);  // rec unset: the array path
    ForceM4 g = cpu_force(s, got, al);
    std::vector<Real> rec(s.n * ForceM4::stride);
    for (std::size_t a = 0; a < s.n; ++a) g.pack(a, rec.data());
    g.rec = rec.data();
    parallel_for(ExecutionSpace::serial(), "force", s.n, ForceFromRecords<ForceM4>{g});
    const double tol = test::by_precision(1e-12, 1e-5);  // float: measured <= 2.7e-7
    for (int d = 0; d < 3; ++d) expect_close(got.a[d], ref.a[d], tol, "a");
    expect_close(got.dudt, ref.dudt, tol, "du/dt");
    expect_close(got.vsig, ref.vsig, tol, "v_sig");
    expect_close(got.divv, ref.divv, tol, "div v");
    double amax = 0;
    for (std::size_t i = 0; i < s.n; ++i) amax = std::max(amax, double(std::fabs(ref.a[0][i])));
    EXPECT_GT(amax, 0) << "the force is not trivially zero";
  }
}

// One evaluation of the hydro force on the device against the CPU's array path: from the field
// arrays (records = false) or from neighbour records the device packs (PackRecords, the form
// MOTE_DEVICE_FORCE_RECORDS=1 runs).
void device_force_matches_the_cpu(bool records) {
  Box3 s;
  cpu_density(s);
  ForceOut ref(s.n);
  ForceM4 f = cpu_force(s, ref, nullptr);
  Mirror mr;
  ForceM4 g = f;
  for (int d = 0; d < 3; ++d) g.x[d] = mr.of(s.x[d]), g.v[d] = mr.of(s.v[d]), g.acc[d] = mr.blank(s.n);
  g.m = mr.of(s.m), g.h = mr.of(s.h), g.rho = mr.of(s.rho), g.omega = mr.of(s.omega), g.P = mr.of(s.P);
  g.cs = mr.of(s.cs), g.u = mr.of(s.u), g.dudt = mr.blank(s.n), g.vsigmax = mr.blank(s.n), g.divv_out = mr.blank(s.n);
  mr.list(s.list, g);
  g.rec = nullptr;  // the device reads the arrays
  if (records) {
    Real* rec = mr.blank(s.n * ForceM4::stride);
    device::parallel_for(s.n, PackRecords<ForceM4>{g, rec});
    g.rec = rec;
  }
  parallel_for(ExecutionSpace::serial(), "force", s.n, f);  // rec unset: the scalar loop on the CPU too
  if (records) device::parallel_for(s.n, ForceFromRecords<ForceM4>{g});
  else device::parallel_for(s.n, g);
  auto back = [&](const Real* p) { return host_copy(p, s.n); };
  for (int d = 0; d < 3; ++d) expect_close(back(g.acc[d]), ref.a[d], 1e-12, "a");
  expect_close(back(g.dudt), ref.dudt, 1e-12, "du/dt");
  expect_close(back(g.vsigmax), ref.vsig, 1e-12, "v_sig");
  expect_close(back(g.divv_out), ref.divv, 1e-12, "div v");
}

TEST(DeviceLoops, HydroForceMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  device_force_matches_the_cpu(false);
}

TEST(DeviceLoops, HydroForceFromRecordsMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  device_force_matches_the_cpu(true);
}

TEST(DeviceLoops, MhdForceMatchesTheCpu) {
  MOTE_REQUIRE_DEVICE();
  Box3 s;
  cpu_density(s);
  using F = MhdForceFunctor<3, M4Kernel>;
  std::vector<Real> rfac(s.n), hinv(s.n), cfast(s.n);
  for (std::size_t i = 0; i < s.n; ++i) {
    rfac[i] = 1 / (s.omega[i] * s.rho[i] * s.rho[i]);
    hinv[i] = 1 / s.h[i];
    const Real B2 = s.B[0][i] * s.B[0][i] + s.B[1][i] * s.B[1][i] + s.B[2][i] * s.B[2][i];
    cfast[i] = std::sqrt(s.cs[i] * s.cs[i] + B2 / s.rho[i]);
  }
  F f;
  std::vector<Real> a[3], dB[3], curl[3], dpsi(s.n), divB(s.n), alpha_out(s.n), dudt(s.n, 0), divv(s.n, Real(0.1));
  for (int d = 0; d < 3; ++d) {
    f.x[d] = s.x[d].data(), f.v[d] = s.v[d].data(), f.B[d] = s.B[d].data();
    a[d].assign(s.n, 0), dB[d].assign(s.n, 0), curl[d].assign(s.n, 0);
    f.acc[d] = a[d].data(), f.dB[d] = dB[d].data(), f.curlB[d] = curl[d].data();
  }
  f.psi = s.psi.data(), f.m = s.m.data(), f.h = s.h.data(), f.rho = s.rho.data(), f.omega = s.omega.data();
  f.cfast = cfast.data(), f.divv = divv.data(), f.alpha_in = s.alphaB.data(), f.rfac = rfac.data(), f.hinv = hinv.data();
  f.off = s.list.offsets(), f.nbr = s.list.indices(), f.box = s.box, f.ch = Real(1.5);
  f.p.enabled = true;
  f.dpsi = dpsi.data(), f.divB = divB.data(), f.alpha_out = alpha_out.data(), f.dudt = dudt.data();
  Mirror mr;
  F g = f;
  for (int d = 0; d < 3; ++d) {
    g.x[d] = mr.of(s.x[d]), g.v[d] = mr.of(s.v[d]), g.B[d] = mr.of(s.B[d]);
    g.acc[d] = mr.blank(s.n), g.dB[d] = mr.blank(s.n), g.curlB[d] = mr.blank(s.n);
  }
  g.psi = mr.of(s.psi), g.m = mr.of(s.m), g.h = mr.of(s.h), g.rho = mr.of(s.rho), g.omega = mr.of(s.omega);
  g.cfast = mr.of(cfast), g.divv = mr.of(divv), g.alpha_in = mr.of(s.alphaB), g.rfac = mr.of(rfac), g.hinv = mr.of(hinv);
  g.dpsi = mr.blank(s.n), g.divB = mr.blank(s.n), g.alpha_out = mr.blank(s.n), g.dudt = mr.blank(s.n);
  mr.list(s.list, g);
  parallel_for(ExecutionSpace::serial(), "mhd", s.n, f);  // the scalar pass on the CPU
  device::parallel_for(s.n, g);
  auto back = [&](const Real* p) { return host_copy(p, s.n); };
  for (int d = 0; d < 3; ++d) {
    expect_close(back(g.acc[d]), a[d], 1e-12, "a_mag");
    expect_close(back(g.dB[d]), dB[d], 1e-12, "dB/dt");
    expect_close(back(g.curlB[d]), curl[d], 1e-12, "curl B");
  }
  expect_close(back(g.divB), divB, 1e-12, "div B");
  expect_close(back(g.dpsi), dpsi, 1e-12, "d psi/dt");
  expect_close(back(g.alpha_out), alpha_out, 1e-12, "alpha_B");
  expect_close(back(g.dudt), dudt, 1e-12, "resistive heating");
}

// The device list against the host's, entry for entry: positions and radii of a jittered lattice
// (radii spread over 0.6-1.8x, so pairs reached only by the larger radius occur and the grid rule
// takes cells of the smallest radius), periodic and open boxes, 1-3D, and a 1D box so small that
// the search spans it (minimum image). The particles come in the lattice's order (in 2D and 3D a
// cell's particles are not consecutive, so the fill's lists need the sort) or, with morton, in
// Morton order on the list's grid, as the solver orders them at every rebuild: there the fill
// writes each list sorted wherever a particle's candidates span at most 27 cells, and
// expect_in_fill says whether the whole list must have come out so. The list is built three times
// by one device list: first with the count pass (no earlier build bounds the lists), then in one
// pass with the first build's bound where the padding rule allows it (a padded array of at most
// twice the last list plus 8 entries a particle; radii spread wide make the longest lists too long
// for it), then with set_sort_always, which must give the same list through the sort. With grow,
// two more builds with every radius 1.25x longer: the first must find lists beyond the bound and
// fall back to the fill, the second take the new bound; both must be the host's list for those
// radii. Between them, two builds with a bound set at the edges (set_next_bound): the longest
// list's length, which it fills to the last entry, and one less, which must send it to the fill.
// Returns which ways the checked builds went, for the callers' assertions.
struct PassesSeen {
  int count_then_fill = 0, one = 0, one_then_fill = 0;
};
template <int D>
PassesSeen same_list(int np, bool periodic, double spread, std::uint64_t seed, bool morton = false,
                     int expect_in_fill = -1, bool grow = false) {
  Box<D> box;
  for (int d = 0; d < D; ++d) box.lo[d] = 0, box.hi[d] = 1, box.periodic[d] = periodic;
  const auto lat = test::lattice<D>(np, box);
  const std::size_t n = lat.size();
  std::mt19937_64 rng(seed);
  std::vector<Real> x[D], rad(n);
  for (int d = 0; d < D; ++d) x[d].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) {
      Real xi = lat.x[d][i] + Real(0.3) / np * test::uniform(rng, -1, 1);
      x[d][i] = periodic ? xi - std::floor(xi) : xi;
    }
    rad[i] = Real(2.4) / np * test::uniform(rng, 1 - spread, 1 + spread);
  }
  const Real* xp[D];
  for (int d = 0; d < D; ++d) xp[d] = x[d].data();
  if (morton) {
    const CellGrid<D> grid = NeighbourList<D>::make_grid(ExecutionSpace::serial(), xp, rad.data(), n, box);
    const std::vector<LocalIndex> order = NeighbourList<D>::morton_order(ExecutionSpace::serial(), xp, n, grid, nullptr);
    auto permute = [&](std::vector<Real>& v) {
      std::vector<Real> w(n);
      for (std::size_t i = 0; i < n; ++i) w[i] = v[order[i]];
      v = std::move(w);
    };
    for (int d = 0; d < D; ++d) permute(x[d]), xp[d] = x[d].data();
    permute(rad);
  }
  NeighbourList<D> host;
  host.build(ExecutionSpace::serial(), xp, rad.data(), n, box);
  std::vector<device::Array<Real>> dx;
  const Real* dxp[D];
  for (int d = 0; d < D; ++d) dxp[d] = dx.emplace_back(x[d]).data();
  device::Array<Real> drad(rad);
  device::NeighbourList<D> dev;
  using Passes = typename device::NeighbourList<D>::Passes;
  auto passes_name = [](Passes p) {
    return p == Passes::count_then_fill ? "count and fill" : p == Passes::one ? "one pass" : "one pass, then the fill";
  };
  PassesSeen seen;
  // the padding rule (device_neighbours.hpp): one pass where the last build's longest list, with
  // its margin, pads to at most twice its list plus 8 entries a particle
  auto bounded = [&] {
    const std::uint64_t l = dev.longest(), cap = l + l / 8 + 4;
    return l > 0 && n * cap <= 2 * dev.total() + 8 * n;
  };
  // the device list's offsets and entries against ref's; returns its longest list
  auto expect_same = [&](const NeighbourList<D>& ref, const std::string& what) {
    std::vector<std::uint64_t> off(n + 1);
    std::vector<LocalIndex> idx(dev.total());
    device::to_host(off.data(), dev.offsets(), off.size() * sizeof(std::uint64_t));
    device::to_host(idx.data(), dev.indices(), idx.size() * sizeof(LocalIndex));
    EXPECT_TRUE(std::equal(off.begin(), off.end(), ref.offsets())) << D << "D, " << what;
    EXPECT_TRUE(std::equal(idx.begin(), idx.end(), ref.indices())) << D << "D, " << what;
    std::uint32_t longest = 0;
    for (std::size_t i = 0; i < n; ++i) longest = std::max(longest, static_cast<std::uint32_t>(off[i + 1] - off[i]));
    return longest;
  };
  // Every build, with the device memory it holds (device::memory_use): after it, exactly the new
  // list's offsets and entries and its binning (cell starts and particles), the last build's all
  // released; at its peak, beyond those, only the padded rows of a one pass (cap entries a
  // particle), the counts and sortedness flags (12 bytes a particle), the cells' largest radii (8
  // bytes a cell) and, where the lists are sorted after the fill, the fill's own list. Exact in the
  // emulation, whose host patterns need no scratch. On a GPU the libraries' scratch comes on top:
  // where no sort of the lists runs, the radix sort's and the scan's, a small part of the bound
  // (1/16 of it is allowed); where one runs, the segmented sort's, whose size is CUB's affair, so
  // there the GPU checks the bytes after the build alone.
  auto list_bytes = [&] {
    if (!dev.offsets()) return std::size_t(0);
    return (n + 1) * sizeof(std::uint64_t) + dev.total() * sizeof(LocalIndex) +
           (dev.grid().ncells() + 1) * sizeof(std::uint64_t) + n * sizeof(LocalIndex);
  };
  auto build = [&](const device::Array<Real>& r, std::uint64_t cap, const std::string& what) {
    const std::size_t before = device::memory_use().bytes, last = list_bytes();
    device::reset_memory_peak();
    dev.build(dxp, r.data(), n, box);
    const device::MemoryUse m = device::memory_use();
    EXPECT_EQ(m.bytes, before - last + list_bytes()) << D << "D, " << what << ": the device list's memory after its build";
    const bool padded = dev.passes() != Passes::count_then_fill;
    std::size_t bound = 12 * n + 8 * dev.grid().ncells() +
                        std::max(padded ? n * cap * sizeof(LocalIndex) : 0, dev.sorted_in_fill() ? 0 : dev.total() * sizeof(LocalIndex));
#if !MOTE_DEVICE_EMULATION
    if (!dev.sorted_in_fill()) return;
    bound += bound / 16 + 65536;
#endif
    // (the peak counts from the start, where the last build's lists were still held)
    EXPECT_LE(m.peak_bytes, std::max(before, m.bytes + bound)) << D << "D, " << what << ": the build's peak beyond its list";
  };
  // build k: the device list for radii r, against the host's list for them; fits: a list as long
  // as the last build's longest, with its margin, holds every one of this build's
  auto check = [&](int k, const device::Array<Real>& r, const NeighbourList<D>& ref, bool sort_always, bool fits) {
    const Passes want = !bounded() ? Passes::count_then_fill : fits ? Passes::one : Passes::one_then_fill;
    const std::uint64_t l = dev.longest();
    dev.set_sort_always(sort_always);
    build(r, l + l / 8 + 4, "build " + std::to_string(k));
    EXPECT_EQ(static_cast<int>(dev.passes()), static_cast<int>(want)) << D << "D, build " << k;
    const Passes got = dev.passes();
    (got == Passes::count_then_fill ? seen.count_then_fill : got == Passes::one ? seen.one : seen.one_then_fill)++;
    ASSERT_EQ(dev.total(), ref.total()) << D << "D, periodic " << periodic << ", build " << k;
    EXPECT_EQ(dev.longest(), expect_same(ref, "build " + std::to_string(k))) << D << "D, build " << k;
    if (sort_always) {
      EXPECT_FALSE(dev.sorted_in_fill());
    } else if (expect_in_fill >= 0 && &r == &drad) {  // the Morton order is on the grid for rad
      EXPECT_EQ(dev.sorted_in_fill(), expect_in_fill == 1) << D << "D, morton " << morton << ", build " << k;
    }
    std::cout << D << "D periodic " << periodic << (morton ? ", Morton order" : ", lattice order") << ", build " << k
              << " (" << passes_name(dev.passes()) << "): " << n << " particles, " << ref.total() << " entries, same list"
              << (sort_always            ? " (sorted after the fill)"
                  : dev.sorted_in_fill() ? " (sorted by the fill)"
                                         : " (the fill's lists sorted after it)")
              << "\n";
  };
  check(1, drad, host, false, true);
  EXPECT_EQ(seen.count_then_fill, 1) << "a first build has no bound";
  check(2, drad, host, false, true);
  check(3, drad, host, true, true);
  // the bound's edges: lists exactly as long as the bound fit; one entry longer, the fill
  {
    const std::uint32_t longest = dev.longest();
    for (const std::uint32_t cap : {longest, longest - 1}) {
      dev.set_next_bound(cap);
      dev.set_sort_always(false);
      build(drad, cap, "bound " + std::to_string(cap));
      EXPECT_EQ(static_cast<int>(dev.passes()), static_cast<int>(cap == longest ? Passes::one : Passes::one_then_fill))
          << D << "D, bound " << cap << " for a longest list of " << longest;
      EXPECT_EQ(dev.total(), host.total()) << D << "D, bound " << cap;
      if (dev.total() == host.total()) expect_same(host, "bound " + std::to_string(cap));
    }
  }
  if (grow) {
    std::vector<Real> rad2(rad);
    for (auto& r : rad2) r *= Real(1.25);
    NeighbourList<D> host2;
    host2.build(ExecutionSpace::serial(), xp, rad2.data(), n, box);
    EXPECT_GT(host2.total(), host.total() * 3 / 2);  // ~1.25^D: beyond the bound's 1/8 margin
    const device::Array<Real> drad2(rad2);
    check(4, drad2, host2, false, false);
    check(5, drad2, host2, false, true);
  }
  dev.set_count_always(true);
  build(drad, 0, "count always");
  EXPECT_EQ(static_cast<int>(dev.passes()), static_cast<int>(Passes::count_then_fill)) << "set_count_always";
  EXPECT_EQ(dev.total(), host.total());
  return seen;
}

TEST(DeviceNeighbours, SameListAsTheHost) {
  MOTE_REQUIRE_DEVICE();
  // radii within 10 %: the second build takes one pass, and 1.25x longer radii overflow its bound
  const PassesSeen narrow = same_list<3>(16, true, 0.1, 1, false, 0, true);
  EXPECT_EQ(narrow.one, 3);
  EXPECT_EQ(narrow.one_then_fill, 1);
  same_list<3>(14, true, 0.6, 2, false, -1, true);
  same_list<3>(12, false, 0.4, 3);
  same_list<2>(40, true, 0.5, 4);
  same_list<1>(300, false, 0.5, 5);
  same_list<1>(8, true, 0.3, 6);  // the search spans the box: minimum image
}

// In the solver's order the fill writes the lists sorted (radii within 2x of each other: cells of
// the largest radius, 27 candidate cells in 3D, 9 in 2D), and the list is still the host's.
TEST(DeviceNeighbours, MortonOrderedListsComeOutOfTheFillSorted) {
  MOTE_REQUIRE_DEVICE();
  same_list<3>(16, true, 0.1, 1, true, 1);
  same_list<3>(12, false, 0.2, 3, true, 1);
  EXPECT_EQ(same_list<2>(40, true, 0.2, 4, true, 1, true).one_then_fill, 1);
  same_list<3>(14, true, 0.6, 2, true);  // radii over 0.4-1.6x: smaller cells, more candidates
}

// Fields resident on the device: upload, the Morton reordering (gas before dust) and the
// permutation on the device, download; against the host's morton_order and ParticleSet::permute.
TEST(DeviceFields, MortonReorderingMatchesTheHost) {
  MOTE_REQUIRE_DEVICE();
  Box<3> box;
  for (int d = 0; d < 3; ++d) box.lo[d] = 0, box.hi[d] = 1, box.periodic[d] = true;
  const std::size_t n = 5000;
  std::mt19937_64 rng(11);
  ParticleSet ps;
  const FieldRef fx = ps.add_field({"xyz", 3}), fh = ps.add_field({"h", 1}), fu = ps.add_field({"u", 1});
  ps.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) ps.data(fx, d)[i] = test::uniform(rng, 0, 1);
    ps.data(fh)[i] = Real(0.05) * test::uniform(rng, 0.8, 1.2);
    ps.data(fu)[i] = test::uniform(rng, 0, 2);
    ps.itype[i] = (rng() % 3 == 0) ? 7 : 1;
    ps.id[i] = static_cast<std::int64_t>(i);
  }
  const Real* x[3] = {ps.data(fx, 0), ps.data(fx, 1), ps.data(fx, 2)};
  std::vector<Real> rad(n);
  for (std::size_t i = 0; i < n; ++i) rad[i] = 2 * ps.data(fh)[i];
  const CellGrid<3> grid = NeighbourList<3>::make_grid(ExecutionSpace::serial(), x, rad.data(), n, box);
  device::ParticleFields dev;
  dev.upload(ps);
  const std::vector<LocalIndex> order = NeighbourList<3>::morton_order(ExecutionSpace::serial(), x, n, grid, ps.itype.data());
  const Real* dx[3] = {dev.data(fx, 0), dev.data(fx, 1), dev.data(fx, 2)};
  const device::Array<LocalIndex> dorder = device::morton_order<3>(dx, n, grid, dev.itype());
  EXPECT_EQ(dorder.host(), order);
  dev.permute(dorder.data());
  ps.permute(order);
  ParticleSet back = ps;
  dev.download(back);
  for (int d = 0; d < 3; ++d) EXPECT_TRUE(std::equal(ps.data(fx, d), ps.data(fx, d) + n, back.data(fx, d)));
  EXPECT_TRUE(std::equal(ps.data(fh), ps.data(fh) + n, back.data(fh)));
  EXPECT_TRUE(std::equal(ps.data(fu), ps.data(fu) + n, back.data(fu)));
  EXPECT_EQ(back.itype, ps.itype);
  EXPECT_EQ(back.id, ps.id);
}

}  // namespace
}  // namespace mote
