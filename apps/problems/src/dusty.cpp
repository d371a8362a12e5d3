// The dust test problems (PHYSICS.md section 7), each for every dust method where it is valid:
// DUSTYWAVE (four-mode exact solution), DUSTYDIFFUSE (Barenblatt), DUSTYBOX (closed forms),
// DUSTYSHOCK (decoupled and strong-coupling limits) and DUSTYSETTLE (terminal settling velocity).
#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>

#include "mote/exact/exact.hpp"
#include "mote/physics/dust/drag.hpp"
#include "mote/problems/problems.hpp"

namespace mote::problems {

using config::above;
using config::at_most;

namespace {
constexpr double two_pi = 6.283185307179586;
}  // namespace

exact::DustyWave dustywave_exact(const config::Scene& sc) {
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

app::AppSpec dustywave_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustywave";
  spec.description = "linear dusty wave (1D) with any dust method against the four-mode exact solution";
  spec.defaults.tmax = 1.0;
  spec.defaults.dtout = 0.5;
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.eos = "isothermal";
  spec.defaults.tol_h = 1e-10;
  spec.defaults.dust_method = "tva";
  spec.defaults.drag = "constant_K";
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 100, "particles per wavelength", "resolution (of each phase with two_fluid)", 8);
    s.add_real("setup.rho_g", 1.0, "code density", "background gas density", above(0.0));
    s.add_real("setup.rho_d", 1.0, "code density", "background dust density", above(0.0));
    s.add_real("setup.amplitude", 1e-4, "", "relative amplitude of v (absolute), rho_g and rho_d", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 1);
    if (c.dust.method == DustMethod::None)
      throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' must name a dust method (two_fluid, one_fluid, tva, heavy or auto) for mote-dustywave");
    if (c.hydro.eos != Eos::Isothermal)
      throw config::ConfigError(sc.where("hydro.eos") + ": key 'hydro.eos' must be isothermal for the dusty wave");
    if (c.dust.drag != DragLaw::ConstantK)
      throw config::ConfigError(sc.where("dust.drag") + ": key 'dust.drag' must be constant_K for the dusty wave");
    c.box_lo = {0.0};
    c.box_hi = {1.0};
    c.periodic = {true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const double rg = sc.get_real("setup.rho_g"), rd = sc.get_real("setup.rho_d");
    const double A = sc.get_real("setup.amplitude"), k = two_pi;
    const double dx = 1.0 / sc.get_int("setup.nx");
    const double hfact = s.params().hfact;
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    // Displacing lattice particles by (A/k) cos(k x0) gives each phase delta rho = A rho0 sin kx.
    auto perturb = [&](std::size_t first) {
      for (std::size_t i = first; i < ps.size(); ++i) {
        Real& x = ps.data(f.x, 0)[i];
        const double x0 = x;
        double xp = x0 + A / k * std::cos(k * x0);
        xp -= std::floor(xp);  // into the periodic box [0, 1): A / k moves the last particles past 1
        x = static_cast<Real>(xp);
        ps.data(f.v, 0)[i] = static_cast<Real>(A * std::sin(k * x));
      }
    };
    if (s.dust().two_fluid()) {
      app::add_particles(s, app::cubic_lattice(1, {0.0}, {1.0}, dx), rg * dx, hfact * dx);
      app::add_dust_lattice(s, {0.0}, {1.0}, dx, rd * dx, hfact * dx);
      perturb(0);
    } else {
      const double rho0 = rg + rd;
      app::add_particles(s, app::cubic_lattice(1, {0.0}, {1.0}, dx), rho0 * dx, hfact * dx);
      perturb(0);
      for (std::size_t i = 0; i < ps.size(); ++i) ps.data(f.eps)[i] = static_cast<Real>(rd / rho0);
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/dustywave.csv";
    const DustyWaveNorms e = dustywave_errors(s, sc, csv);
    std::cout << "dustywave (" << dust_method_name(s.dust().method) << "): L2 errors / amplitude: v_gas " << e.v_gas
              << ", v_dust " << e.v_dust << ", rho_gas " << e.rho_gas << ", rho_dust " << e.rho_dust
              << "; kinetic energy " << e.ekin << " (exact " << e.ekin_exact << ")\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/dustywave.png", "dusty wave, t = " + std::to_string(s.time()));
    return 0;
  };
  return spec;
}

