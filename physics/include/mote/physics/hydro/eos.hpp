// Equations of state: adiabatic P = (gamma-1) rho u, isothermal P = cs^2 rho, and locally
// isothermal P = cs(R)^2 rho with cs = cs0 (R/r0)^-q on the cylindrical radius (discs).
#pragma once
#include <cmath>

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

  MOTE_INLINE void operator()(std::size_t a) const {
    Real c;
    if (eos == Eos::Adiabatic) {
      const Real p = (gamma - 1) * rho[a] * u[a];
      P[a] = p;
      cs[a] = std::sqrt(gamma * p / rho[a]);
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
    P[a] = c * c * rho[a];
  }
};

}  // namespace mote
