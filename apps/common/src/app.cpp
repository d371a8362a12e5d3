// The shared app driver (see app.hpp).
#include "mote/app/app.hpp"
#include "mote/app/dust_auto.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>

#include "mote/app/snapshot_io.hpp"
#include "mote/io/io.hpp"

#ifndef MOTE_SOURCE_DIR
#define MOTE_SOURCE_DIR "."
#endif

namespace mote::app {

using config::above;
using config::at_least;
using config::at_most;
using config::below;

void add_common_keys(config::Schema& s, const CommonDefaults& df) {
  s.add_real("run.tmax", df.tmax, "code time", "time at which the run stops", at_least(0.0));
  s.add_real("run.dtout", df.dtout, "code time", "interval between snapshots", above(0.0));
  s.add_int("run.nmax", -1, "steps", "stop after this many steps (-1: no limit)", -1);
  s.add_string("run.format", "hdf5", "snapshot format", {"hdf5", "phantom", "both"});
  s.add_string("run.prefix", "snap", "snapshot file name prefix");
  s.add_real("run.progress", 5.0, "s", "seconds between progress lines", above(0.0));
  s.add_string("kernel.type", df.kernel, "smoothing kernel",
               {"M4", "M5", "M6", "WendlandC2", "WendlandC4", "WendlandC6"});
  s.add_real("hydro.hfact", 1.2, "", "h = hfact (m/rho)^(1/d)", above(0.0));
  s.add_real("hydro.tol_h", df.tol_h, "", "relative tolerance of the smoothing-length iteration", above(0.0), below(0.1));
  s.add_string("hydro.eos", df.eos, "equation of state", {"adiabatic", "isothermal", "locally_isothermal"});
  s.add_real("hydro.gamma", df.gamma, "", "adiabatic index (adiabatic EOS)", above(1.0));
  s.add_real("hydro.cs", 1.0, "code velocity", "isothermal sound speed (at hydro.r0 if locally isothermal)", above(0.0));
  s.add_real("hydro.q", 0.25, "", "locally isothermal: cs = hydro.cs (R/hydro.r0)^-q");
  s.add_real("hydro.r0", 1.0, "code length", "locally isothermal reference radius", above(0.0));
  s.add_real("visc.alpha", df.alpha, "", "artificial viscosity (initial value with a switch)", at_least(0.0));
  s.add_real("visc.alpha_min", 0.1, "", "switch: minimum alpha", at_least(0.0));
  s.add_real("visc.alpha_max", 1.0, "", "switch: maximum alpha", at_least(0.0));
  s.add_real("visc.beta", 2.0, "", "signal-velocity beta", at_least(0.0));
  s.add_real("visc.alpha_u", df.alpha_u, "", "artificial conductivity", at_least(0.0));
  s.add_string("visc.switch", "none", "viscosity switch", {"none", "morris_monaghan", "cullen_dehnen"});
  s.add_real("visc.sigma_decay", 0.1, "", "switch decay constant", above(0.0));
  s.add_real("timestep.c_cour", 0.3, "", "Courant factor", above(0.0), at_most(1.0));
  s.add_real("timestep.c_force", 0.25, "", "force time-step factor", above(0.0), at_most(1.0));
  s.add_real("neighbours.skin", 0.1, "", "neighbour-list skin (fraction of the search radius)", at_least(0.0), at_most(1.0));
  s.add_bool("neighbours.cache", true, "reuse neighbour lists across steps while the skin allows");
  s.add_string("dust.method", df.dust_method,
               "dust method: none, two_fluid (dust particles, explicit drag), one_fluid (full, with Delta v), tva (terminal-velocity approximation), heavy (zeroth order, eps advected), auto (the cheapest valid for the scene's stopping times, printed at start-up)",
               {"none", "two_fluid", "one_fluid", "tva", "heavy", "auto"});
  s.add_string("dust.drag_integration", "explicit", "two_fluid: explicit drag (dt < c_drag t_s) or implicit (any dt)",
               {"explicit", "implicit"});
  s.add_real("dust.c_drag", 0.9, "", "two_fluid explicit drag time step: dt < c_drag min t_s", above(0.0), at_most(1.0));
  s.add_string("dust.drag_heating", "exact",
               "two_fluid explicit drag with an energy equation: heat the gas by exactly the kinetic energy the drag removes (exact: integrated over the kicks, one more pass over the gas-dust pairs a step) or by its rate at the force evaluation's velocities (rate: cheaper, off by up to half of it at dt near t_s)",
               {"exact", "rate"});
  s.add_string("dust.variable", "sqrt_rho_eps", "tva: evolve s = sqrt(eps rho) (eps >= 0 by construction) or eps", {"sqrt_rho_eps", "eps"});
  s.add_string("dust.drag", df.drag, "drag law", {"constant_K", "constant_ts", "epstein", "stokes", "power_law"});
  s.add_bool("dust.kwok", true, "epstein: supersonic correction sqrt(1 + 9 pi dv^2/(128 c_s^2)) (Kwok 1975)");
  s.add_real("dust.mean_free_path", 1.0, "code length", "stokes: gas mean free path (kinematic viscosity lambda v_th/2)", above(0.0));
  s.add_real("dust.power", 1.0, "", "power_law: K = dust.K |dv|^power", above(0.0));
  s.add_real("dust.K", 1.0, "code density / code time", "constant drag coefficient (drag = constant_K; 0: no drag)", at_least(0.0));
  s.add_real("dust.ts", 0.1, "code time", "constant stopping time (drag = constant_ts)", above(0.0));
  s.add_real("dust.grain_size", 1.0, "code length", "grain radius (drag = epstein)", above(0.0));
  s.add_real("dust.grain_density", 1.0, "code density", "intrinsic grain density (drag = epstein)", above(0.0));
  s.add_real("dust.c_diff", 0.2, "", "tva time step factor: dt < c_diff h^2/(eps t_s c_s^2) (0.5 is unstable in 1D)", above(0.0), at_most(1.0));
  s.add_bool("mhd.enabled", df.mhd, "magnetohydrodynamics (SPMHD): evolve the field Bxyz (units with mu_0 = 1)");
  s.add_bool("mhd.cleaning", true, "constrained hyperbolic/parabolic divergence cleaning (psi/c_h)");
  s.add_real("mhd.sigma", df.mhd_sigma, "", "cleaning damping: tau = h/(sigma c_h) (0.2-0.3 in 2D, 0.8-1.2 in 3D)", at_least(0.0));
  s.add_real("mhd.overclean", 1.0, "", "cleaning speed c_h over the largest fast magnetosonic speed", above(0.0));
  s.add_string("mhd.resistivity", "switch", "artificial resistivity: switch (alpha_B = min(h|grad B|/|B|, mhd.alpha_B), Tricco & Price 2013), constant (mhd.alpha_B) or none",
               {"switch", "constant", "none"});
  s.add_real("mhd.alpha_B", 1.0, "", "artificial resistivity: the constant, or the cap of the switch", at_least(0.0));
  s.add_bool("mhd.tensile_correction", true, "subtract B div B from the magnetic force (Borve et al. 2001)");
  s.add_real("mhd.eta_ohm", 0.0, "code length^2 / code time", "non-ideal: Ohmic resistivity eta_O", at_least(0.0));
  s.add_real("mhd.eta_hall", 0.0, "code length^2 / code time", "non-ideal: Hall coefficient eta_H (either sign)");
  s.add_real("mhd.eta_ad", 0.0, "code length^2 / code time", "non-ideal: ambipolar diffusion eta_A (constant)", at_least(0.0));
  s.add_real("mhd.gamma_ad", 0.0, "1 / (code density code time)", "non-ideal: strong-coupling ambipolar drag coefficient (> 0: eta_A = B^2/(gamma_AD rho_i rho), replaces mhd.eta_ad)", at_least(0.0));
  s.add_real("mhd.rho_ion", 1.0, "code density", "non-ideal: ion density for the strong-coupling ambipolar form", above(0.0));
  s.add_real("mhd.c_nonideal", 0.15915494309189535, "", "non-ideal time step: dt < c h^2 / eta", above(0.0), at_most(1.0));
  s.add_bool("mhd.sts", false, "non-ideal: Ohmic and ambipolar terms by super-time-stepping (Alexiades et al. 1996)");
  s.add_real("mhd.sts_nu", 0.01, "", "super-time-stepping damping parameter nu", above(0.0), at_most(1.0));
  s.add_real_list("external.gravity", {0.0, 0.0, 0.0}, "code acceleration", "uniform gravity vector", 3, 3);
  s.add_real("external.point_mass", 0.0, "G M (code units)", "point mass at external.centre (0: none)", at_least(0.0));
  s.add_real("external.softening", 0.0, "code length", "point-mass softening", at_least(0.0));
  s.add_real("external.accretion_radius", df.accretion_radius, "code length", "point mass: particles closer are removed (0: none)",
             at_least(0.0));
  s.add_real_list("external.centre", {0.0, 0.0, 0.0}, "code length", "point-mass position", 3, 3);
  s.add_real("external.vertical_omega", 0.0, "1 / code time", "vertical disc gravity -Omega^2 z on the last axis (0: none)", at_least(0.0));
}

SolverConfig solver_config_from_scene(const config::Scene& sc, int dim) {
  SolverConfig c;
  HydroParams& p = c.hydro;
  p.dim = dim;
  p.kernel = parse_kernel(sc.get_string("kernel.type"));
  p.hfact = sc.get_real("hydro.hfact");
  p.tol_h = sc.get_real("hydro.tol_h");
  const std::string eos = sc.get_string("hydro.eos");
  p.eos = eos == "adiabatic" ? Eos::Adiabatic : (eos == "isothermal" ? Eos::Isothermal : Eos::LocallyIsothermal);
  p.gamma = sc.get_real("hydro.gamma");
  p.cs0 = sc.get_real("hydro.cs");
  p.q_cs = sc.get_real("hydro.q");
  p.r0 = sc.get_real("hydro.r0");
  p.alpha = sc.get_real("visc.alpha");
  p.alpha_min = sc.get_real("visc.alpha_min");
  p.alpha_max = sc.get_real("visc.alpha_max");
  p.beta = sc.get_real("visc.beta");
  p.alpha_u = sc.get_real("visc.alpha_u");
  const std::string sw = sc.get_string("visc.switch");
  p.visc_switch = sw == "none" ? ViscositySwitch::None
                               : (sw == "morris_monaghan" ? ViscositySwitch::MorrisMonaghan : ViscositySwitch::CullenDehnen);
  p.sigma_decay = sc.get_real("visc.sigma_decay");
  p.c_cour = sc.get_real("timestep.c_cour");
  p.c_force = sc.get_real("timestep.c_force");
  p.skin = sc.get_real("neighbours.skin");
  p.cache_neighbours = sc.get_bool("neighbours.cache");
  if (p.visc_switch != ViscositySwitch::None && p.alpha_min > p.alpha_max)
    throw config::ConfigError(sc.where("visc.alpha_min") + ": key 'visc.alpha_min' = " + number_text(p.alpha_min) +
                              " must be <= visc.alpha_max = " + number_text(p.alpha_max) + " (" +
                              sc.where("visc.alpha_max") + ")");
  const std::string dm = sc.get_string("dust.method");
  if (dm == "auto")
    throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' = auto must be resolved before the solver is "
                              "configured (app::resolve_dust_method)");
  c.dust.method = dm == "tva"         ? DustMethod::TerminalVelocity
                  : dm == "heavy"     ? DustMethod::HeavyFluid
                  : dm == "two_fluid" ? DustMethod::TwoFluid
                  : dm == "one_fluid" ? DustMethod::OneFluid
                                      : DustMethod::None;
  c.dust.c_drag = sc.get_real("dust.c_drag");
  c.dust.run_time = sc.get_real("run.tmax");
  c.dust.run_steps = sc.get_int("run.nmax");
  c.dust.implicit_drag = sc.get_string("dust.drag_integration") == "implicit";
  c.dust.exact_drag_heating = sc.get_string("dust.drag_heating") == "exact";
  c.dust.sqrt_rho_eps = sc.get_string("dust.variable") == "sqrt_rho_eps";
  const std::string dl = sc.get_string("dust.drag");
  c.dust.drag = dl == "constant_K"  ? DragLaw::ConstantK
                : dl == "epstein"   ? DragLaw::Epstein
                : dl == "stokes"    ? DragLaw::Stokes
                : dl == "power_law" ? DragLaw::PowerLaw
                                    : DragLaw::ConstantTs;
  c.dust.kwok = sc.get_bool("dust.kwok");
  c.dust.mean_free_path = sc.get_real("dust.mean_free_path");
  c.dust.power = sc.get_real("dust.power");
  if (c.dust.drag == DragLaw::PowerLaw && (c.dust.method == DustMethod::TerminalVelocity || c.dust.method == DustMethod::HeavyFluid))
    throw config::ConfigError(sc.where("dust.drag") + ": key 'dust.drag' = power_law needs Delta v: use dust.method = one_fluid or two_fluid");
  c.dust.K = sc.get_real("dust.K");
  c.dust.ts = sc.get_real("dust.ts");
  c.dust.grain_size = sc.get_real("dust.grain_size");
  c.dust.grain_density = sc.get_real("dust.grain_density");
  c.dust.c_diff = sc.get_real("dust.c_diff");
  if (c.dust.one_fluid() && c.dust.drag == DragLaw::ConstantK && c.dust.K == 0)
    throw config::ConfigError(sc.where("dust.K") + ": key 'dust.K' = 0 (no drag) needs dust.method = two_fluid; the one-fluid methods (" +
                              dm + ") describe coupled dust");
  c.mhd.enabled = sc.get_bool("mhd.enabled");
  c.mhd.cleaning = sc.get_bool("mhd.cleaning");
  c.mhd.sigma = sc.get_real("mhd.sigma");
  c.mhd.overclean = sc.get_real("mhd.overclean");
  const std::string rs = sc.get_string("mhd.resistivity");
  c.mhd.resistivity = rs == "none" ? Resistivity::None : rs == "constant" ? Resistivity::Constant : Resistivity::Switch;
  c.mhd.alpha_B = sc.get_real("mhd.alpha_B");
  c.mhd.tensile_correction = sc.get_bool("mhd.tensile_correction");
  c.mhd.eta_ohm = sc.get_real("mhd.eta_ohm");
  c.mhd.eta_hall = sc.get_real("mhd.eta_hall");
  c.mhd.eta_ad = sc.get_real("mhd.eta_ad");
  c.mhd.gamma_ad = sc.get_real("mhd.gamma_ad");
  c.mhd.rho_ion = sc.get_real("mhd.rho_ion");
  c.mhd.c_nonideal = sc.get_real("mhd.c_nonideal");
  c.mhd.sts = sc.get_bool("mhd.sts");
  c.mhd.sts_nu = sc.get_real("mhd.sts_nu");
  if (c.mhd.enabled && c.dust.diffuses())
    throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' = tva with mhd.enabled: the terminal velocity would need the "
                              "Lorentz force on the gas; use dust.method = one_fluid, heavy or two_fluid");
  const auto g = sc.get_real_list("external.gravity");
  for (int d = 0; d < 3; ++d) c.external.g[d] = static_cast<Real>(g[d]);
  c.external.uniform = g[0] != 0 || g[1] != 0 || g[2] != 0;
  c.external.gm = sc.get_real("external.point_mass");
  c.external.point_mass = c.external.gm > 0;
  c.external.softening = sc.get_real("external.softening");
  c.external.accretion_radius = sc.get_real("external.accretion_radius");
  c.external.vertical_omega = sc.get_real("external.vertical_omega");
  const auto ctr = sc.get_real_list("external.centre");
  for (int d = 0; d < 3; ++d) c.external.centre[d] = static_cast<Real>(ctr[d]);
  return c;
}