DustyWaveNorms dustywave_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const exact::DustyWaveSolution ex = exact::solve_dustywave(dustywave_exact(sc));
  const double t = s.time(), A = sc.get_real("setup.amplitude");
  const double rg0 = ex.wave.rho_g0, rd0 = ex.wave.rho_d0;
  const bool two = s.dust().two_fluid(), full = s.dust().full_one_fluid();
  const std::size_t n = ps.size();
  // Densities are compared about their measured means: summation on a lattice carries a uniform
  // offset (about 2e-3 for M4, hfact 1.2 in 1D) larger than the wave amplitude.
  auto rho_gas = [&](std::size_t i) { return two ? ps.data(f.rho)[i] : (1 - ps.data(f.eps)[i]) * ps.data(f.rho)[i]; };
  auto rho_dust = [&](std::size_t i) { return two ? ps.data(f.rho)[i] : ps.data(f.eps)[i] * ps.data(f.rho)[i]; };
  double mean_g = 0, mean_d = 0, ng = 0, nd = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!two || ps.itype[i] == 1) {
      mean_g += rho_gas(i);
      ng += 1;
    }
    if (!two || ps.itype[i] == 7) {
      mean_d += rho_dust(i);
      nd += 1;
    }
  }
  mean_g /= ng;
  mean_d /= nd;
  DustyWaveNorms e;
  double ke = 0;
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = ps.data(f.x, 0)[i], v = ps.data(f.v, 0)[i];
    const exact::DustyWaveState w = ex.sample(x, t);
    const double vbar = (w.rho_g * w.v_g + w.rho_d * w.v_d) / (w.rho_g + w.rho_d);
    const double rg = rho_gas(i) - mean_g + rg0, rd = rho_dust(i) - mean_d + rd0;
    if (full) {
      const double eps = ps.data(f.eps)[i], dv = ps.data(f.deltav, 0)[i];
      const double vg = v - eps * dv, vd = v + (1 - eps) * dv;
      ke += 0.5 * ps.data(f.m)[i] * ((1 - eps) * vg * vg + eps * vd * vd);
    } else {
      ke += 0.5 * ps.data(f.m)[i] * v * v;
    }
    if (two) {
      if (ps.itype[i] == 1) {
        e.v_gas += (v - w.v_g) * (v - w.v_g);
        e.rho_gas += (rg - w.rho_g) * (rg - w.rho_g);
        if (!csv_path.empty()) rows.push_back({x, v, rg, std::nan(""), w.v_g, w.rho_g, std::nan(""), 1});
      } else {
        e.v_dust += (v - w.v_d) * (v - w.v_d);
        e.rho_dust += (rd - w.rho_d) * (rd - w.rho_d);
        if (!csv_path.empty()) rows.push_back({x, v, std::nan(""), rd, w.v_d, std::nan(""), w.rho_d, 7});
      }
    } else if (full) {
      // v_g = v - eps Delta v, v_d = v + (1 - eps) Delta v
      const double eps = ps.data(f.eps)[i], dv = ps.data(f.deltav, 0)[i];
      const double vg = v - eps * dv, vd = v + (1 - eps) * dv;
      e.v_gas += (vg - w.v_g) * (vg - w.v_g);
      e.v_dust += (vd - w.v_d) * (vd - w.v_d);
      e.rho_gas += (rg - w.rho_g) * (rg - w.rho_g);
      e.rho_dust += (rd - w.rho_d) * (rd - w.rho_d);
      if (!csv_path.empty()) rows.push_back({x, v, rg, rd, vbar, w.rho_g, w.rho_d, 0});
    } else {
      e.v_gas += (v - vbar) * (v - vbar);
      e.rho_gas += (rg - w.rho_g) * (rg - w.rho_g);
      e.rho_dust += (rd - w.rho_d) * (rd - w.rho_d);
      if (!csv_path.empty()) rows.push_back({x, v, rg, rd, vbar, w.rho_g, w.rho_d, 0});
    }
  }
  e.v_gas = std::sqrt(e.v_gas / ng) / A;
  e.rho_gas = std::sqrt(e.rho_gas / ng) / (A * rg0);
  e.rho_dust = std::sqrt(e.rho_dust / nd) / (A * rd0);
  e.v_dust = (two || full) ? std::sqrt(e.v_dust / nd) / A : e.v_gas;
  e.ekin = ke;
  e.ekin_exact = ex.kinetic_energy(t).total;
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end());
    app::write_csv(csv_path,
                   {"dusty wave at t = " + std::to_string(t) + ", K = " + std::to_string(ex.wave.K) + ", method " +
                        dust_method_name(s.dust().method),
                    "L2/A: v_gas = " + std::to_string(e.v_gas) + ", v_dust = " + std::to_string(e.v_dust) +
                        ", rho_gas = " + std::to_string(e.rho_gas) + ", rho_dust = " + std::to_string(e.rho_dust)},
                   {"x", "v", "rho_g", "rho_d", "v_exact", "rho_g_exact", "rho_d_exact", "itype"}, rows);
  }
  return e;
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
      throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' must be tva for mote-dustydiffuse");
    if (c.dust.drag != DragLaw::ConstantTs)
      throw config::ConfigError(sc.where("dust.drag") + ": key 'dust.drag' must be constant_ts for mote-dustydiffuse");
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
  const Solver& s = solver;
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


