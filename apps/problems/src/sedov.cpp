// Sedov-Taylor blast wave in 3D (Sedov 1959): energy E deposited at the centre of a uniform,
// cold, periodic box, spread over the central particles with the kernel; compared inside
// r < 1.5 R_shock with the similarity solution (exact::SedovSolution).
#include <algorithm>
#include <cmath>
#include <iostream>

#include "mote/exact/exact.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/problems/problems.hpp"

namespace mote::problems {

using config::above;

app::AppSpec sedov_spec() {
  app::AppSpec spec;
  spec.name = "mote-sedov";
  spec.description = "3D Sedov-Taylor blast wave against the similarity solution";
  spec.defaults.tmax = 0.05;
  spec.defaults.dtout = 0.01;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 32, "particles per unit length", "lattice resolution", 8);
    s.add_real("setup.energy", 1.0, "code energy", "blast energy", above(0.0));
    s.add_real("setup.P0", 1e-5, "code pressure", "ambient pressure", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 3);
    c.box_lo = {-0.5, -0.5, -0.5};
    c.box_hi = {0.5, 0.5, 0.5};
    c.periodic = {true, true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const double dx = 1.0 / sc.get_int("setup.nx");
    const double h0 = s.params().hfact * dx;
    app::add_particles(s, app::cubic_lattice(3, s.box_lo(), s.box_hi(), dx), dx * dx * dx, h0);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    if (!f.u.valid()) throw config::ConfigError(sc.where("hydro.eos") + ": key 'hydro.eos' must be adiabatic for the Sedov blast");
    const double gam = s.params().gamma;
    const double u0 = sc.get_real("setup.P0") / (gam - 1);
    const double E = sc.get_real("setup.energy");
    const double rblast = 2 * h0;
    std::vector<double> w(ps.size(), 0.0);
    double wsum = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += double(ps.data(f.x, d)[i]) * ps.data(f.x, d)[i];
      const double r = std::sqrt(r2);
      if (r < rblast) w[i] = KernelND<M4Kernel, 3>::w(static_cast<Real>(r), static_cast<Real>(1 / h0));
      wsum += w[i];
    }
    const double m = dx * dx * dx;
    for (std::size_t i = 0; i < ps.size(); ++i)
      ps.data(f.u)[i] = static_cast<Real>(u0 + E * w[i] / (m * wsum));
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/sedov.csv";
    const Norms e = sedov_errors(s, sc, csv);
    std::cout << "sedov: L1 errors (r < 1.5 R_shock) rho " << e.l1_rho << "  v_r " << e.l1_v << "  P " << e.l1_P
              << "\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/sedov.png", "Sedov blast, t = " + std::to_string(s.time()), "r");
    return 0;
  };
  return spec;
}

Norms sedov_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const double gam = s.params().gamma, t = s.time();
  const exact::SedovSolution sed(gam, 3, sc.get_real("setup.energy"), 1.0, sc.get_real("setup.P0"));
  const double rmax = 1.5 * sed.shock_radius(t);
  Norms n;
  double wsum = 0;
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    double r2 = 0, vr = 0;
    for (int d = 0; d < 3; ++d) r2 += double(ps.data(f.x, d)[i]) * ps.data(f.x, d)[i];
    const double r = std::sqrt(r2);
    if (r > rmax || r == 0) continue;
    for (int d = 0; d < 3; ++d) vr += double(ps.data(f.v, d)[i]) * ps.data(f.x, d)[i] / r;
    const double rho = ps.data(f.rho)[i], P = (gam - 1) * rho * ps.data(f.u)[i];
    const exact::State ex = sed.sample(r, t);
    const double w = ps.data(f.m)[i] / rho;
    wsum += w;
    n.l1_rho += w * std::fabs(rho - ex.rho);
    n.l1_v += w * std::fabs(vr - ex.v);
    n.l1_P += w * std::fabs(P - ex.P);
    ++n.npart;
    if (!csv_path.empty()) rows.push_back({r, rho, vr, P, ex.rho, ex.v, ex.P});
  }
  if (wsum > 0) {
    n.l1_rho /= wsum;
    n.l1_v /= wsum;
    n.l1_P /= wsum;
  }
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end());
    app::write_csv(csv_path,
                   {"Sedov blast at t = " + std::to_string(t) + ", R_shock = " + std::to_string(sed.shock_radius(t)),
                    "L1 rho = " + std::to_string(n.l1_rho) + ", L1 v = " + std::to_string(n.l1_v) +
                        ", L1 P = " + std::to_string(n.l1_P)},
                   {"r", "rho", "v", "P", "rho_exact", "v_exact", "P_exact"}, rows);
  }
  return n;
}

}  // namespace mote::problems