std::vector<std::vector<double>> cubic_lattice(int dim, const std::vector<double>& lo,
                                               const std::vector<double>& hi, double dx) {
  int n[3] = {1, 1, 1};
  for (int d = 0; d < dim; ++d) n[d] = std::max(1, static_cast<int>(std::lround((hi[d] - lo[d]) / dx)));
  std::vector<std::vector<double>> pts;
  pts.reserve(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        std::vector<double> p(dim);
        const int idx[3] = {i, j, k};
        for (int d = 0; d < dim; ++d) p[d] = lo[d] + (idx[d] + 0.5) * (hi[d] - lo[d]) / n[d];
        pts.push_back(std::move(p));
      }
  return pts;
}

void add_particles(Solver& s, const std::vector<std::vector<double>>& points, double mass, double h) {
  ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const std::size_t n0 = ps.size();
  ps.resize(n0 + points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t i = n0 + k;
    for (int d = 0; d < s.dim(); ++d) ps.data(f.x, d)[i] = static_cast<Real>(points[k][d]);
    ps.data(f.m)[i] = static_cast<Real>(mass);
    ps.data(f.h)[i] = static_cast<Real>(h);
    ps.itype[i] = 1;
    ps.id[i] = static_cast<std::int64_t>(i);
  }
}

void add_dust_lattice(Solver& s, const std::vector<double>& lo, const std::vector<double>& hi, double dx,
                      double mass, double h) {
  std::vector<double> l = lo, u = hi;
  for (int d = 0; d < s.dim(); ++d) {
    l[d] += 0.5 * dx;
    u[d] += 0.5 * dx;
  }
  ParticleSet& ps = s.particles();
  const std::size_t first = ps.size();
  add_particles(s, cubic_lattice(s.dim(), l, u, dx), mass, h);
  const std::vector<double> blo = s.box_lo(), bhi = s.box_hi();
  for (std::size_t i = first; i < ps.size(); ++i) {
    ps.itype[i] = 7;
    for (int d = 0; d < s.dim(); ++d) {
      Real& x = ps.data(s.fields().x, d)[i];
      if (x >= bhi[d]) x -= static_cast<Real>(bhi[d] - blo[d]);
    }
  }
}