app::AppSpec dustybox_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustybox";
  spec.description = "uniform gas-dust mixture with a relative velocity decaying by drag (two_fluid)";
  spec.defaults.tmax = 1.0;
  spec.defaults.dtout = 0.5;
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.eos = "isothermal";
  // the drifting box is unstable (exact::dustybox_mode) and grows whatever seeds it: in double
  // that is mostly the density noise of the h iteration's tolerance, which at the global 1e-6
  // clumps the two-fluid dust lattice at K = 0.01 and puts Delta v 3.0e-2 of Delta v0 off the
  // closed form at 2 t_s (1e-10: 1e-3, the lattice's drag-sum error, as at t_s)
  spec.defaults.tol_h = 1e-10;
  spec.defaults.dust_method = "two_fluid";
  spec.defaults.drag = "constant_K";
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.dim", 1, "", "dimension", 1, 3);
    s.add_int("setup.nx", 32, "particles per unit length", "lattice resolution of each phase", 4);
    s.add_real("setup.rho_g", 1.0, "code density", "gas density", above(0.0));
    s.add_real("setup.rho_d", 1.0, "code density", "dust density", above(0.0));
    s.add_real("setup.vg0", 0.0, "code velocity", "initial gas velocity (x)");
    s.add_real("setup.vd0", 1.0, "code velocity", "initial dust velocity (x)");
    s.add_int("setup.mode", 0, "", "seed Fourier mode m of the dust density along x (k = 2 pi m); 0: none", 0);
    s.add_real("setup.amplitude", 1e-4, "", "relative dust-density amplitude of the seeded mode", above(0.0),
               at_most(0.1));
  };
  spec.configure = [](const config::Scene& sc) {
    const int dim = static_cast<int>(sc.get_int("setup.dim"));
    SolverConfig c = app::solver_config_from_scene(sc, dim);
    if (!c.dust.two_fluid() && !c.dust.full_one_fluid())
      throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' must be two_fluid or one_fluid for mote-dustybox");
    c.box_lo = {0.0, 0.0, 0.0};
    c.box_hi = {1.0, 1.0, 1.0};
    c.periodic = {true, true, true};
    if (sc.get_int("setup.mode") > 0 && sc.get_string("hydro.eos") != "isothermal")
      throw config::ConfigError(sc.where("setup.mode") + ": key 'setup.mode' needs hydro.eos = isothermal (its linear theory is isothermal)");
    if (sc.get_int("setup.mode") > 0 && 2 * sc.get_int("setup.mode") >= sc.get_int("setup.nx"))
      throw config::ConfigError(sc.where("setup.mode") + ": key 'setup.mode' must be below setup.nx / 2 (" +
                                std::to_string(sc.get_int("setup.nx") / 2) + ")");
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const int dim = s.dim();
    const double dx = 1.0 / sc.get_int("setup.nx"), vol = std::pow(dx, dim);
    // the seeded mode: particles displaced along x by xi sin(k x0), which gives the density
    // perturbation -k xi cos(k x) of the phase displaced (to first order in k xi)
    const double k = two_pi * static_cast<double>(sc.get_int("setup.mode")), amp = sc.get_real("setup.amplitude");
    auto displace = [&](std::size_t first, double k_xi) {
      if (k == 0) return;
      ParticleSet& ps = s.particles();
      Real* x = ps.data(s.fields().x, 0);
      for (std::size_t i = first; i < ps.size(); ++i) {
        double xi = x[i] + k_xi / k * std::sin(k * x[i]);
        if (xi >= 1.0) xi -= 1.0;
        if (xi < 0.0) xi += 1.0;
        x[i] = static_cast<Real>(xi);
      }
    };
    const double hfact = s.params().hfact;
    const double rg = sc.get_real("setup.rho_g"), rd = sc.get_real("setup.rho_d");
    const double vg0 = sc.get_real("setup.vg0"), vd0 = sc.get_real("setup.vd0");
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    if (s.dust().full_one_fluid()) {
      // one fluid: barycentric velocity, uniform eps, Delta v = v_d0 - v_g0
      app::add_particles(s, app::cubic_lattice(dim, s.box_lo(), s.box_hi(), dx), (rg + rd) * vol, hfact * dx);
      // a seeded mode moves the mixture by -(A rho_d / rho) / k sin(k x0), so that rho carries the
      // dust's perturbation A rho_d cos(k x), and sets eps = 1 - rho_g / rho at each particle's
      // (Lagrangian) density rho / (1 + k xi cos(k x0)), and v = v_g0 + eps Dv0, so that the gas
      // density and both phases' velocities are unperturbed
      const double k_xi = k > 0 ? -amp * rd / (rg + rd) : 0.0;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const double x0 = ps.data(f.x, 0)[i];
        const double eps = 1.0 - rg * (1.0 + k_xi * std::cos(k * x0)) / (rg + rd);
        ps.data(f.v, 0)[i] = static_cast<Real>(vg0 + eps * (vd0 - vg0));
        ps.data(f.eps)[i] = static_cast<Real>(eps);
        ps.data(f.deltav, 0)[i] = static_cast<Real>(vd0 - vg0);
      }
      displace(0, k_xi);
      return;
    }
    app::add_particles(s, app::cubic_lattice(dim, s.box_lo(), s.box_hi(), dx), rg * vol, hfact * dx);
    const std::size_t first_dust = ps.size();
    app::add_dust_lattice(s, s.box_lo(), s.box_hi(), dx, rd * vol, hfact * dx);
    for (std::size_t i = 0; i < ps.size(); ++i) ps.data(f.v, 0)[i] = static_cast<Real>(ps.itype[i] == 7 ? vd0 : vg0);
    displace(first_dust, -amp);
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out_dir) {
    const exact::DustyBox box = dustybox_exact(sc);
    std::cout << "dustybox: delta v = " << dustybox_delta_v(s) << " (exact " << exact::dustybox_delta_v(box, s.time())
              << ") at t = " << s.time() << "\n";
    if (const long long m = sc.get_int("setup.mode"); m > 0) {
      const exact::DustyBoxMode got = dustybox_mode_amplitudes(s, static_cast<int>(m));
      // the linear theory over the run in one integration: 101 times from 0 to the run's end
      const int n = 100;
      std::vector<double> times(n + 1);
      for (int i = 0; i < n; ++i) times[i] = s.time() * i / n;
      times[n] = s.time();
      const std::vector<exact::DustyBoxMode> history = dustybox_mode_exact(sc, times);
      const exact::DustyBoxMode &lin = history.back(), &at0 = history.front();
      const double scale = std::abs(lin.rho_d);
      std::cout << "dustybox: mode " << m << ": |rho_d| grew " << std::abs(got.rho_d) / std::abs(at0.rho_d)
                << " times (linear theory " << std::abs(lin.rho_d) / std::abs(at0.rho_d)
                << "); complex amplitudes off the linear theory by rho_d " << std::abs(got.rho_d - lin.rho_d) / scale
                << ", rho_g " << std::abs(got.rho_g - lin.rho_g) / scale << " of |rho_d|\n";
      // the linear theory over the run, for scripts/plot_dustybox_mode.py (the particles' modes
      // come from the snapshots)
      if (!out_dir.empty()) {
        std::vector<std::vector<double>> rows;
        for (int i = 0; i <= n; ++i) {
          const exact::DustyBoxMode& l = history[i];
          rows.push_back({times[i], std::abs(l.rho_d) / std::abs(at0.rho_d), l.rho_d.real(), l.rho_d.imag(),
                          l.rho_g.real(), l.rho_g.imag()});
        }
        app::write_csv(out_dir + "/dustybox_mode.csv",
                       {"dusty box, seeded mode " + std::to_string(m) + " (k = 2 pi m): linear theory (exact::dustybox_mode)",
                        "particles at t = " + std::to_string(s.time()) + ": |rho_d| grew " +
                            std::to_string(std::abs(got.rho_d) / std::abs(at0.rho_d))},
                       {"t", "growth", "rho_d_re", "rho_d_im", "rho_g_re", "rho_g_im"}, rows);
      }
    }
    return 0;
  };
  return spec;
}

