// Linear sound wave: rho = rho0 (1 + A sin kx), v = c A sin kx along x in a periodic box, set up by
// displacing equal-mass lattice particles (x = x0 + (A/k) cos k x0 gives delta rho = A rho0 sin kx to
// first order). No dissipation by default, so the error measures the scheme's own truncation error.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "mote/exact/exact.hpp"
#include "mote/problems/problems.hpp"

namespace mote::problems {

using config::above;

namespace {
constexpr double two_pi = 6.283185307179586;
exact::SoundWave wave_of(const config::Scene& sc) {
  exact::SoundWave w;
  w.rho0 = 1.0;
  w.amplitude = sc.get_real("setup.amplitude");
  w.wavenumber = two_pi;
  return w;
}
}  // namespace

app::AppSpec soundwave_spec() {
  app::AppSpec spec;
  spec.name = "mote-soundwave";
  spec.description = "linear sound wave in a periodic box (1D-3D) against the exact solution";
  spec.defaults.tmax = 1.0;
  spec.defaults.dtout = 0.5;
  spec.defaults.alpha = 0.0;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.tol_h = 1e-10;  // h errors act as force noise of order (dh/h) P/h: keep them far below A
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.dim", 1, "", "dimension", 1, 3);
    s.add_int("setup.nx", 64, "particles per wavelength", "resolution along the wave", 8);
    s.add_real("setup.amplitude", 1e-4, "", "relative density amplitude A", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    const int dim = static_cast<int>(sc.get_int("setup.dim"));
    SolverConfig c = app::solver_config_from_scene(sc, dim);
    const double dx = 1.0 / sc.get_int("setup.nx");
    c.box_lo = {0.0, 0.0, 0.0};
    c.box_hi = {1.0, 8 * dx, 8 * dx};
    c.periodic = {true, true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const int dim = s.dim();
    const double dx = 1.0 / sc.get_int("setup.nx");
    const double A = sc.get_real("setup.amplitude"), k = two_pi;
    const double mass = std::pow(dx, dim);  // rho0 = 1
    app::add_particles(s, app::cubic_lattice(dim, s.box_lo(), s.box_hi(), dx), mass, s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    const double gam = s.params().gamma;
    // sound speed 1: adiabatic P0 = rho0/gamma; isothermal hydro.cs is the sound speed
    const double c = s.params().eos == Eos::Adiabatic ? 1.0 : s.params().cs0;
    const double u0 = 1.0 / (gam * (gam - 1));
    const double lo = s.box_lo()[0], L = s.box_hi()[0] - lo;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      Real& x = ps.data(f.x, 0)[i];
      const double x0 = x;
      double xp = x0 + A / k * std::cos(k * x0);
      xp -= L * std::floor((xp - lo) / L);  // into the periodic box: A / k can move the last particles past its end
      x = static_cast<Real>(xp);
      const double sn = std::sin(k * x);
      ps.data(f.v, 0)[i] = static_cast<Real>(c * A * sn);
      if (f.u.valid()) ps.data(f.u)[i] = static_cast<Real>(u0 * (1 + (gam - 1) * A * sn));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/soundwave.csv";
    const Norms e = soundwave_errors(s, sc, csv);
    std::cout << "soundwave: relative L2 error of v " << e.l2_v << ", of rho " << e.l2_rho << "\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/soundwave.png", "sound wave, t = " + std::to_string(s.time()));
    return 0;
  };
  return spec;
}

Norms soundwave_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  exact::SoundWave w = wave_of(sc);
  const bool adiabatic = s.params().eos == Eos::Adiabatic;
  w.cs = adiabatic ? 1.0 : s.params().cs0;
  const double gam = s.params().gamma, t = s.time(), A = w.amplitude;
  Norms n;
  std::vector<std::vector<double>> rows;
  // The density is compared about its measured mean: summation on a lattice carries a uniform
  // offset (about 2e-3 for M4, hfact 1.2 in 1D) that is larger than the wave amplitude.
  double rho_mean = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) rho_mean += ps.data(f.rho)[i];
  rho_mean /= static_cast<double>(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i];
    const exact::WaveState ex = adiabatic ? exact::sound_wave_adiabatic(w, gam, x, t) : exact::sound_wave_isothermal(w, x, t);
    const double rho = ps.data(f.rho)[i] - rho_mean + w.rho0, v = ps.data(f.v, 0)[i];
    n.l2_v += (v - ex.v) * (v - ex.v);
    n.l2_rho += (rho - ex.rho) * (rho - ex.rho);
    n.l1_v += std::fabs(v - ex.v);
    n.l1_rho += std::fabs(rho - ex.rho);
    ++n.npart;
    if (!csv_path.empty() && (s.dim() == 1 || (std::fabs(ps.data(f.x, 1)[i] - ps.data(f.x, 1)[0]) < 1e-12)))
      rows.push_back({x, rho, v, ex.rho, ex.v});
  }
  const double N = static_cast<double>(n.npart);
  n.l2_v = std::sqrt(n.l2_v / N) / (w.cs * A);
  n.l2_rho = std::sqrt(n.l2_rho / N) / (w.rho0 * A);
  n.l1_v /= N * w.cs * A;
  n.l1_rho /= N * w.rho0 * A;
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end());
    app::write_csv(csv_path,
                   {"sound wave at t = " + std::to_string(t) + ", " + std::to_string(ps.size()) + " particles",
                    "relative L2 v = " + std::to_string(n.l2_v) + ", relative L2 rho = " + std::to_string(n.l2_rho)},
                   {"x", "rho", "v", "rho_exact", "v_exact"}, rows);
  }
  return n;
}

}  // namespace mote::problems