std::string source_dir() { return MOTE_SOURCE_DIR; }

void plot_profile(const std::string& csv, const std::string& png, const std::string& title,
                  const std::string& xcol) {
  const std::string script = source_dir() + "/scripts/plot_profile.py";
  if (!std::filesystem::exists("/usr/bin/python3") || !std::filesystem::exists(script)) {
    std::cout << "note: /usr/bin/python3 or " << script << " missing; no PNG written\n";
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + csv + "' '" + png + "' --title '" + title + "' --xcol '" + xcol + "'";
  if (std::system(cmd.c_str()) != 0) std::cout << "note: plotting failed (" << cmd << ")\n";
  else std::cout << "wrote " << png << "\n";
}

namespace {

// The first of STEM_superseded_1EXT, STEM_superseded_2EXT, ... that does not exist.
std::string first_free_superseded(const std::string& stem, const std::string& ext) {
  std::error_code ec;
  for (int k = 1;; ++k) {
    std::string name = stem + "_superseded_" + std::to_string(k) + ext;
    if (!std::filesystem::exists(name, ec)) return name;
  }
}

// Phantom-style .ev log: a header of numbered labelled columns, then one line per step.
//
// A restart at time t_r keeps one log whose times increase: the existing log's rows up to t_r stay,
// and what the restart replaces (rows after t_r, a last row cut short, or the whole file if its
// columns are not this run's) moves unchanged to PREFIX_superseded_K.ev (the first K not taken), so
// nothing written is lost. The new log is written whole and renamed into place before it grows. If
// it has no row at t_r (a new folder), the restart's state is its first row.
class EvLog {
 public:
  EvLog(const std::string& path, bool dust, bool mhd) : path_(path), dust_(dust), mhd_(mhd) {
    std::vector<const char*> cols = {"time", "ekin", "etherm", "epot", "etot", "totmom", "angmom",
                                     "rhomax", "rhomean", "dt", "alphamax", "mass"};
    if (dust_) cols.insert(cols.end(), {"dustmass", "epsmin", "epsmax", "ekin_gas", "ekin_dust"});
    if (mhd_) cols.insert(cols.end(), {"emag", "epsi", "hdivB/B", "hdivB/Bmax"});
    ncols_ = cols.size();
    std::ostringstream h;
    h << "#";
    int k = 1;
    for (const char* c : cols)
      h << " [" << std::setw(2) << std::setfill('0') << k++ << std::setfill(' ') << " " << std::setw(11) << c << "]";
    header_ = h.str();
  }

  // A new run: a fresh log (an older one in the folder is replaced).
  void start() { open_with(header_ + "\n"); }

  // A restart from `snapshot` at time t_r (see above); returns whether the log has a row at t_r.
  bool restart(double t_r, const std::string& snapshot) {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) {
      open_with(header_ + "\n");
      return false;
    }
    std::ifstream is(path_);
    if (!is) throw io::IoError("cannot read the log '" + path_ + "' to continue it");
    std::string line, kept = header_ + "\n", dropped;
    bool same_columns = std::getline(is, line) && line == header_;
    if (!same_columns && !line.empty()) dropped = line + "\n";
    const double tol = 1e-9 * std::fabs(t_r);  // rows carry 11 significant digits
    double last_kept = -std::numeric_limits<double>::infinity();
    while (std::getline(is, line)) {
      // a whole row: ncols_ numbers (strtod reads the nan and inf a diagnostic may hold)
      std::istringstream row(line);
      std::size_t count = 0;
      bool numbers = true;
      double t = std::numeric_limits<double>::quiet_NaN();
      for (std::string word; row >> word; ++count) {
        char* end = nullptr;
        const double x = std::strtod(word.c_str(), &end);
        numbers = numbers && *end == '\0';
        if (count == 0) t = x;
      }
      if (same_columns && dropped.empty() && numbers && count == ncols_ && t <= t_r + tol) {
        kept += line + "\n";
        last_kept = t;
      } else {
        dropped += line + "\n";
      }
    }
    if (!dropped.empty()) {
      const std::string moved = first_free_superseded(path_.substr(0, path_.size() - 3), ".ev");
      std::ostringstream os;
      os << "# superseded by the restart from " << snapshot << " at t = " << number_text(t_r)
         << (same_columns ? " (the rows after it)" : " (the log's columns are not this run's: all of it)") << "\n";
      if (same_columns) os << header_ << "\n";
      write_text(moved, os.str() + dropped);
      std::cout << "restart: " << path_ << " keeps its rows up to t = " << t_r << "; the rest is in " << moved << "\n";
    }
    open_with(kept);
    return last_kept >= t_r - tol;
  }

  void write(const Diagnostics& d) {
    const double v[] = {d.time, d.ekin, d.etherm, d.epot, d.etot, d.totmom, d.angmom, d.rhomax, d.rhomean, d.dt, d.alphamax, d.mass};
    for (double x : v) os_ << " " << std::setw(17) << x;
    if (dust_)
      for (double x : {d.dust_mass, d.eps_min, d.eps_max, d.ekin_gas, d.ekin_dust}) os_ << " " << std::setw(17) << x;
    if (mhd_)
      for (double x : {d.emag, d.epsi, d.divb_mean, d.divb_max}) os_ << " " << std::setw(17) << x;
    os_ << "\n";
  }
  void flush() { os_.flush(); }

 private:
  // The log becomes `text` (written whole, then renamed into place) and is open to append rows.
  void open_with(const std::string& text) {
    write_text(path_, text);
    os_.open(path_, std::ios::app);
    if (!os_) throw io::IoError("cannot write the log '" + path_ + "'");
    os_ << std::scientific << std::setprecision(10);
  }

  std::string path_, header_;
  bool dust_, mhd_;
  std::size_t ncols_ = 0;
  std::ofstream os_;
};

// Warns once when the terminal-velocity approximation leaves its validity (PHYSICS.md section 4).
void warn_dust_validity(const Solver& s, bool& warned_ts, bool& warned_diff) {
  const DustValidity& v = s.dust_validity();
  if (!warned_ts && v.steps_ts_above_dt > 0) {
    warned_ts = true;
    std::cout << "warning: terminal-velocity approximation outside its validity at t = " << s.time() << ": "
              << v.particles_ts_above_dt << " particles have a stopping time above the time step (max t_s/dt = "
              << v.max_ts_over_dt << "); use a two-fluid or full one-fluid method for these grains\n";
  }
  if (!warned_diff && v.steps_diffusion_limited > 0) {
    warned_diff = true;
    std::cout << "warning: the dust diffusion limit sets the time step at t = " << s.time()
              << " (t_s too large for the terminal-velocity approximation to be efficient)\n";
  }
}

// OUT/scene_used.toml: the settings this run used, written whole and renamed into place. A restart
// into a folder whose record holds other settings (a later run.tmax, say) keeps that record, the
// scene of the snapshots before the restart, as scene_used_superseded_K.toml.
void write_scene_record(const std::string& dir, const std::string& app, const config::Scene& scene,
                        const std::string& scene_toml, const std::string& restart_from, double t_r) {
  const std::string path = dir + "/scene_used.toml", tag = "# scene of ";  // the record's first line begins with tag
  std::ostringstream head;
  head << tag << app << " (" << scene.source() << " + command line)";
  if (!restart_from.empty()) head << ", restarted from " << restart_from << " at t = " << number_text(t_r);
  head << "\n";
  std::error_code ec;
  if (!restart_from.empty() && std::filesystem::exists(path, ec)) {
    std::ifstream is(path, std::ios::binary);
    if (!is) throw io::IoError("cannot read '" + path + "' to keep it");
    std::ostringstream old;
    old << is.rdbuf();
    const std::string text = old.str();
    const std::size_t line1 = text.rfind(tag, 0) == 0 ? text.find('\n') : std::string::npos;
    const std::size_t body = line1 == std::string::npos ? 0 : line1 + 1;
    if (text.compare(body, std::string::npos, scene_toml) != 0) {
      const std::string moved = first_free_superseded(dir + "/scene_used", ".toml");
      write_text(moved, text);
      std::cout << "restart: " << path << " records this run's settings; the earlier run's are in " << moved << "\n";
    }
  }
  write_text(path, head.str() + scene_toml);
}

std::string snapshot_name(const std::string& dir, const std::string& prefix, int k, const char* ext) {
  std::ostringstream os;
  os << dir << "/" << prefix << "_" << std::setw(5) << std::setfill('0') << k << ext;
  return os.str();
}

}  // namespace

