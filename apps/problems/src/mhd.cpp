// The MHD test problems (PHYSICS.md section 7, MHD tests): the circularly polarised Alfven wave at
// 30 degrees in 2D (Toth 2000), and the Orszag-Tang vortex (2D). Both use mhd.enabled = true.
#include <cmath>
#include <iostream>

#include "mote/problems/problems.hpp"

namespace mote::problems {

using config::above;

namespace {
constexpr double pi = 3.141592653589793;
constexpr double alfven_angle = pi / 6;  // 30 degrees

// Hexagonal (triangular) lattice of nx points per row filling [lo, hi) in 2D: rows dx sqrt(3)/2
// apart, every other row shifted by dx/2; the row count is rounded to an even number (periodic).
std::vector<std::vector<double>> hex_lattice(const std::vector<double>& lo, const std::vector<double>& hi, int nx) {
  const double Lx = hi[0] - lo[0], Ly = hi[1] - lo[1], dx = Lx / nx;
  int ny = static_cast<int>(std::lround(Ly / (dx * std::sqrt(3.0) / 2)));
  ny += ny % 2;
  const double dy = Ly / ny;
  std::vector<std::vector<double>> pts;
  pts.reserve(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) pts.push_back({lo[0] + (i + 0.25 + 0.5 * (j % 2)) * dx, lo[1] + (j + 0.5) * dy});
  return pts;
}

// The Alfven wave's transverse field and velocity at x_par (B_perp in-plane, B_z out of plane).
struct AlfvenState {
  double bperp, bz;
};
AlfvenState alfven_at(double xpar, double amp) {
  return {amp * std::sin(2 * pi * xpar), amp * std::cos(2 * pi * xpar)};
}
}  // namespace

app::AppSpec alfvenwave_spec() {
  app::AppSpec spec;
  spec.name = "mote-alfvenwave";
  spec.description = "circularly polarised Alfven wave at 30 degrees in 2D (Toth 2000) against its exact translation";
  spec.defaults.tmax = 1.0;
  spec.defaults.dtout = 0.5;
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.kernel = "M6";
  spec.defaults.tol_h = 1e-10;
  spec.defaults.mhd = true;
  spec.defaults.mhd_sigma = 0.3;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 32, "particles per row", "resolution: rows of setup.nx particles (2 nx rows, hexagonal lattice)", 8);
    s.add_real("setup.amplitude", 0.1, "", "transverse field and velocity amplitude", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 2);
    c.box_lo = {0.0, 0.0};
    c.box_hi = {1 / std::cos(alfven_angle), 1 / std::sin(alfven_angle)};
    c.periodic = {true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    if (!s.mhd().enabled)
      throw config::ConfigError(sc.source() + ": key 'mhd.enabled' must be true for mote-alfvenwave");
    const int nx = static_cast<int>(sc.get_int("setup.nx"));
    const auto pts = hex_lattice(s.box_lo(), s.box_hi(), nx);
    const auto lo = s.box_lo(), hi = s.box_hi();
    const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    const double dx = (hi[0] - lo[0]) / nx;
    app::add_particles(s, pts, area / pts.size(), s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double amp = sc.get_real("setup.amplitude"), ca = std::cos(alfven_angle), sa = std::sin(alfven_angle);
    const double gam = s.params().gamma, P0 = 0.1;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i];
      const AlfvenState w = alfven_at(x * ca + y * sa, amp);
      // B = B_par (cos, sin) + B_perp (-sin, cos) + B_z z; v = B - B_par (v_A = 1 at rho = 1)
      ps.data(f.B, 0)[i] = static_cast<Real>(ca - w.bperp * sa);
      ps.data(f.B, 1)[i] = static_cast<Real>(sa + w.bperp * ca);
      ps.data(f.B, 2)[i] = static_cast<Real>(w.bz);
      ps.data(f.v, 0)[i] = static_cast<Real>(-w.bperp * sa);
      ps.data(f.v, 1)[i] = static_cast<Real>(w.bperp * ca);
      ps.data(f.vout, 0)[i] = static_cast<Real>(w.bz);
      if (f.u.valid()) ps.data(f.u)[i] = static_cast<Real>(P0 / ((gam - 1) * 1.0));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const double e = alfvenwave_error(s, sc);
    std::cout << "alfvenwave: L2 error of B_perp and B_z over the amplitude at t = " << s.time() << ": " << e << "\n";
    (void)out;
    return 0;
  };
  return spec;
}

double alfvenwave_error(const Solver& solver, const config::Scene& sc) {
  auto& s = const_cast<Solver&>(solver);
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const double amp = sc.get_real("setup.amplitude"), ca = std::cos(alfven_angle), sa = std::sin(alfven_angle);
  const double t = s.time();
  double sum = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i];
    // v_perp = +B_perp: the wave travels towards -x_par at v_A = 1
    const AlfvenState w = alfven_at(x * ca + y * sa + t, amp);
    const double bperp = -ps.data(f.B, 0)[i] * sa + ps.data(f.B, 1)[i] * ca;
    const double bz = ps.data(f.B, 2)[i];
    sum += (bperp - w.bperp) * (bperp - w.bperp) + (bz - w.bz) * (bz - w.bz);
  }
  return std::sqrt(sum / (2.0 * ps.size())) / amp;
}

