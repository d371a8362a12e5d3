// mote-gpu-bench: the device loops' rates. A jittered periodic 3D lattice (M4, hfact 1.2, double)
// in Morton order, as the solver keeps it; the neighbour list built on the device and on the host
// with OpenMP, to check that it is the same list; the device build timed three ways: as the solver
// builds it (from the second build on, one pass bounded by the last build's longest list, the
// fill writing the lists sorted), with the count pass before the fill, and with the count pass and
// the segmented sort after the fill (the build before either change); then the density (h iteration)
// and hydro force loops on the device over resident arrays; rates as particles per second (median
// of the repeats), one update = list + density + force. These are the loops alone; the whole step
// on the device is `mote-bench --backend cuda` (docs/ARCHITECTURE.md, "Device backend"). Writes
// JSON.
//
//   mote-gpu-bench [--n N[,M...]] [--repeats R] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mote/backends/device.hpp"
#include "mote/backends/device_for.hpp"
#include "mote/backends/device_neighbours.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/parallel.hpp"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/force.hpp"

using namespace mote;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Result {
  std::size_t n = 0;
  double entries_per_particle = 0, list_s = 0, dlist_s = 0, dlist_count_s = 0, dlist_sort_s = 0, density_s = 0,
         force_s = 0;
  bool same_list = false, sorted_by_fill = false, one_pass = false;
  std::uint32_t longest = 0;  // the longest list
};