config::Schema make_schema(const AppSpec& spec) {
  config::Schema schema;
  add_common_keys(schema, spec.defaults);
  if (spec.add_keys) spec.add_keys(schema);
  return schema;
}

InMemoryRun run_in_memory(const AppSpec& spec, const std::vector<std::string>& overrides,
                          const ExecutionSpace& ex) {
  InMemoryRun r;
  const config::Schema schema = make_schema(spec);
  r.scene = resolve_dust_method(spec, config::Scene::load(schema, "", overrides), ex, false);
  r.solver = make_solver(spec.configure(r.scene), ex);
  spec.setup(*r.solver, r.scene);
  r.solver->initialise();
  const double tmax = r.scene.get_real("run.tmax");
  const long long nmax = r.scene.get_int("run.nmax");
  const double eps = 1e-12 * std::max(1.0, tmax);
  const auto t0 = std::chrono::steady_clock::now();
  while (r.solver->time() < tmax - eps && (nmax < 0 || r.solver->nsteps() < nmax)) {
    r.solver->step(tmax - r.solver->time());
    r.solver->check_finite();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  bool ok = false;
  {
    std::ofstream os(tmp, std::ios::binary);
    os << text;
    os.close();
    ok = !os.fail();
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    throw io::IoError("cannot write '" + path + "'" + (ok ? " (renaming " + tmp + " failed)" : ""));
  }
}

void make_output_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw io::IoError("--out '" + dir + "': cannot make the output folder (" +
                      (ec ? ec.message() : std::string("a file of that name exists")) + ")");
}

