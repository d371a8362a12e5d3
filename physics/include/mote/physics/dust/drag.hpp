// Drag laws: the stopping time t_s of a gas-dust mixture (PHYSICS.md section 5; Laibe & Price
// 2012b). With the mixture density rho = rho_g + rho_d and the dust fraction eps = rho_d/rho,
// t_s = rho_g rho_d / (K (rho_g + rho_d)) = eps (1 - eps) rho / K. Pure functions.
#pragma once
#include <cmath>

#include "mote/core/types.hpp"
#include "mote/physics/dust/params.hpp"

namespace mote::dust {

// Epstein: the drag force on one grain is -(4 pi/3) rho_g s^2 v_th dv with v_th = sqrt(8/pi) c_s,
// so K = rho_g rho_d v_th/(rho_grain s) and t_s = rho_grain s / (rho v_th).
MOTE_INLINE Real epstein_stopping_time(Real grain_density, Real grain_size, Real rho, Real cs) {
  const Real vth = std::sqrt(Real(8) / Real(3.14159265358979323846)) * cs;
  return grain_density * grain_size / (rho * vth);
}

// Stopping time of the mixture at total density rho, dust fraction eps and gas sound speed cs.
MOTE_INLINE Real stopping_time(const DustParams& p, Real rho, Real eps, Real cs) {
  switch (p.drag) {
    case DragLaw::ConstantK: return eps * (1 - eps) * rho / p.K;
    case DragLaw::Epstein: return epstein_stopping_time(p.grain_density, p.grain_size, rho, cs);
    case DragLaw::ConstantTs:
    default: return p.ts;
  }
}

}  // namespace mote::dust
