// The MHD test problems (PHYSICS.md section 7, MHD tests): the circularly polarised Alfven wave at
// 30 degrees in 2D (Toth 2000), and the Orszag-Tang vortex (2D). Both use mhd.enabled = true.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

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
// What every MHD spec shares: the field on, sigma for 2D, and the apps' checks and reports.
app::AppSpec mhd_base(const char* name, const char* description, double tmax, double dtout) {
  app::AppSpec spec;
  spec.name = name;
  spec.description = description;
  spec.defaults.tmax = tmax;
  spec.defaults.dtout = dtout;
  spec.defaults.mhd = true;
  spec.defaults.mhd_sigma = 0.3;
  return spec;
}

SolverConfig periodic_box(const config::Scene& sc, int dim, std::vector<double> lo, std::vector<double> hi) {
  SolverConfig c = app::solver_config_from_scene(sc, dim);
  c.box_lo = std::move(lo);
  c.box_hi = std::move(hi);
  c.periodic = {true, true, true};
  return c;
}

void require_mhd(const Solver& s, const config::Scene& sc, const std::string& app) {
  if (!s.mhd().enabled) throw config::ConfigError(sc.where("mhd.enabled") + ": key 'mhd.enabled' must be true for " + app);
}

int report_mhd(const char* name, Solver& s) {
  const Diagnostics d = s.diagnostics();
  std::cout << name << ": t = " << s.time() << ", h|div B|/|B| mean " << d.divb_mean << " max " << d.divb_max
            << ", magnetic energy " << d.emag << ", cleaning energy " << d.epsi << ", total energy " << d.etot << "\n";
  return 0;
}
}  // namespace

app::AppSpec alfvenwave_spec() {
  app::AppSpec spec = mhd_base("mote-alfvenwave", "circularly polarised Alfven wave at 30 degrees in 2D (Toth 2000) against its exact translation", 1.0, 0.5);
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.kernel = "M6";
  spec.defaults.tol_h = 1e-10;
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
    require_mhd(s, sc, "mote-alfvenwave");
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
  const Solver& s = solver;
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
  app::AppSpec spec = mhd_base("mote-orszagtang", "Orszag-Tang vortex (2D periodic [0,1]^2, or a 3D slab of setup.nz layers)", 0.5, 0.1);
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
    require_mhd(s, sc, "mote-orszagtang");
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
  spec.analyse = [](Solver& s, const config::Scene&, const std::string&) { return report_mhd("orszagtang", s); };
  return spec;
}

app::AppSpec rotor_spec() {
  app::AppSpec spec = mhd_base("mote-rotor", "MHD rotor (Balsara & Spicer 1999): a dense disc spinning in a magnetised medium, 2D periodic [-0.5, 0.5]^2", 0.15, 0.05);
  spec.defaults.gamma = 1.4;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 100, "particles per unit length", "resolution of the ambient medium (the disc: sqrt(10) times finer)", 8);
  };
  spec.configure = [](const config::Scene& sc) {
    return periodic_box(sc, 2, {-0.5, -0.5}, {0.5, 0.5});
  };
  // rho = 10 and solid rotation (v = 2 at r = 0.1) inside r = 0.1, rho = 1 at rest outside, P = 1,
  // B_x = 5/sqrt(4 pi); equal-mass particles, the disc on a lattice sqrt(10) times finer.
  spec.setup = [](Solver& s, const config::Scene& sc) {
    require_mhd(s, sc, "mote-rotor");
    const double dx = 1.0 / sc.get_int("setup.nx"), r0 = 0.1, mass = dx * dx;
    std::vector<std::vector<double>> outer, inner;
    for (const auto& p : app::cubic_lattice(2, s.box_lo(), s.box_hi(), dx))
      if (p[0] * p[0] + p[1] * p[1] >= r0 * r0) outer.push_back(p);
    const double di = dx / std::sqrt(10.0);
    for (const auto& p : app::cubic_lattice(2, {-r0, -r0}, {r0, r0}, di))
      if (p[0] * p[0] + p[1] * p[1] < r0 * r0) inner.push_back(p);
    const double hf = s.params().hfact;
    app::add_particles(s, outer, mass, hf * dx);
    app::add_particles(s, inner, mass, hf * di);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double gam = s.params().gamma, B0 = 5 / std::sqrt(4 * pi), omega = 2 / r0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i];
      const bool in = i >= outer.size();
      ps.data(f.v, 0)[i] = static_cast<Real>(in ? -omega * y : 0.0);
      ps.data(f.v, 1)[i] = static_cast<Real>(in ? omega * x : 0.0);
      ps.data(f.B, 0)[i] = static_cast<Real>(B0);
      if (f.u.valid()) ps.data(f.u)[i] = static_cast<Real>(1.0 / ((gam - 1) * (in ? 10.0 : 1.0)));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene&, const std::string&) { return report_mhd("rotor", s); };
  return spec;
}