exact::DustyBox dustybox_exact(const config::Scene& sc) {
  exact::DustyBox b;
  b.rho_g = sc.get_real("setup.rho_g");
  b.rho_d = sc.get_real("setup.rho_d");
  b.v_g0 = sc.get_real("setup.vg0");
  b.v_d0 = sc.get_real("setup.vd0");
  const std::string drag = sc.get_string("dust.drag");
  if (drag == "constant_ts") {
    b.law = exact::DragLaw::ConstantStoppingTime;
    b.t_s = sc.get_real("dust.ts");
  } else if (drag == "constant_K") {
    b.law = exact::DragLaw::ConstantK;
    b.K0 = sc.get_real("dust.K");
  } else if (drag == "power_law") {
    b.law = exact::DragLaw::PowerLaw;
    b.K0 = sc.get_real("dust.K");
    b.exponent = sc.get_real("dust.power");
  } else if (drag == "epstein" && sc.get_bool("dust.kwok")) {
    // K0 = rho_g rho_d v_th / (rho_grain s), v_th = sqrt(8/pi) c_s
    b.law = exact::DragLaw::EpsteinKwok;
    b.cs = sc.get_real("hydro.cs");
    b.K0 = b.rho_g * b.rho_d * std::sqrt(8 / 3.14159265358979323846) * b.cs /
           (sc.get_real("dust.grain_density") * sc.get_real("dust.grain_size"));
  } else {
    throw config::ConfigError(sc.where("dust.drag") + ": key 'dust.drag' must be constant_K, constant_ts, power_law or epstein (with kwok) for the dusty box");
  }
  return b;
}

