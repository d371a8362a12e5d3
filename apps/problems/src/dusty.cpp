// Dust test problems for the one-fluid methods (PHYSICS.md section 7): DUSTYWAVE, the linear
// gas-dust wave (Laibe & Price 2011) against the four-mode exact solution, and DUSTYDIFFUSE, dust
// diffusing through fixed particles (Price & Laibe 2015) against the Barenblatt solution.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "mote/exact/exact.hpp"
#include "mote/problems/problems.hpp"

namespace mote::problems {

using config::above;

namespace {
constexpr double two_pi = 6.283185307179586;

exact::DustyWave dustywave_of(const config::Scene& sc) {
  exact::DustyWave w;
  w.rho_g0 = sc.get_real("setup.rho_g");
  w.rho_d0 = sc.get_real("setup.rho_d");
  w.cs = sc.get_real("hydro.cs");
  w.K = sc.get_real("dust.K");
  const double A = sc.get_real("setup.amplitude");
  w.amp_vg = w.amp_vd = A;
  w.amp_rhog = A * w.rho_g0;
  w.amp_rhod = A * w.rho_d0;
  return w;
}
}  // namespace

app::AppSpec dustywave_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustywave";
  spec.description = "linear dusty wave (1D) with a one-fluid dust method against the exact solution";
  spec.defaults.tmax = 1.0;
  spec.defaults.dtout = 0.5;
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.eos = "isothermal";
  spec.defaults.tol_h = 1e-10;
  spec.defaults.dust_method = "tva";
  spec.defaults.drag = "constant_K";
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 100, "particles per wavelength", "resolution", 8);
    s.add_real("setup.rho_g", 1.0, "code density", "background gas density", above(0.0));
    s.add_real("setup.rho_d", 1.0, "code density", "background dust density", above(0.0));
    s.add_real("setup.amplitude", 1e-4, "", "relative amplitude of v (absolute), rho_g and rho_d", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 1);
    if (!c.dust.one_fluid())
      throw config::ConfigError(sc.source() + ": key 'dust.method' must be tva or heavy for mote-dustywave");
    if (c.hydro.eos != Eos::Isothermal)
      throw config::ConfigError(sc.source() + ": key 'hydro.eos' must be isothermal for the dusty wave");
    if (c.dust.drag != DragLaw::ConstantK)
      throw config::ConfigError(sc.source() + ": key 'dust.drag' must be constant_K for the dusty wave");
    c.box_lo = {0.0};
    c.box_hi = {1.0};
    c.periodic = {true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const double rg = sc.get_real("setup.rho_g"), rd = sc.get_real("setup.rho_d");
    const double rho0 = rg + rd, A = sc.get_real("setup.amplitude"), k = two_pi;
    const double dx = 1.0 / sc.get_int("setup.nx");
    app::add_particles(s, app::cubic_lattice(1, {0.0}, {1.0}, dx), rho0 * dx, s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      // both phases perturbed by A sin kx relative: the mixture density too, eps stays uniform
      Real& x = ps.data(f.x, 0)[i];
      const double x0 = x;
      x = static_cast<Real>(x0 + A / k * std::cos(k * x0));
      ps.data(f.v, 0)[i] = static_cast<Real>(A * std::sin(k * x));
      ps.data(f.eps)[i] = static_cast<Real>(rd / rho0);
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/dustywave.csv";
    const Norms e = dustywave_errors(s, sc, csv);
    std::cout << "dustywave: L2 errors relative to the amplitude: v " << e.l2_v << ", rho_g " << e.l2_rho
              << ", rho_d " << e.l1_rho << " (L2)\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/dustywave.png", "dusty wave, t = " + std::to_string(s.time()));
    return 0;
  };
  return spec;
}

// Errors of the barycentric velocity and of the gas and dust densities, relative to the
// amplitude: l2_v (v), l2_rho (rho_g), l1_rho holds the L2 error of rho_d.
Norms dustywave_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  Solver& s = const_cast<Solver&>(solver);
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const exact::DustyWaveSolution ex = exact::solve_dustywave(dustywave_of(sc));
  const double t = s.time(), A = sc.get_real("setup.amplitude");
  const double rg0 = ex.wave.rho_g0, rd0 = ex.wave.rho_d0;
  Norms n;
  std::vector<std::vector<double>> rows;
  // Densities are compared about their measured means: summation on a lattice carries a uniform
  // offset (about 2e-3 for M4, hfact 1.2 in 1D) larger than the wave amplitude.
  double mean_g = 0, mean_d = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    mean_g += (1 - ps.data(f.eps)[i]) * ps.data(f.rho)[i];
    mean_d += ps.data(f.eps)[i] * ps.data(f.rho)[i];
  }
  mean_g /= static_cast<double>(ps.size());
  mean_d /= static_cast<double>(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i];
    const exact::DustyWaveState e = ex.sample(x, t);
    const double vbar = (e.rho_g * e.v_g + e.rho_d * e.v_d) / (e.rho_g + e.rho_d);
    const double rho = ps.data(f.rho)[i], eps = ps.data(f.eps)[i], v = ps.data(f.v, 0)[i];
    const double rhog = (1 - eps) * rho - mean_g + rg0, rhod = eps * rho - mean_d + rd0;
    n.l2_v += (v - vbar) * (v - vbar);
    n.l2_rho += (rhog - e.rho_g) * (rhog - e.rho_g);
    n.l1_rho += (rhod - e.rho_d) * (rhod - e.rho_d);
    ++n.npart;
    if (!csv_path.empty()) rows.push_back({x, v, rhog, rhod, vbar, e.rho_g, e.rho_d});
  }
  const double N = static_cast<double>(n.npart);
  n.l2_v = std::sqrt(n.l2_v / N) / A;
  n.l2_rho = std::sqrt(n.l2_rho / N) / (A * rg0);
  n.l1_rho = std::sqrt(n.l1_rho / N) / (A * rd0);
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end());
    app::write_csv(csv_path,
                   {"dusty wave at t = " + std::to_string(t) + ", K = " + std::to_string(ex.wave.K) + ", method " +
                        dust_method_name(s.dust().method),
                    "L2/A: v = " + std::to_string(n.l2_v) + ", rho_g = " + std::to_string(n.l2_rho) +
                        ", rho_d = " + std::to_string(n.l1_rho)},
                   {"x", "v", "rho_g", "rho_d", "v_exact", "rho_g_exact", "rho_d_exact"}, rows);
  }
  return n;
}