void write_csv(const std::string& path, const std::vector<std::string>& comments,
               const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows) {
  std::ostringstream os;
  for (const auto& c : comments) os << "# " << c << "\n";
  for (std::size_t k = 0; k < columns.size(); ++k) os << (k ? "," : "") << columns[k];
  os << "\n" << std::setprecision(12);
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) os << (k ? "," : "") << r[k];
    os << "\n";
  }
  write_text(path, os.str());
}

std::string number_text(double x) {
  std::ostringstream os;
  os << std::setprecision(12) << x;
  return os.str();
}

void print_exit_statuses(std::ostream& os) {
  os << "exit status:\n"
     << "  " << kExitOk << "  done\n"
     << "  " << kExitError << "  unforeseen error\n"
     << "  " << kExitBadInput << "  bad input (scene file, key, value, command line, restart file, I/O)\n"
     << "  " << kExitNonFinite << "  stopped: a field went non-finite (earlier snapshots are kept)\n"
     << "  " << kExitRefused << "  refused: the dust method cannot run this scene (the message names the one to use)\n";
}

int run_app(const AppSpec& spec, int argc, const char* const* argv) {
  const config::Schema schema = make_schema(spec);
  config::CommandLine cl;
  config::Scene scene;
  try {
    cl = config::parse_command_line(argc, argv);
    if (cl.help) {
      std::cout << spec.name << ": " << spec.description << "\n\n";
      config::print_usage(std::cout, spec.name, schema);
      std::cout << "\n";
      print_exit_statuses(std::cout);
      return kExitOk;
    }
    scene = config::Scene::load(schema, cl.scene_path, cl.overrides);
  } catch (const config::ConfigError& e) {
    std::cerr << spec.name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  }

  try {
    const Backend backend = parse_backend(cl.backend);
    ExecutionSpace ex = ExecutionSpace::create(backend, cl.threads);
    io::Snapshot restart_snap;
    if (!cl.restart_from.empty()) {
      restart_snap = io::read_hdf5(cl.restart_from);
      if (scene.get_string("dust.method") == "auto") {
        // a restart continues the snapshot's choice: auto judges the state at t = 0 over the planned
        // run, and a later run.tmax could pick another representation than the particles hold
        const SnapshotDust d = snapshot_dust(restart_snap);
        std::vector<std::string> ov = {"dust.method=" + d.method};
        if (d.method == "tva" && !d.variable.empty()) ov.push_back("dust.variable=" + d.variable);
        if (!d.drag_integration.empty()) ov.push_back("dust.drag_integration=" + d.drag_integration);
        scene = scene.with(ov, "dust.method = auto (" + scene.where("dust.method") + ") continuing " + cl.restart_from);
        std::cout << spec.name << ": dust.method = auto -> " << d.method << ", the method " << cl.restart_from
                  << " was written with (a restart continues it)\n";
      }
    }
    scene = resolve_dust_method(spec, scene, ex);  // dust.method = auto: choose and say why
    SolverConfig cfg = spec.configure(scene);
    std::unique_ptr<Solver> solver = make_solver(cfg, ex);
    std::ostringstream scene_toml;
    scene.write_toml(scene_toml);

    const std::string prefix = scene.get_string("run.prefix");
    const std::string format = scene.get_string("run.format");
    const double tmax = scene.get_real("run.tmax"), dtout = scene.get_real("run.dtout");
    const long long nmax = scene.get_int("run.nmax");
    const double progress_every = scene.get_real("run.progress");

    // Everything that can fail on bad input (restart file, set-up, first derivatives) happens
    // before the first file is written, so a refused run leaves the output folder as it was.
    int isnap = 0;
    if (!cl.restart_from.empty()) {
      restore_snapshot(*solver, restart_snap, cl.restart_from);
      restart_snap = io::Snapshot();  // the particles are in the solver now
      isnap = static_cast<int>(std::floor(solver->time() / dtout + 0.5)) + 1;
      std::cout << spec.name << ": restarted from " << cl.restart_from << " at t = " << solver->time() << "\n";
    } else {
      spec.setup(*solver, scene);
      solver->initialise();
    }
    solver->check_finite();

    make_output_folder(cl.out_dir);
    write_scene_record(cl.out_dir, spec.name, scene, scene_toml.str(), cl.restart_from, solver->time());
    const std::size_t n = std::as_const(*solver).particles().size();
    std::cout << spec.name << ": " << n << " particles, " << solver->dim() << "D, kernel "
              << kernel_name(solver->params().kernel) << ", eos " << eos_name(solver->params().eos)
              << ", backend " << ex.describe() << ", output to " << cl.out_dir << "\n";

    double last_snap_time = -1;
    auto write_snap = [&](int k) {
      last_snap_time = solver->time();
      io::Snapshot snap = make_snapshot(*solver, scene_toml.str());
      if (format == "hdf5" || format == "both") io::write_hdf5(snapshot_name(cl.out_dir, prefix, k, ".h5"), snap);
      if (format == "phantom" || format == "both") io::write_phantom_native(snapshot_name(cl.out_dir, prefix, k, ""), snap);
      solver->force_rebuild();
    };
    EvLog ev(cl.out_dir + "/" + prefix + ".ev", solver->dust().method != DustMethod::None, solver->mhd().enabled);
    if (cl.restart_from.empty()) {
      ev.start();
      write_snap(isnap++);
      ev.write(solver->diagnostics());
    } else if (!ev.restart(solver->time(), cl.restart_from)) {
      ev.write(solver->diagnostics());
    }

    bool warned_ts = false, warned_diff = false;
    warn_dust_validity(*solver, warned_ts, warned_diff);
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto last_progress = t0;
    const double tstart = solver->time();
    const long long step0 = solver->nsteps();
    double tnext = isnap * dtout;
    const double eps = 1e-12 * std::max(1.0, tmax);
    while (solver->time() < tmax - eps && (nmax < 0 || solver->nsteps() - step0 < nmax)) {
      const double tstop = std::min(tnext, tmax);
      solver->step(tstop - solver->time());
      solver->check_finite();
      warn_dust_validity(*solver, warned_ts, warned_diff);
      ev.write(solver->diagnostics());
      if (solver->time() >= tstop - eps) {
        if (solver->time() >= tnext - eps) {
          write_snap(isnap++);
          tnext = isnap * dtout;
        }
      }
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() > progress_every) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double frac = (solver->time() - tstart) / std::max(tmax - tstart, 1e-300);
        std::ostringstream line;
        line << "step " << solver->nsteps() << "  t = " << std::setprecision(6) << solver->time()
             << "  dt = " << solver->dt() << "  " << std::setprecision(3) << 100 * frac << " %  ETA "
             << (frac > 0 ? el * (1 - frac) / frac : 0.0) << " s\n";
        std::cout << line.str() << std::flush;
      }
    }
    ev.flush();
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    const long long nst = solver->nsteps() - step0;
    std::cout << spec.name << ": " << nst << " steps to t = " << solver->time() << " in " << wall
              << " s (" << (wall > 0 ? double(n) * nst / wall : 0.0) << " particle updates/s)\n";
    if (std::fabs(solver->time() - last_snap_time) > eps) write_snap(isnap++);  // final state
    ex.profiler()->print(std::cout);
    return spec.analyse ? spec.analyse(*solver, scene, cl.out_dir) : 0;
  } catch (const NonFiniteError& e) {
    std::cerr << spec.name << ": stopped: " << e.what() << "; snapshots written before this point are kept in "
              << cl.out_dir << "\n";
    return kExitNonFinite;
  } catch (const io::IoError& e) {
    std::cerr << spec.name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const config::ConfigError& e) {
    std::cerr << spec.name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const DustValidityError& e) {
    std::cerr << spec.name << ": refused before the first step: " << e.what() << "\n";
    return kExitRefused;
  } catch (const std::exception& e) {
    std::cerr << spec.name << ": error: " << e.what() << "\n";
    return kExitError;
  }
}

}  // namespace mote::app
