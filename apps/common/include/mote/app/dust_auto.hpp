// dust.method = "auto": the cheapest dust method valid for a scene, chosen from the scene's own
// stopping times before the run starts (PHYSICS.md sections 2-4). A probe solver with the full one
// fluid is set up and initialised (one density pass), which gives t_s, h, c_s and eps on every
// particle and the Courant step; from those:
//   - St = t_s / t_dyn > 1 somewhere (t_dyn: 1/Omega under a point mass or disc gravity, else the
//     sound-crossing time of the box): the dust decouples. Unless dust and gas stay within 0.5 h of
//     each other over min(t_s, t_run) (estimated from the probe's Delta v and its rate; a linear
//     wave, say), when the full one fluid still holds, the dust needs its own particles ->
//     two_fluid, with implicit drag when c_drag min t_s is below the Courant step (explicit drag
//     would then set the step);
//   - otherwise a one-fluid method, the cheapest of those that hold, costed as the relative
//     cost per particle step over the step the method would take (heavy 1, tva 1.15 and full one
//     fluid 2.2 per particle step, from mote-bench 3D M6 rates):
//     heavy  (Delta v = 0) when the dust would diffuse less than 0.1 h over the whole run,
//            sqrt(eps t_s c_s^2 t_run) < 0.1 h on every particle; step: Courant;
//     tva    when t_s is below its step everywhere, the smaller of the Courant step and the
//            dust-diffusion step c_diff h^2/(eps t_s c_s^2);
//     one_fluid (full, with Delta v) always; step: Courant.
//   Two-fluid is the fallback when the problem offers none of these.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "mote/app/app.hpp"

namespace mote::app {

struct DustChoice {
  std::string method;            // "heavy", "tva", "one_fluid" or "two_fluid"
  std::string drag_integration;  // two_fluid: "explicit" or "implicit"
  // the numbers that decided it (extremes over the particles)
  double ts_min = 0, ts_max = 0;
  double dt_courant = 0;
  double stokes_max = 0;          // max t_s / t_dyn
  double t_dyn_min = 0;
  double h_over_cs_ts_max = 0;    // max h / (c_s t_s): above 1 two-fluid over-damps (Laibe & Price 2012)
  double dt_diffusion_min = 0;    // min c_diff h^2 / (eps t_s c_s^2)
  double diffusion_over_h_max = 0;  // max sqrt(eps t_s c_s^2 t_run) / h
  double eps_min = 0, eps_max = 0;
  // max (|Delta v| + |dDelta v/dt| tau) tau / h with tau = min(t_s, t_run): how far dust and gas
  // drift apart (infinite when not measured)
  double separation_over_h_max = std::numeric_limits<double>::infinity();
  std::string reason;             // one line: why this method
  // The overrides that turn the scene into the chosen one.
  std::vector<std::string> overrides() const;
  // Start-up report: the choice and the numbers, one line each.
  std::string report() const;
};

// The rules above applied to the numbers in c (its method, reason and drag_integration are set);
// accepted (may be empty) says which methods the problem supports; context prefixes the error.
DustChoice decide_dust_method(DustChoice c, double c_drag, const std::function<bool(const std::string&)>& accepted,
                              const std::string& context = "dust.method = auto");

// Chooses the method for a scene whose dust.method is "auto" (throws config::ConfigError when the
// scene has no dust or its set-up accepts none of the candidates).
DustChoice choose_dust_method(const AppSpec& spec, const config::Scene& scene, const ExecutionSpace& ex);

// The scene itself when dust.method is not "auto"; else the scene with the chosen method, the
// report printed to stdout with the app's name.
config::Scene resolve_dust_method(const AppSpec& spec, const config::Scene& scene, const ExecutionSpace& ex,
                                  bool print = true);

}  // namespace mote::app
