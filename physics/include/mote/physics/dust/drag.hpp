// Drag laws: the stopping time t_s of a gas-dust mixture (PHYSICS.md section 5; Laibe & Price
// 2012b): constant K, constant t_s, Epstein with the Kwok correction, Stokes with its Reynolds
// branches, and a power law (a test law). With the mixture density rho = rho_g + rho_d and the dust fraction eps = rho_d/rho,
// t_s = rho_g rho_d / (K (rho_g + rho_d)) = eps (1 - eps) rho / K. Pure functions.
#pragma once
#include <cmath>

#include "mote/core/types.hpp"
#include "mote/physics/dust/params.hpp"

namespace mote::dust {

// Epstein: the drag force on one grain is -(4 pi/3) rho_g s^2 v_th dv with v_th = sqrt(8/pi) c_s,
// so K = rho_g rho_d v_th/(rho_grain s) and t_s = rho_grain s / (rho v_th).
// Templated on T so the CPU SIMD drag loop evaluates the same formulas across neighbours.
template <class T>
MOTE_INLINE T epstein_stopping_time(Real grain_density, Real grain_size, const T& rho, const T& cs) {
  const T vth = std::sqrt(Real(8) / Real(3.14159265358979323846)) * cs;
  return grain_density * grain_size / (rho * vth);
}
// With the Kwok (1975) correction for supersonic grains K grows as sqrt(1 + 9 pi dv^2 / (128 c_s^2)),
// so v_th becomes sqrt(v_th^2 + 9 dv^2 / 16): written so, t_s stays finite in a cold gas (c_s = 0,
// where the factor and 1 / v_th are both infinite and their ratio was NaN) and tends to
// 4 rho_grain s / (3 rho |dv|) there.
template <class T>
MOTE_INLINE T epstein_kwok_stopping_time(Real grain_density, Real grain_size, const T& rho, const T& cs, const T& dv2) {
  using std::sqrt;  // and the SIMD overload by argument-dependent lookup
  return grain_density * grain_size /
         (rho * sqrt(Real(8) / Real(3.14159265358979323846) * cs * cs + Real(9) / Real(16) * dv2));
}

// Stopping time of the mixture at total density rho, dust fraction eps, gas sound speed cs and
// relative speed dv = |v_d - v_g| (used by the velocity-dependent laws; 0 gives their linear limit).
MOTE_INLINE Real stopping_time(const DustParams& p, Real rho, Real eps, Real cs, Real dv = 0) {
  constexpr Real pi = Real(3.14159265358979323846);
  switch (p.drag) {
    case DragLaw::ConstantK: return eps * (1 - eps) * rho / p.K;
    case DragLaw::PowerLaw: return eps * (1 - eps) * rho / (p.K * std::pow(dv, p.power));
    case DragLaw::Epstein: {
      return p.kwok ? epstein_kwok_stopping_time(p.grain_density, p.grain_size, rho, cs, dv * dv)
                    : epstein_stopping_time(p.grain_density, p.grain_size, rho, cs);
    }
    case DragLaw::Stokes: {
      // F = -1/2 C_D pi s^2 rho_g |dv| dv with C_D = 24/Re, 24 Re^-0.6, 24 * 800^-0.6 (continuous),
      // Re = 2 s |dv| / nu, nu = lambda v_th / 2; t_s = 8 rho_grain s / (3 C_D rho |dv|), which is
      // (2/9) rho_grain s^2 / (nu rho) in the linear regime (PHYSICS.md section 5)
      const Real vth = std::sqrt(Real(8) / pi) * cs;
      const Real nu = Real(0.5) * p.mean_free_path * vth;
      const Real s = p.grain_size;
      const Real re = 2 * s * dv / nu;
      if (re < 1) return Real(2) / 9 * p.grain_density * s * s / (nu * rho);
      const Real cd = re < 800 ? 24 * std::pow(re, Real(-0.6)) : 24 * std::pow(Real(800), Real(-0.6));
      return 8 * p.grain_density * s / (3 * cd * rho * dv);
    }
    case DragLaw::ConstantTs:
    default: return p.ts;
  }
}

}  // namespace mote::dust