Result run(std::size_t target, int repeats) {
  const ExecutionSpace host = ExecutionSpace::create(Backend::OpenMP, 0);
  const int np = std::max(4, static_cast<int>(std::lround(std::cbrt(double(target)))));
  const std::size_t n = std::size_t(np) * np * np;
  Box<3> box;
  for (int d = 0; d < 3; ++d) box.lo[d] = 0, box.hi[d] = 1, box.periodic[d] = true;
  const Real dx = Real(1) / np;
  std::vector<Real> x[3], v[3];
  for (int d = 0; d < 3; ++d) x[d].resize(n), v[d].resize(n);
  std::vector<Real> m(n, Real(1) / n), h(n, Real(1.2) * dx), u(n, 1), rlist(n, Real(2.2) * Real(1.2) * dx);
  parallel_for(host, "setup", n, [&](std::size_t i) {
    std::mt19937_64 rng(i);
    std::uniform_real_distribution<double> U(-1, 1);
    const std::size_t c[3] = {i % np, (i / np) % np, i / (std::size_t(np) * np)};
    for (int d = 0; d < 3; ++d) {
      Real xi = (Real(c[d]) + Real(0.5) + Real(0.1) * Real(U(rng))) * dx;
      x[d][i] = xi - std::floor(xi);
      v[d][i] = Real(0.1) * Real(U(rng));
    }
  });
  Result r;
  r.n = n;
  const Real* xp[3] = {x[0].data(), x[1].data(), x[2].data()};
  {  // Morton order on the list's grid, as the solver orders the particles at every rebuild
    const CellGrid<3> grid = NeighbourList<3>::make_grid(host, xp, rlist.data(), n, box);
    const std::vector<LocalIndex> order = NeighbourList<3>::morton_order(host, xp, n, grid, nullptr);
    std::vector<Real> w(n);
    for (auto* f : {&x[0], &x[1], &x[2], &v[0], &v[1], &v[2]}) {
      parallel_for(host, "setup", n, [&](std::size_t i) { w[i] = (*f)[order[i]]; });
      f->swap(w);
    }
    for (int d = 0; d < 3; ++d) xp[d] = x[d].data();
  }
  NeighbourList<3> list;
  double t0 = now();
  list.build(host, xp, rlist.data(), n, box);
  r.list_s = now() - t0;
  r.entries_per_particle = double(list.total()) / double(n);

  device::Array<Real> dx_[3] = {device::Array<Real>(x[0]), device::Array<Real>(x[1]), device::Array<Real>(x[2])};
  device::Array<Real> dv[3] = {device::Array<Real>(v[0]), device::Array<Real>(v[1]), device::Array<Real>(v[2])};
  device::Array<Real> dm(m), dh(h), drl(rlist), du(u), drho(n), dom(n), dP(n), dcs(n), dvsig(n), ddivv(n), ddu(n);
  device::Array<Real> da[3] = {device::Array<Real>(n), device::Array<Real>(n), device::Array<Real>(n)};
  device::Array<std::uint64_t> doff(list.offsets(), n + 1);
  device::Array<LocalIndex> dnbr(list.indices(), list.total());
  device::Array<std::uint8_t> dst(n);

  DensityFunctor<3, M4Kernel> fd;
  for (int d = 0; d < 3; ++d) fd.x[d] = dx_[d].data();
  fd.m = dm.data(), fd.rlist = drl.data(), fd.off = doff.data(), fd.nbr = dnbr.data(), fd.box = box;
  fd.hfact = Real(1.2), fd.tol = Real(1e-6), fd.maxit = 50;
  fd.h = dh.data(), fd.rho = drho.data(), fd.omega = dom.data(), fd.status = dst.data();

  HydroForceFunctor<3, M4Kernel, DustTerms::None> ff;
  for (int d = 0; d < 3; ++d) ff.x[d] = dx_[d].data(), ff.v[d] = dv[d].data(), ff.acc[d] = da[d].data();
  ff.m = dm.data(), ff.h = dh.data(), ff.rho = drho.data(), ff.omega = dom.data(), ff.P = dP.data();
  ff.cs = dcs.data(), ff.u = du.data(), ff.alpha = nullptr, ff.alpha_const = 1, ff.beta = 2, ff.alpha_u = 1;
  ff.off = doff.data(), ff.nbr = dnbr.data(), ff.box = box;
  ff.dudt = ddu.data(), ff.vsigmax = dvsig.data(), ff.divv_out = ddivv.data();

  {  // the list built on the device: its time three ways (above), and that it is the host's
    device::NeighbourList<3> dl;
    const Real* dxp[3] = {dx_[0].data(), dx_[1].data(), dx_[2].data()};
    struct Way {
      bool count_always, sort_always;
      double* seconds;
    };
    const Way ways[] = {{true, true, &r.dlist_sort_s}, {true, false, &r.dlist_count_s}, {false, false, &r.dlist_s}};
    for (const Way& w : ways) {
      dl.set_count_always(w.count_always);
      dl.set_sort_always(w.sort_always);
      dl.build(dxp, drl.data(), n, box);  // warm-up (and the bound of the one pass)
      std::vector<double> tl;
      for (int k = 0; k < std::max(1, repeats / 2); ++k) {
        t0 = now();
        dl.build(dxp, drl.data(), n, box);
        tl.push_back(now() - t0);
      }
      std::sort(tl.begin(), tl.end());
      *w.seconds = tl[tl.size() / 2];
    }
    r.sorted_by_fill = dl.sorted_in_fill();
    r.one_pass = dl.passes() == device::NeighbourList<3>::Passes::one;
    r.longest = dl.longest();
    std::vector<std::uint64_t> off(n + 1);
    device::to_host(off.data(), dl.offsets(), off.size() * sizeof(std::uint64_t));
    r.same_list = dl.total() == list.total() && std::equal(off.begin(), off.end(), list.offsets());
    if (r.same_list) {
      std::vector<LocalIndex> idx(dl.total());
      device::to_host(idx.data(), dl.indices(), idx.size() * sizeof(LocalIndex));
      r.same_list = std::equal(idx.begin(), idx.end(), list.indices());
    }
  }
  device::parallel_for(n, fd);  // warm-up, and the densities the force needs
  {
    std::vector<Real> rho = drho.host(), P(n), cs(n);
    for (std::size_t i = 0; i < n; ++i) P[i] = Real(2) / 3 * rho[i], cs[i] = std::sqrt(Real(5) / 3 * P[i] / rho[i]);
    dP.upload(P.data(), n);
    dcs.upload(cs.data(), n);
  }
  device::parallel_for(n, ff);
  std::vector<double> td, tf;
  for (int k = 0; k < repeats; ++k) {
    dh.upload(h.data(), n);  // the same h iteration every repeat
    t0 = now();
    device::parallel_for(n, fd);
    td.push_back(now() - t0);
    t0 = now();
    device::parallel_for(n, ff);
    tf.push_back(now() - t0);
  }
  std::sort(td.begin(), td.end());
  std::sort(tf.begin(), tf.end());
  r.density_s = td[td.size() / 2];
  r.force_s = tf[tf.size() / 2];
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes = {1000000, 16000000};
  int repeats = 5;
  std::string json = "gpu_bench.json";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "mote-gpu-bench: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--n") {
      sizes.clear();
      std::stringstream ss(next());
      for (std::string t; std::getline(ss, t, ',');) sizes.push_back(std::stoull(t));
    } else if (a == "--repeats") {
      repeats = std::max(1, std::stoi(next()));
    } else if (a == "--json") {
      json = next();
    } else {
      std::cerr << "usage: mote-gpu-bench [--n N[,M...]] [--repeats R] [--json FILE]\n";
      return 2;
    }
  }
  std::cout << "mote-gpu-bench: device backend built " << device::built() << ", devices " << device::count() << " ("
            << device::why() << ")\n";
  if (device::count() == 0) {
    std::cerr << "mote-gpu-bench: no usable GPU (" << device::why() << ")\n";
    return 3;
  }
  std::ofstream out(json);
  out << "{\"device\": \"" << device::why() << "\", \"precision\": \"" << (sizeof(Real) == 8 ? "double" : "float")
      << "\", \"kernel\": \"M4\", \"note\": \"density + hydro force on the device, list built on the host; not the full step\", \"results\": [";
  std::printf("%12s %8s %10s %12s %14s %14s %12s %12s %14s %18s %5s\n", "N", "nbr/p", "host list s", "dev list/s",
              "counted list/s", "+sort list/s", "density/s", "force/s", "dens+force/s", "list+dens+force/s", "same");
  bool first = true;
  for (std::size_t target : sizes) {
    const Result r = run(target, repeats);
    const double dps = r.n / r.density_s, fps = r.n / r.force_s, both = r.n / (r.density_s + r.force_s);
    const double lps = r.n / r.dlist_s, all = r.n / (r.dlist_s + r.density_s + r.force_s);
    std::printf("%12zu %8.1f %10.2f %12.3e %14.3e %14.3e %12.3e %12.3e %14.3e %18.3e %5s\n", r.n, r.entries_per_particle,
                r.list_s, lps, r.n / r.dlist_count_s, r.n / r.dlist_sort_s, dps, fps, both, all, r.same_list ? "yes" : "NO");
    out << (first ? "" : ",") << "\n  {\"n\": " << r.n << ", \"entries_per_particle\": " << r.entries_per_particle
        << ", \"host_list_build_s\": " << r.list_s << ", \"density_s\": " << r.density_s << ", \"force_s\": " << r.force_s
        << ", \"device_list_s\": " << r.dlist_s << ", \"device_list_sorted_by_fill\": " << (r.sorted_by_fill ? "true" : "false")
        << ", \"device_list_one_pass\": " << (r.one_pass ? "true" : "false") << ", \"longest_list\": " << r.longest
        << ", \"device_list_count_pass_s\": " << r.dlist_count_s << ", \"device_list_sort_always_s\": " << r.dlist_sort_s
        << ", \"device_list_same_as_host\": " << (r.same_list ? "true" : "false")
        << ", \"list_plus_density_plus_force_per_s\": " << all << ", \"density_per_s\": " << dps << ", \"force_per_s\": " << fps << ", \"density_plus_force_per_s\": " << both << "}";
    first = false;
  }
  out << "\n]}\n";
  std::cout << "wrote " << json << "\n";
  return 0;
}