app::AppSpec divblob_spec() {
  app::AppSpec spec = mhd_base("mote-divblob", "divergence-cleaning test: a blob of div B != 0 advected through a periodic 2D box (Dedner et al. 2002)", 0.1, 0.05);
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 50, "particles per unit length", "square lattice resolution on [-0.5, 1.5]^2", 8);
  };
  spec.configure = [](const config::Scene& sc) {
    return periodic_box(sc, 2, {-0.5, -0.5}, {1.5, 1.5});
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    require_mhd(s, sc, "mote-divblob");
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
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  double e = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double hd = double(ps.data(f.h)[i]) * ps.data(f.divB)[i];
    e += 0.5 * ps.data(f.m)[i] / ps.data(f.rho)[i] * hd * hd;
  }
  return e;
}

app::AppSpec mhdwave_spec() {
  app::AppSpec spec = mhd_base("mote-mhdwave", "1.5D linear field B_y = A sin(2 pi x): a standing Alfven wave along B_x (damped by non-ideal terms), or Ohmic/ambipolar decay at B_x = 0", 2.0, 1.0);
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.eos = "isothermal";
  spec.defaults.kernel = "M6";
  spec.defaults.tol_h = 1e-10;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 128, "particles per wavelength", "resolution (one wavelength, periodic)", 8);
    s.add_int("setup.dim", 1, "", "1: B_y and v_y out of the line (1.5D); 2: a slab 8 particles thick, B_y and v_y in the plane (so drag and Delta v act on them)", 1, 2);
    s.add_real("setup.Bx", 1.0, "code field", "the uniform field along x (v_A = B_x at rho = 1; 0: pure diffusion)", config::at_least(0.0));
    s.add_real("setup.amplitude", 1e-3, "code field", "amplitude A of B_y", above(0.0));
    s.add_real("setup.dust_to_gas", 0.0, "", "dust-to-gas ratio (with a dust method; gas density 1)", config::at_least(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    const int dim = static_cast<int>(sc.get_int("setup.dim"));
    SolverConfig c = app::solver_config_from_scene(sc, dim);
    c.box_lo = {0.0, 0.0};
    c.box_hi = {1.0, 8.0 / sc.get_int("setup.nx")};
    c.periodic = {true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    require_mhd(s, sc, "mote-mhdwave");
    const int dim = s.dim();
    const double dx = 1.0 / sc.get_int("setup.nx"), d2g = sc.get_real("setup.dust_to_gas"), vol = std::pow(dx, dim);
    const bool one = s.dust().one_fluid(), two = s.dust().two_fluid();
    app::add_particles(s, app::cubic_lattice(dim, s.box_lo(), s.box_hi(), dx), (one ? 1 + d2g : 1.0) * vol, s.params().hfact * dx);
    if (two && d2g > 0) app::add_dust_lattice(s, s.box_lo(), s.box_hi(), dx, d2g * vol, s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double Bx = sc.get_real("setup.Bx"), A = sc.get_real("setup.amplitude");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (one) ps.data(f.eps)[i] = static_cast<Real>(d2g / (1 + d2g));
      if (ps.itype[i] != 1) continue;  // dust particles carry no field
      ps.data(f.B, 0)[i] = static_cast<Real>(Bx);
      ps.data(f.B, 1)[i] = static_cast<Real>(A * std::sin(2 * pi * ps.data(f.x, 0)[i]));
      if (f.u.valid()) ps.data(f.u)[i] = 1;
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string&) {
    const double a = mhdwave_amplitude(s), e = mhdwave_exact(sc, s.mhd(), s.time());
    std::cout << "mhdwave: amplitude of B_y at t = " << s.time() << ": " << a << ", analytic " << e << " (ratio "
              << a / e << "); " << s.nderivs() << " derivative evaluations, " << s.sts_substeps() << " STS substeps\n";
    return 0;
  };
  return spec;
}

double mhdwave_amplitude(const Solver& solver) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  double a = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.itype[i] == 1) a += 2 * double(ps.data(f.m)[i]) / ps.data(f.rho)[i] * ps.data(f.B, 1)[i] * std::sin(2 * pi * ps.data(f.x, 0)[i]);
  if (s.dim() == 2) a /= s.box_hi()[1] - s.box_lo()[1];
  return a;
}

