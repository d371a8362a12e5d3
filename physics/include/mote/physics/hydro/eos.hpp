// Equations of state: adiabatic P = (gamma-1) rho_g u, isothermal P = cs^2 rho_g, and locally
// isothermal P = cs(R)^2 rho_g with cs = cs0 (R/r0)^-q on the cylindrical radius (discs). The gas
// density is rho_g = (1 - eps) rho for a one-fluid dusty mixture, rho otherwise; cs is the gas's.
#pragma once
#include <cmath>
#include <cstdint>

#include "mote/core/types.hpp"
#include "mote/physics/hydro/params.hpp"

namespace mote {

struct EosFunctor {
  Eos eos;
  Real gamma, cs0, q, r0;
  int dim;
  const Real* rho;
  const Real* u;       // null unless adiabatic
  const Real* x0;      // positions (locally isothermal)
  const Real* x1;
  Real* P;
  Real* cs;
  const Real* eps = nullptr;  // dust fraction (one-fluid dust), null: pure gas
  const std::int8_t* type = nullptr;  // two-fluid: dust particles (type 7) are pressureless

  MOTE_INLINE void operator()(std::size_t a) const {
    Real c;
    if (type && type[a] != 1) {
      P[a] = 0;
      cs[a] = 0;
      return;
    }
    const Real rhog = eps ? (1 - eps[a]) * rho[a] : rho[a];
    if (eos == Eos::Adiabatic) {
      P[a] = (gamma - 1) * rhog * u[a];
      cs[a] = std::sqrt(gamma * (gamma - 1) * u[a]);
      return;
    }
    if (eos == Eos::Isothermal) {
      c = cs0;
    } else {
      Real R2 = x0[a] * x0[a];
      if (dim > 1) R2 += x1[a] * x1[a];
      c = cs0 * std::pow(R2 / (r0 * r0), -q / 2);
    }
    cs[a] = c;
    P[a] = c * c * rhog;
  }
};

}  // namespace mote
