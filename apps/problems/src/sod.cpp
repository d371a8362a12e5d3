// Sod shock tube (Sod 1978, J. Comput. Phys. 27, 1): rho = 1 | 0.125, P = 1 | 0.1, gamma = 1.4.
// Equal-mass particles on lattices whose spacing carries the density jump; periodic in x on [-1, 1]
// (the second interface at x = +-1 does not reach |x| <= 0.5 by t = 0.2).
#include <algorithm>
#include <cmath>
#include <iostream>

#include "mote/exact/exact.hpp"
#include "mote/problems/problems.hpp"

namespace mote::problems {

using config::above;

app::AppSpec sod_spec() {
  app::AppSpec spec;
  spec.name = "mote-sod";
  spec.description = "Sod shock tube in 1D or 3D against the exact Riemann solution";
  spec.defaults.tmax = 0.2;
  spec.defaults.dtout = 0.05;
  spec.defaults.gamma = 1.4;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.dim", 1, "", "dimension (1 or 3)", 1, 3);
    s.add_int("setup.nx", 400, "particles per unit length", "resolution of the dense (left) state", 8);
    s.add_real("setup.rho_left", 1.0, "code density", "left density", above(0.0));
    s.add_real("setup.P_left", 1.0, "code pressure", "left pressure", above(0.0));
    s.add_real("setup.rho_right", 0.125, "code density", "right density", above(0.0));
    s.add_real("setup.P_right", 0.1, "code pressure", "right pressure", above(0.0));
  };
  spec.configure = [](const config::Scene& sc) {
    const int dim = static_cast<int>(sc.get_int("setup.dim"));
    if (dim == 2) throw config::ConfigError(sc.where("setup.dim") + ": key 'setup.dim' must be 1 or 3, got 2");
    SolverConfig c = app::solver_config_from_scene(sc, dim);
    const double dx = 1.0 / sc.get_int("setup.nx");
    const double ratio = std::pow(sc.get_real("setup.rho_left") / sc.get_real("setup.rho_right"), 1.0 / dim);
    const double ly = 12 * dx * std::ceil(ratio);  // cross-section: a multiple of both spacings
    c.box_lo = {-1.0, 0.0, 0.0};
    c.box_hi = {1.0, ly, ly};
    c.periodic = {true, true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const int dim = s.dim();
    const double rhoL = sc.get_real("setup.rho_left"), rhoR = sc.get_real("setup.rho_right");
    const double dxL = 1.0 / sc.get_int("setup.nx");
    const double ratio = std::pow(rhoL / rhoR, 1.0 / dim);
    const double dxR = dxL * ratio;
    if (dim == 3 && std::fabs(ratio - std::round(ratio)) > 1e-9)
      throw config::ConfigError("in 3D the density ratio setup.rho_left / setup.rho_right = " + app::number_text(rhoL / rhoR) +
                                " must be the cube of an integer, so that the lattice spacings tile the tube (setup.rho_left: " +
                                sc.where("setup.rho_left") + "; setup.rho_right: " + sc.where("setup.rho_right") + ")");
    const std::vector<double> lo = s.box_lo(), hi = s.box_hi();
    std::vector<double> loL = lo, hiL = hi, loR = lo, hiR = hi;
    hiL[0] = 0.0;
    loR[0] = 0.0;
    const double mass = rhoL * std::pow(dxL, dim);
    const double hfact = s.params().hfact;
    app::add_particles(s, app::cubic_lattice(dim, loL, hiL, dxL), mass, hfact * dxL);
    app::add_particles(s, app::cubic_lattice(dim, loR, hiR, dxR), mass, hfact * dxR);
    ParticleSet& ps = s.particles();
    const double gam = s.params().gamma;
    const double PL = sc.get_real("setup.P_left"), PR = sc.get_real("setup.P_right");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const bool left = ps.data(s.fields().x, 0)[i] < 0;
      if (s.fields().u.valid())
        ps.data(s.fields().u)[i] = static_cast<Real>(left ? PL / ((gam - 1) * rhoL) : PR / ((gam - 1) * rhoR));
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const std::string csv = out + "/sod.csv";
    const Norms e = sod_errors(s, sc, csv);
    std::cout << "sod: L1 errors (|x| <= 0.5) rho " << e.l1_rho << "  v " << e.l1_v << "  P " << e.l1_P
              << "  (" << e.npart << " particles compared)\nwrote " << csv << "\n";
    app::plot_profile(csv, out + "/sod.png", "Sod shock tube, t = " + std::to_string(s.time()));
    return 0;
  };
  return spec;
}

Norms sod_errors(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const double gam = s.params().gamma;
  exact::State L{sc.get_real("setup.rho_left"), 0.0, sc.get_real("setup.P_left")};
  exact::State R{sc.get_real("setup.rho_right"), 0.0, sc.get_real("setup.P_right")};
  const exact::RiemannSolution rs = exact::solve_riemann_adiabatic(L, R, gam, 0.0);
  const double t = s.time();
  Norms n;
  double wsum = 0;
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i];
    if (std::fabs(x) > 0.5) continue;
    const double rho = ps.data(f.rho)[i], v = ps.data(f.v, 0)[i];
    const double u = f.u.valid() ? ps.data(f.u)[i] : 0.0;
    const double P = (gam - 1) * rho * u;
    const exact::State ex = rs.sample(x, t);
    const double uex = exact::specific_internal_energy(ex, gam);
    const double w = ps.data(f.m)[i] / rho;
    wsum += w;
    n.l1_rho += w * std::fabs(rho - ex.rho);
    n.l1_v += w * std::fabs(v - ex.v);
    n.l1_P += w * std::fabs(P - ex.P);
    n.l2_rho += w * (rho - ex.rho) * (rho - ex.rho);
    n.l2_v += w * (v - ex.v) * (v - ex.v);
    ++n.npart;
    if (!csv_path.empty()) rows.push_back({x, rho, v, P, u, ex.rho, ex.v, ex.P, uex});
  }
  n.l1_rho /= wsum;
  n.l1_v /= wsum;
  n.l1_P /= wsum;
  n.l2_rho = std::sqrt(n.l2_rho / wsum);
  n.l2_v = std::sqrt(n.l2_v / wsum);
  if (!csv_path.empty()) {
    std::sort(rows.begin(), rows.end());
    app::write_csv(csv_path,
                   {"Sod shock tube at t = " + std::to_string(t) + ", " + std::to_string(ps.size()) + " particles",
                    "L1 rho = " + std::to_string(n.l1_rho) + ", L1 v = " + std::to_string(n.l1_v) +
                        ", L1 P = " + std::to_string(n.l1_P)},
                   {"x", "rho", "v", "P", "u", "rho_exact", "v_exact", "P_exact", "u_exact"}, rows);
  }
  return n;
}

}  // namespace mote::problems