app::AppSpec dustydiffuse_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustydiffuse";
  spec.description = "dust diffusion through fixed particles (3D) against the Barenblatt solution";
  spec.defaults.tmax = 2.0;
  spec.defaults.dtout = 1.0;
  spec.defaults.eos = "isothermal";
  spec.defaults.kernel = "M6";
  spec.defaults.dust_method = "tva";
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 32, "particles per unit length", "lattice resolution", 8);
    s.add_real("setup.eps0", 0.1, "", "central dust fraction", above(0.0), config::below(1.0));
    s.add_real("setup.rc", 0.25, "code length", "initial radius of the dust", above(0.0));
    s.add_real("setup.eps_floor", 1e-4, "", "dust fraction outside rc", config::at_least(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 3);
    if (c.dust.method != DustMethod::TerminalVelocity)
      throw config::ConfigError(sc.source() + ": key 'dust.method' must be tva for mote-dustydiffuse");
    if (c.dust.drag != DragLaw::ConstantTs)
      throw config::ConfigError(sc.source() + ": key 'dust.drag' must be constant_ts for mote-dustydiffuse");
    c.box_lo = {-0.5, -0.5, -0.5};
    c.box_hi = {0.5, 0.5, 0.5};
    c.periodic = {true, true, true};
    c.fixed_particles = true;
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const double dx = 1.0 / sc.get_int("setup.nx");
    app::add_particles(s, app::cubic_lattice(3, s.box_lo(), s.box_hi(), dx), dx * dx * dx, s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double eps0 = sc.get_real("setup.eps0"), rc = sc.get_real("setup.rc"), floor = sc.get_real("setup.eps_floor");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += double(ps.data(f.x, d)[i]) * ps.data(f.x, d)[i];
      ps.data(f.eps)[i] = static_cast<Real>(std::max(eps0 * (1 - r2 / (rc * rc)), floor));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/dustydiffuse.csv";
    const Norms e = dustydiffuse_errors(s, sc, csv);
    const Diagnostics d = s.diagnostics();
    std::cout << "dustydiffuse: L1 error of eps " << e.l1_rho << ", L2 " << e.l2_rho << ", min eps " << d.eps_min
              << "\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/dustydiffuse.png", "dust diffusion, t = " + std::to_string(s.time()), "r");
    return 0;
  };
  return spec;
}

// L1 and L2 errors of eps against the Barenblatt solution (in l1_rho, l2_rho), over all particles.
Norms dustydiffuse_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  Solver& s = const_cast<Solver&>(solver);
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  exact::DustyDiffuse p;
  p.eps0 = sc.get_real("setup.eps0");
  p.r_c = sc.get_real("setup.rc");
  p.t_s = sc.get_real("dust.ts");
  p.cs = sc.get_real("hydro.cs");
  p.dim = 3;
  const double t = s.time(), floor = sc.get_real("setup.eps_floor");
  Norms n;
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    double r2 = 0;
    for (int d = 0; d < 3; ++d) r2 += double(ps.data(f.x, d)[i]) * ps.data(f.x, d)[i];
    const double r = std::sqrt(r2);
    const double ex = std::max(exact::dustydiffuse_epsilon(p, r, t), floor);
    const double eps = ps.data(f.eps)[i];
    n.l1_rho += std::fabs(eps - ex);
    n.l2_rho += (eps - ex) * (eps - ex);
    ++n.npart;
    if (!csv_path.empty() && (i % 7 == 0 || r < 0.4)) rows.push_back({r, eps, ex});
  }
  const double N = static_cast<double>(n.npart);
  n.l1_rho /= N;
  n.l2_rho = std::sqrt(n.l2_rho / N);
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end());
    app::write_csv(csv_path,
                   {"dust diffusion at t = " + std::to_string(t),
                    "L1 eps = " + std::to_string(n.l1_rho) + ", L2 eps = " + std::to_string(n.l2_rho)},
                   {"r", "eps", "eps_exact"}, rows);
  }
  return n;
}

}  // namespace mote::problems