std::vector<exact::DustyBoxMode> dustybox_mode_exact(const config::Scene& sc, const std::vector<double>& times) {
  const exact::DustyBox box = dustybox_exact(sc);
  const double k = two_pi * static_cast<double>(sc.get_int("setup.mode"));
  exact::DustyBoxMode at0{};
  at0.rho_d = 0.5 * sc.get_real("setup.amplitude") * box.rho_d;  // A rho_d cos(k x) = A rho_d / 2 (e^ikx + e^-ikx)
  return exact::dustybox_mode(box, sc.get_real("hydro.cs"), k, at0, times);
}

exact::DustyBoxMode dustybox_mode_exact(const config::Scene& sc, double t) {
  return dustybox_mode_exact(sc, std::vector<double>{t}).front();
}

exact::DustyBoxMode dustybox_mode_amplitudes(const Solver& s, int mode) {
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const double k = two_pi * mode;
  const bool one = s.dust().full_one_fluid();
  double vol = 1;
  for (int d = 0; d < s.dim(); ++d) vol *= s.box_hi()[d] - s.box_lo()[d];
  // each phase's mass and momentum: totals and the mode's sums
  double mass[2] = {0, 0}, mom[2] = {0, 0};
  std::complex<double> rho_hat[2], p_hat[2];
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double m = ps.data(f.m)[i], x = ps.data(f.x, 0)[i], v = ps.data(f.v, 0)[i];
    const std::complex<double> e = std::polar(1.0, -k * x);
    double mp[2], vp[2];
    if (one) {
      const double eps = ps.data(f.eps)[i], dv = ps.data(f.deltav, 0)[i];
      mp[0] = m * (1 - eps), vp[0] = v - eps * dv;
      mp[1] = m * eps, vp[1] = v + (1 - eps) * dv;
    } else {
      const int p = ps.itype[i] == 7 ? 1 : 0;
      mp[p] = m, vp[p] = v, mp[1 - p] = 0, vp[1 - p] = 0;
    }
    for (int p = 0; p < 2; ++p) {
      mass[p] += mp[p];
      mom[p] += mp[p] * vp[p];
      rho_hat[p] += mp[p] * e;
      p_hat[p] += mp[p] * vp[p] * e;
    }
  }
  exact::DustyBoxMode r;
  std::complex<double> v_hat[2];
  for (int p = 0; p < 2; ++p) {
    rho_hat[p] /= vol;
    p_hat[p] /= vol;
    // p_hat = (rho v)_hat = rho0 v_hat + v0 rho_hat to first order
    v_hat[p] = (p_hat[p] - (mom[p] / mass[p]) * rho_hat[p]) / (mass[p] / vol);
  }
  r.rho_g = rho_hat[0], r.v_g = v_hat[0], r.rho_d = rho_hat[1], r.v_d = v_hat[1];
  return r;
}