// The linear solution: with v_A = B_x (rho = 1) and eta = eta_O + eta_A (both act alike on a
// current perpendicular to B), B_y'' + eta k^2 B_y' + v_A^2 k^2 B_y = 0 for the standing wave
// started at rest, so B_y = A e^{-g t} [cos w t - (g/w) sin w t], g = eta k^2 / 2,
// w = sqrt(v_A^2 k^2 - g^2) (B_x = 0: pure decay, A e^{-eta k^2 t}).
double mhdwave_exact(const config::Scene& sc, const MhdParams& p, double t) {
  const double k = 2 * pi, A = sc.get_real("setup.amplitude"), vA = sc.get_real("setup.Bx");
  const double eta_a = p.gamma_ad > 0 ? vA * vA / (p.gamma_ad * p.rho_ion) : p.eta_ad;
  const double eta = p.eta_ohm + eta_a;
  if (vA == 0) return A * std::exp(-eta * k * k * t);
  if (p.eta_hall != 0 && eta == 0) {
    // Hall alone: for b = B_y + i B_z, w^2 + eta_H k^2 w - k^2 v_A^2 = 0, so w = -d +- W with
    // d = eta_H k^2 / 2, W = sqrt(k^2 v_A^2 + d^2) (the whistler and ion-cyclotron branches);
    // started at rest, B_y = A [(W - d) cos((W - d) t) + (W + d) cos((W + d) t)] / (2 W)
    const double d = 0.5 * p.eta_hall * k * k, W = std::sqrt(k * k * vA * vA + d * d);
    return A * ((W - d) * std::cos((W - d) * t) + (W + d) * std::cos((W + d) * t)) / (2 * W);
  }
  const double g = 0.5 * eta * k * k, w = std::sqrt(vA * vA * k * k - g * g);
  return A * std::exp(-g * t) * (std::cos(w * t) - g / w * std::sin(w * t));
}

app::AppSpec briowu_spec() {
  app::AppSpec spec = mhd_base("mote-briowu", "Brio-Wu MHD shock tube (1.5D, gamma = 2) against plateau values and Mote's own 8x reference", 0.1, 0.05);
  spec.defaults.gamma = 2.0;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 400, "particles per unit length", "resolution of the dense (left) state", 8);
    s.add_string("setup.reference", "", "CSV profile of a reference run (briowu.csv of a finer run): L1 errors against it");
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 1);
    c.box_lo = {-1.0};
    c.box_hi = {1.0};
    c.periodic = {true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    require_mhd(s, sc, "mote-briowu");
    const double dxL = 1.0 / sc.get_int("setup.nx"), dxR = 8 * dxL, rhoL = 1, rhoR = 0.125;
    const double hfact = s.params().hfact;
    app::add_particles(s, app::cubic_lattice(1, {-1.0}, {0.0}, dxL), rhoL * dxL, hfact * dxL);
    app::add_particles(s, app::cubic_lattice(1, {0.0}, {1.0}, dxR), rhoL * dxL, hfact * dxR);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double gam = s.params().gamma;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const bool left = ps.data(f.x, 0)[i] < 0;
      ps.data(f.B, 0)[i] = Real(0.75);
      ps.data(f.B, 1)[i] = Real(left ? 1 : -1);
      if (f.u.valid()) ps.data(f.u)[i] = static_cast<Real>(left ? 1.0 / ((gam - 1) * rhoL) : 0.1 / ((gam - 1) * rhoR));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const BrioWuProfile p = briowu_profile(s);
    const std::string csv = out + "/briowu.csv";
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < p.x.size(); ++i) rows.push_back({p.x[i], p.rho[i], p.P[i], p.vx[i], p.vy[i], p.By[i]});
    app::write_csv(csv, {"Brio-Wu shock tube at t = " + std::to_string(s.time())}, {"x", "rho", "P", "vx", "vy", "By"}, rows);
    std::cout << "briowu: plateaus at t = " << s.time() << ":";
    for (const auto& q : briowu_plateaus(p)) std::cout << " " << q.name << " " << q.measured << " (" << q.expected << ")";
    std::cout << "\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/briowu.png", "Brio-Wu shock tube, t = " + std::to_string(s.time()));
    const std::string ref = sc.get_string("setup.reference");
    if (!ref.empty()) {
      const BrioWuProfile r = briowu_read(ref);
      const auto e = briowu_l1(p, r);
      std::cout << "briowu: L1 (|x| <= 0.5) against " << ref << ": rho " << e[0] << " P " << e[1] << " vx " << e[2]
                << " vy " << e[3] << " By " << e[4] << "\n";
    }
    return 0;
  };
  return spec;
}

