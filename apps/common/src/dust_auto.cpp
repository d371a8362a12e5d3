#include "mote/app/dust_auto.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <tuple>

namespace mote::app {

std::vector<std::string> DustChoice::overrides() const {
  std::vector<std::string> ov{"dust.method=" + method};
  if (method == "two_fluid") ov.push_back("dust.drag_integration=" + drag_integration);
  return ov;
}

std::string DustChoice::report() const {
  std::ostringstream os;
  os.precision(3);
  os << "dust.method = auto -> " << method;
  if (method == "two_fluid") os << " (" << drag_integration << " drag)";
  os << ": " << reason << "\n";
  os << "  t_s in [" << ts_min << ", " << ts_max << "], Courant step " << dt_courant << ", max St = t_s/t_dyn "
     << stokes_max << " (t_dyn >= " << t_dyn_min << "), max h/(c_s t_s) " << h_over_cs_ts_max
     << ", min diffusion step " << dt_diffusion_min << ", max sqrt(eps t_s c_s^2 t_run)/h " << diffusion_over_h_max
     << ", eps in [" << eps_min << ", " << eps_max << "]";
  if (std::isfinite(separation_over_h_max))
    os << ", max dust-gas separation within min(t_s, t_run) " << separation_over_h_max << " h";
  return os.str();
}

namespace {

// The spec's configure() accepts the method (some problems support only some methods).
bool accepts(const AppSpec& spec, const config::Scene& scene, const std::string& method) {
  try {
    spec.configure(scene.with({"dust.method=" + method}));
    return true;
  } catch (const config::ConfigError&) {
    return false;
  }
}

}  // namespace

DustChoice decide_dust_method(DustChoice c, double c_drag, const std::function<bool(const std::string&)>& accepted,
                              const std::string& context) {
  std::ostringstream why;
  why.precision(3);
  // the valid candidates, cheapest first
  std::vector<std::pair<std::string, std::string>> valid;  // (method, reason)
  if (c.stokes_max <= 1) {
    // Relative cost per particle step (mote-bench, 3D, M6: hydro 4.2e5, tva 3.66e5, full one fluid
    // 1.93e5 updates/s) over the step each method would take.
    const double dt_tva = std::min(c.dt_courant, c.dt_diffusion_min);
    std::vector<std::tuple<double, std::string, std::string>> one;  // (cost, method, reason)
    if (c.diffusion_over_h_max < 0.1) {
      why << "the dust diffuses less than 0.1 h over the run (" << c.diffusion_over_h_max << " h), so Delta v = 0 holds";
      one.emplace_back(1.0 / c.dt_courant, "heavy", why.str());
      why.str("");
    }
    if (c.ts_max < dt_tva) {
      why << "t_s < time step everywhere (" << c.ts_max << " < " << dt_tva << ")";
      if (c.dt_diffusion_min < c.dt_courant)
        why << "; the diffusion step sets dt (" << c.dt_diffusion_min << " < Courant " << c.dt_courant
            << ") yet tva stays cheaper than the full one fluid";
      one.emplace_back(1.15 / dt_tva, "tva", why.str());
      why.str("");
    }
    why << "St <= 1 everywhere (" << c.stokes_max << ") but ";
    if (c.ts_max >= dt_tva && c.ts_max >= c.dt_courant)
      why << "t_s reaches the Courant step (" << c.ts_max << " >= " << c.dt_courant << ")";
    else if (c.dt_diffusion_min < c.dt_courant)
      why << "the diffusion step would set dt (" << c.dt_diffusion_min << " < " << c.dt_courant << ")";
    else
      why << "this problem does not offer the cheaper methods";
    one.emplace_back(2.2 / c.dt_courant, "one_fluid", why.str());
    why.str("");
    std::stable_sort(one.begin(), one.end(),
                     [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
    for (const auto& [cost, method, reason] : one) valid.push_back({method, reason});
  } else if (c.separation_over_h_max < 0.5) {
    why << "St = t_s/t_dyn reaches " << c.stokes_max << " > 1, but dust and gas separate by at most "
        << c.separation_over_h_max << " h within min(t_s, t_run): the full one fluid holds and needs one set "
        << "of particles";
    valid.push_back({"one_fluid", why.str()});
    why.str("");
  }
  why << "St = t_s/t_dyn reaches " << c.stokes_max
      << (c.stokes_max > 1 ? " > 1: the dust decouples and needs its own particles"
                           : ": two-fluid as the fallback");
  if (c.h_over_cs_ts_max > 1)
    why << " (warning: h > c_s t_s on some particles, max " << c.h_over_cs_ts_max << ": over-damped there)";
  valid.push_back({"two_fluid", why.str()});

  for (const auto& [method, reason] : valid) {
    if (accepted && !accepted(method)) continue;
    c.method = method;
    c.reason = reason;
    if (method == "two_fluid") {
      c.drag_integration = c_drag * c.ts_min < c.dt_courant ? "implicit" : "explicit";
      if (c.drag_integration == "implicit") c.reason += "; implicit drag as c_drag min t_s < Courant step";
    }
    return c;
  }
  std::string list;
  for (const auto& [method, reason] : valid) list += (list.empty() ? "" : "; ") + method + " (" + reason + ")";
  throw config::ConfigError(context + " offers none of the methods valid for this scene: " + list);
}


DustChoice choose_dust_method(const AppSpec& spec, const config::Scene& scene, const ExecutionSpace& ex) {
  // Probe: the full one fluid carries eps, t_s and h on every particle of the mixture; a problem
  // that accepts only the terminal-velocity form is probed with that.
  std::string probe_method = accepts(spec, scene, "one_fluid") ? "one_fluid" : "tva";
  const config::Scene probe_scene = scene.with({"dust.method=" + probe_method});
  const SolverConfig cfg = spec.configure(probe_scene);
  auto probe = make_solver(cfg, ex);
  // the full one fluid refuses supersonically converging flows with t_s above the time step and
  // dust streams that would cross within the run; the
  // probe's fields are complete by then, and the one fluid drops out of the candidates (a set-up
  // may itself initialise, to balance its velocities against the SPH forces)
  std::string one_fluid_refusal;
  try {
    spec.setup(*probe, probe_scene);
    probe->initialise();
  } catch (const DustValidityError& e) {
    one_fluid_refusal = e.what();
  }

  ParticleSet& ps = probe->particles();
  const HydroFields& f = probe->fields();
  const std::size_t n = ps.size();
  const int dim = probe->dim();
  const Real* ts = ps.data(f.tstop);
  const Real* h = ps.data(f.h);
  const Real* cs = ps.data(f.cs);
  const Real* eps = ps.data(f.eps);
  const Real* x[3] = {nullptr, nullptr, nullptr};
  for (int d = 0; d < dim; ++d) x[d] = ps.data(f.x, d);
  const ExternalForces& ext = probe->external();
  const DustParams& dp = probe->dust();
  const double t_run = scene.get_real("run.tmax");
  const auto lo = probe->box_lo(), hi = probe->box_hi();
  double L = 0;
  for (int d = 0; d < dim; ++d) L = std::max(L, hi[d] - lo[d]);

  DustChoice c;
  c.dt_courant = probe->dt();
  c.ts_min = std::numeric_limits<double>::max();
  c.t_dyn_min = std::numeric_limits<double>::max();
  c.dt_diffusion_min = std::numeric_limits<double>::max();
  c.eps_min = 1;
  if (f.deltav.valid() && f.ddeltav.valid()) c.separation_over_h_max = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const double t = ts[a], e = eps[a], ha = h[a], ca = cs[a];
    // dynamical time: the orbit under gravity, else the sound crossing of the box
    double tdyn = std::numeric_limits<double>::max();
    if (std::isfinite(L) && L > 0) tdyn = L / ca;
    if (ext.vertical_omega > 0) tdyn = std::min(tdyn, 1.0 / ext.vertical_omega);
    if (ext.point_mass) {
      double r2 = double(ext.softening) * ext.softening;
      for (int d = 0; d < dim; ++d) r2 += (x[d][a] - ext.centre[d]) * (x[d][a] - ext.centre[d]);
      tdyn = std::min(tdyn, std::sqrt(r2 * std::sqrt(r2) / ext.gm));
    }
    c.ts_min = std::min(c.ts_min, t);
    c.ts_max = std::max(c.ts_max, t);
    c.t_dyn_min = std::min(c.t_dyn_min, tdyn);
    c.stokes_max = std::max(c.stokes_max, t / tdyn);
    c.h_over_cs_ts_max = std::max(c.h_over_cs_ts_max, ha / (ca * t));
    const double D = std::max(e, 1e-300) * t * ca * ca;  // dust diffusion coefficient eps t_s c_s^2
    c.dt_diffusion_min = std::min(c.dt_diffusion_min, double(dp.c_diff) * ha * ha / D);
    c.diffusion_over_h_max = std::max(c.diffusion_over_h_max, std::sqrt(D * t_run) / ha);
    // how far dust and gas drift apart within min(t_s, t_run): from the initial Delta v and its
    // non-stiff rate (the pressure-driven relative acceleration) of the full one-fluid probe
    if (f.deltav.valid() && f.ddeltav.valid()) {
      double dv2 = 0, ddv2 = 0;
      for (int d = 0; d < dim; ++d) {
        dv2 += double(ps.data(f.deltav, d)[a]) * ps.data(f.deltav, d)[a];
        ddv2 += double(ps.data(f.ddeltav, d)[a]) * ps.data(f.ddeltav, d)[a];
      }
      const double tau = std::min(t, t_run);
      c.separation_over_h_max = std::max(c.separation_over_h_max, (std::sqrt(dv2) + std::sqrt(ddv2) * tau) * tau / ha);
    }
    c.eps_min = std::min(c.eps_min, e);
    c.eps_max = std::max(c.eps_max, e);
  }

  DustChoice chosen = decide_dust_method(
      c, dp.c_drag,
      [&](const std::string& m) { return !(m == "one_fluid" && !one_fluid_refusal.empty()) && accepts(spec, scene, m); },
      scene.where("dust.method") + ": key 'dust.method' = auto: " + spec.name);
  if (!one_fluid_refusal.empty() && chosen.method == "two_fluid") {
    // the refusal's condition: its message up to the first bracket, after the method's name
    std::string why = one_fluid_refusal;
    const std::string prefix = "dust.method = one_fluid: ";
    if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
    chosen.reason += "; one_fluid refused: " + why.substr(0, why.find(" ("));
  }
  return chosen;
}

config::Scene resolve_dust_method(const AppSpec& spec, const config::Scene& scene, const ExecutionSpace& ex,
                                  bool print) {
  if (scene.get_string("dust.method") != "auto") return scene;
  const DustChoice c = choose_dust_method(spec, scene, ex);
  if (print) std::cout << spec.name << ": " << c.report() << "\n";
  return scene.with(c.overrides(), "dust.method = auto (" + scene.where("dust.method") + ")");
}

}  // namespace mote::app