app::AppSpec orszagtang_spec() {
  app::AppSpec spec;
  spec.name = "mote-orszagtang";
  spec.description = "Orszag-Tang vortex (2D periodic [0,1]^2, or a 3D slab of setup.nz layers)";
  spec.defaults.tmax = 0.5;
  spec.defaults.dtout = 0.1;
  spec.defaults.mhd = true;
  spec.defaults.mhd_sigma = 0.3;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 64, "particles per unit length", "square lattice resolution", 8);
    s.add_int("setup.nz", 0, "layers", "3D slab: this many layers in z, periodic (0: 2D)", 0);
  };
  spec.configure = [](const config::Scene& sc) {
    const int nz = static_cast<int>(sc.get_int("setup.nz"));
    SolverConfig c = app::solver_config_from_scene(sc, nz > 0 ? 3 : 2);
    const double dx = 1.0 / sc.get_int("setup.nx");
    c.box_lo = {0.0, 0.0, 0.0};
    c.box_hi = {1.0, 1.0, nz * dx};
    c.periodic = {true, true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    if (!s.mhd().enabled)
      throw config::ConfigError(sc.source() + ": key 'mhd.enabled' must be true for mote-orszagtang");
    const int dim = s.dim();
    const double dx = 1.0 / sc.get_int("setup.nx");
    const double rho0 = 25 / (36 * pi), P0 = 5 / (12 * pi), B0 = 1 / std::sqrt(4 * pi);
    const auto pts = app::cubic_lattice(dim, s.box_lo(), s.box_hi(), dx);
    double vol = 1;
    for (int d = 0; d < dim; ++d) vol *= s.box_hi()[d] - s.box_lo()[d];
    app::add_particles(s, pts, rho0 * vol / pts.size(), s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double gam = s.params().gamma;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i];
      ps.data(f.v, 0)[i] = static_cast<Real>(-std::sin(2 * pi * y));
      ps.data(f.v, 1)[i] = static_cast<Real>(std::sin(2 * pi * x));
      ps.data(f.B, 0)[i] = static_cast<Real>(-B0 * std::sin(2 * pi * y));
      ps.data(f.B, 1)[i] = static_cast<Real>(B0 * std::sin(4 * pi * x));
      if (f.u.valid()) ps.data(f.u)[i] = static_cast<Real>(P0 / ((gam - 1) * rho0));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene&, const std::string&) {
    const Diagnostics d = s.diagnostics();
    std::cout << "orszagtang: t = " << s.time() << ", h|div B|/|B| mean " << d.divb_mean << " max " << d.divb_max
              << ", magnetic energy " << d.emag << ", total energy " << d.etot << "\n";
    return 0;
  };
  return spec;
}

app::AppSpec divblob_spec() {
  app::AppSpec spec;
  spec.name = "mote-divblob";
  spec.description = "divergence-cleaning test: a blob of div B != 0 advected through a periodic 2D box (Dedner et al. 2002)";
  spec.defaults.tmax = 0.1;
  spec.defaults.dtout = 0.05;
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.mhd = true;
  spec.defaults.mhd_sigma = 0.3;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 50, "particles per unit length", "square lattice resolution on [-0.5, 1.5]^2", 8);
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 2);
    c.box_lo = {-0.5, -0.5};
    c.box_hi = {1.5, 1.5};
    c.periodic = {true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    if (!s.mhd().enabled) throw config::ConfigError(sc.source() + ": key 'mhd.enabled' must be true for mote-divblob");
    const double dx = 1.0 / sc.get_int("setup.nx");
    const auto pts = app::cubic_lattice(2, s.box_lo(), s.box_hi(), dx);
    app::add_particles(s, pts, 4.0 / pts.size(), s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double r0 = 1 / std::sqrt(8.0), b0 = 1 / std::sqrt(4 * pi), gam = s.params().gamma;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double x = ps.data(f.x, 0)[i] - 0.5, y = ps.data(f.x, 1)[i] - 0.5;
      const double q = std::sqrt(x * x + y * y) / r0;
      ps.data(f.v, 0)[i] = 1;
      ps.data(f.v, 1)[i] = 1;
      ps.data(f.B, 0)[i] = static_cast<Real>(q < 1 ? b0 * (std::pow(q, 8) - 2 * std::pow(q, 4) + 1) : 0.0);
      ps.data(f.B, 2)[i] = static_cast<Real>(b0);
      if (f.u.valid()) ps.data(f.u)[i] = static_cast<Real>(6.0 / (gam - 1));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene&, const std::string&) {
    const Diagnostics d = s.diagnostics();
    std::cout << "divblob: t = " << s.time() << ", h|div B|/|B| mean " << d.divb_mean << " max " << d.divb_max
              << ", div B energy " << divb_energy(s) << "\n";
    return 0;
  };
  return spec;
}

double divb_energy(const Solver& solver) {
  auto& s = const_cast<Solver&>(solver);
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  double e = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double hd = double(ps.data(f.h)[i]) * ps.data(f.divB)[i];
    e += 0.5 * ps.data(f.m)[i] / ps.data(f.rho)[i] * hd * hd;
  }
  return e;
}

}  // namespace mote::problems