BrioWuProfile briowu_profile(const Solver& solver) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  std::vector<std::size_t> order(ps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ps.data(f.x, 0)[a] < ps.data(f.x, 0)[b]; });
  BrioWuProfile p;
  const double gam = s.params().gamma;
  for (std::size_t i : order) {
    p.x.push_back(ps.data(f.x, 0)[i]);
    p.rho.push_back(ps.data(f.rho)[i]);
    p.P.push_back((gam - 1) * double(ps.data(f.rho)[i]) * ps.data(f.u)[i]);
    p.vx.push_back(ps.data(f.v, 0)[i]);
    p.vy.push_back(ps.data(f.vout, 0)[i]);
    p.By.push_back(ps.data(f.B, 1)[i]);
  }
  return p;
}

BrioWuProfile briowu_read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path + ": cannot read the reference profile (key 'setup.reference')");
  BrioWuProfile p;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // the column names
      header = false;
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    double v[6];
    for (double& x : v)
      if (!(is >> x)) throw config::ConfigError(path + ": expected 6 numbers per row (x, rho, P, vx, vy, By), got '" + line + "'");
    p.x.push_back(v[0]);
    p.rho.push_back(v[1]);
    p.P.push_back(v[2]);
    p.vx.push_back(v[3]);
    p.vy.push_back(v[4]);
    p.By.push_back(v[5]);
  }
  if (p.x.size() < 2) throw config::ConfigError(path + ": the reference profile has fewer than 2 rows");
  return p;
}

// Volume-weighted L1 distance over |x| <= 0.5 of each quantity from the reference, interpolated
// linearly in the reference's sorted positions.
std::vector<double> briowu_l1(const BrioWuProfile& p, const BrioWuProfile& ref) {
  auto interp = [&](const std::vector<double>& y, double x) {
    const auto it = std::lower_bound(ref.x.begin(), ref.x.end(), x);
    if (it == ref.x.begin()) return y.front();
    if (it == ref.x.end()) return y.back();
    const std::size_t k = it - ref.x.begin();
    const double w = (x - ref.x[k - 1]) / (ref.x[k] - ref.x[k - 1]);
    return (1 - w) * y[k - 1] + w * y[k];
  };
  const std::vector<const std::vector<double>*> mine = {&p.rho, &p.P, &p.vx, &p.vy, &p.By};
  const std::vector<const std::vector<double>*> theirs = {&ref.rho, &ref.P, &ref.vx, &ref.vy, &ref.By};
  std::vector<double> out(5, 0.0);
  double vol = 0;
  for (std::size_t i = 0; i + 1 < p.x.size(); ++i) {
    const double xm = 0.5 * (p.x[i] + p.x[i + 1]);
    if (std::fabs(xm) > 0.5) continue;
    const double w = p.x[i + 1] - p.x[i];
    vol += w;
    for (int q = 0; q < 5; ++q) {
      const double a = 0.5 * ((*mine[q])[i] + (*mine[q])[i + 1]);
      out[q] += w * std::fabs(a - interp(*theirs[q], xm));
    }
  }
  for (double& e : out) e /= vol;
  return out;
}

// Plateau medians at t = 0.1 against the tabulated standard solution (Ryu & Jones 1995 / Brio &
// Wu 1988, as tabulated in splash's exact_mhdshock): between the fast rarefaction and the slow
// compound wave, either side of the contact (x = 0.06), and between the contact and the slow
// shock; windows set inside each plateau, clear of the wave fronts.
std::vector<BrioWuPlateau> briowu_plateaus(const BrioWuProfile& p) {
  auto median = [&](const std::vector<double>& y, double a, double b) {
    std::vector<double> v;
    for (std::size_t i = 0; i < p.x.size(); ++i)
      if (p.x[i] >= a && p.x[i] <= b) v.push_back(y[i]);
    if (v.empty()) return std::nan("");
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double c = 1 / std::sqrt(4 * pi);
  return {
      {"rho(-0.075,-0.04)", median(p.rho, -0.075, -0.04), 0.67623},
      {"vx(-0.075,-0.04)", median(p.vx, -0.075, -0.04), 0.63721},
      {"By(-0.075,-0.04)", median(p.By, -0.075, -0.04), 2.1 * c},
      {"rho(0.01,0.045)", median(p.rho, 0.01, 0.045), 0.6962},
      {"P(0.01,0.13)", median(p.P, 0.01, 0.13), 0.516},
      {"vx(0.01,0.13)", median(p.vx, 0.01, 0.13), 0.600},
      {"vy(0.01,0.13)", median(p.vy, 0.01, 0.13), -1.584},
      {"By(0.01,0.13)", median(p.By, 0.01, 0.13), -1.9 * c},
      {"rho(0.08,0.13)", median(p.rho, 0.08, 0.13), 0.2352},
      {"rho(0.17,0.31)", median(p.rho, 0.17, 0.31), 0.117},
      {"By(0.17,0.31)", median(p.By, 0.17, 0.31), -3.25 * c},
  };
}

}  // namespace mote::problems