double dustybox_delta_v(const Solver& solver) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  if (s.dust().full_one_fluid()) {  // mass-weighted mean Delta v
    double m = 0, mdv = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      m += ps.data(s.fields().m)[i];
      mdv += ps.data(s.fields().m)[i] * ps.data(s.fields().deltav, 0)[i];
    }
    return mdv / m;
  }
  double pg = 0, pd = 0, mg = 0, md = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double m = ps.data(s.fields().m)[i], v = ps.data(s.fields().v, 0)[i];
    (ps.itype[i] == 7 ? pd : pg) += m * v;
    (ps.itype[i] == 7 ? md : mg) += m;
  }
  return pd / md - pg / mg;
}


// DUSTYSHOCK (Laibe & Price 2012a,b; PHYSICS.md section 7): a 1D isothermal shock tube with
// rho_g = 1 | 0.125 and the same dust-to-gas ratio on both sides; periodic on [-1, 1] (the
// second interface at x = +-1 does not reach |x| <= 0.5 by t = 0.2). K = 0 is compared with the
// decoupled solution, any K > 0 with the strong-coupling limit (one fluid, c_s/sqrt(1 + d2g)).
app::AppSpec dustyshock_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustyshock";
  spec.description = "1D isothermal dusty shock tube with any dust method";
  spec.defaults.tmax = 0.2;
  spec.defaults.dtout = 0.1;
  spec.defaults.eos = "isothermal";
  spec.defaults.dust_method = "one_fluid";
  spec.defaults.drag = "constant_K";
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 400, "particles per unit length", "resolution of the dense (left) state", 8);
    s.add_real("setup.rho_left", 1.0, "code density", "left gas density", above(0.0));
    s.add_real("setup.rho_right", 0.125, "code density", "right gas density", above(0.0));
    s.add_real("setup.dust_to_gas", 1.0, "", "dust-to-gas ratio on both sides", above(0.0));
    s.add_real("setup.v_collide", 0.0, "code velocity",
               "both states (gas and dust) move towards x = 0 at this speed (Mach 2 v/c_s collision)", config::at_least(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 1);
    if (c.dust.method == DustMethod::None)
      throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' must name a dust method for mote-dustyshock");
    if (c.hydro.eos != Eos::Isothermal)
      throw config::ConfigError(sc.where("hydro.eos") + ": key 'hydro.eos' must be isothermal for mote-dustyshock");
    c.box_lo = {-1.0};
    c.box_hi = {1.0};
    c.periodic = {true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const double rl = sc.get_real("setup.rho_left"), rr = sc.get_real("setup.rho_right");
    const double d2g = sc.get_real("setup.dust_to_gas");
    const double dxl = 1.0 / sc.get_int("setup.nx"), dxr = dxl * rl / rr;
    const double hfact = s.params().hfact;
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const bool two = s.dust().two_fluid();
    const double mgas = (two ? 1.0 : 1.0 + d2g) * rl * dxl;
    app::add_particles(s, app::cubic_lattice(1, {-1.0}, {0.0}, dxl), mgas, hfact * dxl);
    app::add_particles(s, app::cubic_lattice(1, {0.0}, {1.0}, dxr), mgas, hfact * dxr);
    if (two) {
      app::add_dust_lattice(s, {-1.0}, {0.0}, dxl, d2g * rl * dxl, hfact * dxl);
      app::add_dust_lattice(s, {0.0}, {1.0}, dxr, d2g * rl * dxl, hfact * dxr);
    } else {
      for (std::size_t i = 0; i < ps.size(); ++i) ps.data(f.eps)[i] = static_cast<Real>(d2g / (1 + d2g));
    }
    const double vc = sc.get_real("setup.v_collide");
    for (std::size_t i = 0; i < ps.size(); ++i) ps.data(f.v)[i] = static_cast<Real>(ps.data(f.x)[i] < 0 ? vc : -vc);
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/dustyshock.csv";
    const DustyShockNorms e = dustyshock_errors(s, sc, csv);
    std::cout << "dustyshock (" << dust_method_name(s.dust().method) << ", K = " << sc.get_real("dust.K")
              << "): L1 errors (|x| <= 0.5) rho_g " << e.rho_gas << ", v_g " << e.v_gas << ", rho_d " << e.rho_dust
              << ", v_d " << e.v_dust << "\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/dustyshock.png", "dusty shock, t = " + std::to_string(s.time()));
    return 0;
  };
  return spec;
}

DustyShockNorms dustyshock_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const double rl = sc.get_real("setup.rho_left"), rr = sc.get_real("setup.rho_right");
  const double d2g = sc.get_real("setup.dust_to_gas"), cs = sc.get_real("hydro.cs");
  const bool coupled = sc.get_real("dust.K") > 0;
  const exact::State gl{rl, 0.0, cs * cs * rl}, gr{rr, 0.0, cs * cs * rr};
  const exact::DustyShockSolution ex =
      coupled ? exact::solve_dustyshock_coupled_isothermal(gl, gr, d2g * rl, d2g * rr, cs)
              : exact::solve_dustyshock_decoupled_isothermal(gl, gr, d2g * rl, d2g * rr, cs);
  const bool two = s.dust().two_fluid(), full = s.dust().full_one_fluid();
  const double t = s.time();
  DustyShockNorms e;
  double wg = 0, wd = 0;
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i];
    if (std::fabs(x) > 0.5) continue;
    const exact::DustyShockState w = ex.sample(x, t);
    const double rho = ps.data(f.rho)[i], v = ps.data(f.v, 0)[i], vol = ps.data(f.m)[i] / rho;
    double rg, rd, vg, vd;
    if (two) {
      const bool dust = ps.itype[i] == 7;
      rg = dust ? std::nan("") : rho;
      rd = dust ? rho : std::nan("");
      vg = dust ? std::nan("") : v;
      vd = dust ? v : std::nan("");
    } else {
      const double eps = ps.data(f.eps)[i], dv = full ? ps.data(f.deltav, 0)[i] : 0.0;
      rg = (1 - eps) * rho;
      rd = eps * rho;
      vg = v - eps * dv;
      vd = v + (1 - eps) * dv;
    }
    if (!std::isnan(rg)) {
      e.rho_gas += vol * std::fabs(rg - w.rho_g);
      e.v_gas += vol * std::fabs(vg - w.v_g);
      wg += vol;
    }
    if (!std::isnan(rd)) {
      e.rho_dust += vol * std::fabs(rd - w.rho_d);
      e.v_dust += vol * std::fabs(vd - w.v_d);
      wd += vol;
    }
    if (!csv_path.empty()) rows.push_back({x, rg, vg, rd, vd, w.rho_g, w.v_g, w.rho_d, w.v_d});
  }
  e.rho_gas /= wg;
  e.v_gas /= wg;
  e.rho_dust /= wd;
  e.v_dust /= wd;
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
    app::write_csv(csv_path,
                   {"dusty shock at t = " + std::to_string(t) + ", method " + dust_method_name(s.dust().method) +
                        (coupled ? " (strong-coupling reference)" : " (decoupled reference)"),
                    "L1: rho_g = " + std::to_string(e.rho_gas) + ", v_g = " + std::to_string(e.v_gas) +
                        ", rho_d = " + std::to_string(e.rho_dust) + ", v_d = " + std::to_string(e.v_dust)},
                   {"x", "rho_g", "v_g", "rho_d", "v_d", "rho_g_exact", "v_g_exact", "rho_d_exact", "v_d_exact"}, rows);
  }
  return e;
}


double gauss_quantile(double y) {
  double z = 0;
  for (int it = 0; it < 60; ++it) {
    const double f = std::erf(z / std::sqrt(2.0)) - y;
    const double fp = std::sqrt(2.0 / 3.14159265358979323846) * std::exp(-0.5 * z * z);
    const double dz = f / fp;
    z -= dz;
    if (std::fabs(dz) < 1e-14) break;
  }
  return z;
}

// DUSTYSETTLE (1D vertical column of a disc; PHYSICS.md section 7): isothermal gas (c_s = H Omega)
// in hydrostatic balance rho_g = rho0 exp(-z^2/2H^2) under -Omega^2 z, dust-to-gas 0.01, Epstein
// drag with t_s = rho_grain s / (rho v_th). In the terminal regime (St = t_s Omega << 1) the dust
// settles at v_z = -Omega^2 z t_s(z).
app::AppSpec dustysettle_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustysettle";
  spec.description = "dust settling in a vertical disc column (1D) against the terminal velocity";
  spec.defaults.tmax = 0.3;
  spec.defaults.dtout = 0.1;
  spec.defaults.eos = "isothermal";
  spec.defaults.dust_method = "one_fluid";
  spec.defaults.drag = "epstein";
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 400, "particles", "gas particles in the column", 16);
    s.add_real("setup.zmax", 3.0, "H", "column half-height", above(0.0));
    s.add_real("setup.dust_to_gas", 0.01, "", "dust-to-gas ratio", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 1);
    if (c.dust.method == DustMethod::None)
      throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' must name a dust method for mote-dustysettle");
    c.external.vertical_omega = 1;  // Omega = 1, H = c_s / Omega = hydro.cs
    const double zmax = sc.get_real("setup.zmax") * sc.get_real("hydro.cs");
    c.box_lo = {-2 * zmax};
    c.box_hi = {2 * zmax};
    c.periodic = {false};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const int n = static_cast<int>(sc.get_int("setup.nx"));
    const double H = sc.get_real("hydro.cs"), zmax = sc.get_real("setup.zmax");
    const double d2g = sc.get_real("setup.dust_to_gas");
    const double ymax = std::erf(zmax / std::sqrt(2.0));
    const double rho0 = 1, mtot = rho0 * H * std::sqrt(2 * 3.14159265358979323846) * ymax;
    const bool two = s.dust().two_fluid();
    const double mgas = mtot / n * (two ? 1.0 : 1.0 + d2g);
    auto column = [&](double shift) {
      std::vector<std::vector<double>> pts;
      for (int k = 0; k < n; ++k) pts.push_back({H * gauss_quantile(ymax * (2 * (k + 0.5 + shift) / n - 1))});
      return pts;
    };
    const double hfact = s.params().hfact;
    app::add_particles(s, column(0), mgas, hfact * mtot / n / rho0);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    if (two) {
      const std::size_t ngas = ps.size();
      auto pts = column(0.5);
      pts.pop_back();
      app::add_particles(s, pts, mtot / n * d2g, hfact * mtot / n / rho0);
      for (std::size_t i = ngas; i < ps.size(); ++i) ps.itype[i] = 7;
    } else {
      for (std::size_t i = 0; i < ps.size(); ++i) ps.data(f.eps)[i] = static_cast<Real>(d2g / (1 + d2g));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string&) {
    const double r = dustysettle_ratio(s, sc);
    std::cout << "dustysettle (" << dust_method_name(s.dust().method) << "): mean (v_d - v_g) / (-Omega^2 z t_s) = " << r
              << " over 0.3 H < |z| < 1.5 H\n";
    return 0;
  };
  return spec;
}

// Mean over 0.3 H < |z| < 1.5 H of the dust velocity relative to the gas, v_d - v_g, over the
// terminal velocity -Omega^2 z t_s (t_s from the drag law at the local mixture density). The
// relative velocity is used because the SPH column itself slowly readjusts (its free surfaces are
// not exactly in balance), which moves gas and dust together.
double dustysettle_ratio(const Solver& solver, const config::Scene& sc) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const DustParams& dp = s.dust();
  const double H = sc.get_real("hydro.cs");
  // two-fluid: the gas velocity at a dust particle, interpolated linearly between gas particles
  std::vector<std::pair<double, double>> gas;
  if (dp.two_fluid()) {
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.itype[i] == 1) gas.emplace_back(ps.data(f.x, 0)[i], ps.data(f.v, 0)[i]);
    std::sort(gas.begin(), gas.end());
  }
  auto vgas_at = [&](double z) {
    auto it = std::lower_bound(gas.begin(), gas.end(), std::make_pair(z, -1e300));
    if (it == gas.begin() || it == gas.end()) return it == gas.end() ? gas.back().second : it->second;
    const auto lo = *(it - 1), hi = *it;
    return lo.second + (hi.second - lo.second) * (z - lo.first) / (hi.first - lo.first);
  };
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double z = ps.data(f.x, 0)[i];
    if (std::fabs(z) < 0.3 * H || std::fabs(z) > 1.5 * H) continue;
    double rel, rho_mix;
    if (dp.two_fluid()) {
      if (ps.itype[i] != 7) continue;
      rel = ps.data(f.v, 0)[i] - vgas_at(z);
      rho_mix = ps.data(f.rho)[i] * (1 + 1 / sc.get_real("setup.dust_to_gas"));  // local gas + dust
    } else {
      const double eps = ps.data(f.eps)[i];
      rel = 0;
      if (dp.full_one_fluid()) {
        rel = ps.data(f.deltav, 0)[i];
      } else if (dp.diffuses()) {
        // terminal velocity: Delta v = t_s grad P / rho_g = -(rho/rho_g) t_s a_pressure
        const double apress = ps.data(f.a, 0)[i] + z;  // a minus the external -Omega^2 z
        rel = -apress * ps.data(f.tstop)[i] / (1 - eps);
      }
      rho_mix = ps.data(f.rho)[i];
    }
    const double ts = dust::stopping_time(dp, static_cast<Real>(rho_mix), 0, static_cast<Real>(H));
    sum += rel / (-z * ts);
    ++n;
  }
  return sum / n;
}

}  // namespace mote::problems
