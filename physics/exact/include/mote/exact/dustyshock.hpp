// DUSTYSHOCK references (Laibe & Price 2012a,b; PHYSICS.md §7): the K -> infinity limit, where a
// mixture of uniform dust-to-gas ratio is one fluid of density rho_g + rho_d and pressure P (sound
// speed reduced by (1 + rho_d/rho_g)^(-1/2)), solved with riemann.hpp; and the K = 0 limit, where
// the gas is a plain Riemann problem and the dust keeps its initial density step and velocity.
#pragma once

#include <cmath>
#include <stdexcept>

#include "mote/exact/riemann.hpp"
#include "mote/exact/state.hpp"

namespace mote::exact {

struct DustyShockState {
  double rho_g, rho_d;
  double v_g, v_d;
  double P;  // gas pressure
};

struct DustyShockSolution {
  // Coupled: the mixture problem (rho = rho_g + rho_d; for the isothermal gas its cs is the
  // reduced c/sqrt(1 + d2g)); decoupled: the gas-only problem.
  RiemannSolution riemann{};
  bool coupled = true;
  double dust_to_gas = 0.0;                 // coupled only: rho_d/rho_g (both sides)
  double rho_d_left = 0.0, rho_d_right = 0.0;  // decoupled only: dust density step
  double v_d = 0.0;                          // decoupled only: uniform dust velocity

  DustyShockState sample(double x, double t) const {
    const State q = riemann.sample(x, t);
    if (coupled) {
      const double f = 1.0 / (1.0 + dust_to_gas);
      return {q.rho * f, q.rho * dust_to_gas * f, q.v, q.v, q.P};
    }
    const double xd = riemann.x0 + v_d * (t > 0.0 ? t : 0.0);  // the step moves with the dust
    return {q.rho, x < xd ? rho_d_left : rho_d_right, q.v, v_d, q.P};
  }
};

namespace detail {
inline double common_dust_to_gas(const State& gl, const State& gr, double rho_dl, double rho_dr) {
  if (!(gl.rho > 0.0) || !(gr.rho > 0.0) || !(rho_dl >= 0.0) || !(rho_dr >= 0.0))
    throw std::domain_error("mote::exact: dustyshock needs rho_g > 0 and rho_d >= 0");
  const double el = rho_dl / gl.rho, er = rho_dr / gr.rho;
  if (std::fabs(el - er) > 1e-12 * std::fmax(1.0, std::fmax(el, er)))
    throw std::domain_error("mote::exact: coupled dustyshock needs the same dust-to-gas ratio on both sides");
  return 0.5 * (el + er);
}
// K = 0: the gas problem as solved, the dust step and its velocity alongside.
inline DustyShockSolution decoupled(const RiemannSolution& gas, double rho_d_left, double rho_d_right, double v_d) {
  DustyShockSolution s;
  s.coupled = false;
  s.rho_d_left = rho_d_left;
  s.rho_d_right = rho_d_right;
  s.v_d = v_d;
  s.riemann = gas;
  return s;
}
}  // namespace detail

// K -> infinity, gamma-law gas: gas_left/right carry (rho_g, v, P); the dust moves with the gas.
inline DustyShockSolution solve_dustyshock_coupled_adiabatic(State gas_left, State gas_right, double rho_d_left,
                                                             double rho_d_right, double gamma, double x0 = 0.0) {
  DustyShockSolution s;
  s.dust_to_gas = detail::common_dust_to_gas(gas_left, gas_right, rho_d_left, rho_d_right);
  s.riemann = solve_riemann_adiabatic({gas_left.rho + rho_d_left, gas_left.v, gas_left.P},
                                      {gas_right.rho + rho_d_right, gas_right.v, gas_right.P}, gamma, x0);
  return s;
}

// K -> infinity, isothermal gas P = cs^2 rho_g, i.e. P = (cs^2/(1 + d2g)) rho for the mixture.
inline DustyShockSolution solve_dustyshock_coupled_isothermal(State gas_left, State gas_right, double rho_d_left,
                                                              double rho_d_right, double cs, double x0 = 0.0) {
  DustyShockSolution s;
  s.dust_to_gas = detail::common_dust_to_gas(gas_left, gas_right, rho_d_left, rho_d_right);
  s.riemann = solve_riemann_isothermal({gas_left.rho + rho_d_left, gas_left.v, 0.0},
                                       {gas_right.rho + rho_d_right, gas_right.v, 0.0},
                                       cs / std::sqrt(1.0 + s.dust_to_gas), x0);
  return s;
}

// K = 0: gas Riemann problem; dust with uniform velocity v_d (0 for the standard test) keeps
// its density step, which moves with it.
inline DustyShockSolution solve_dustyshock_decoupled_adiabatic(State gas_left, State gas_right, double rho_d_left,
                                                               double rho_d_right, double gamma, double x0 = 0.0,
                                                               double v_d = 0.0) {
  return detail::decoupled(solve_riemann_adiabatic(gas_left, gas_right, gamma, x0), rho_d_left, rho_d_right, v_d);
}

inline DustyShockSolution solve_dustyshock_decoupled_isothermal(State gas_left, State gas_right, double rho_d_left,
                                                                double rho_d_right, double cs, double x0 = 0.0,
                                                                double v_d = 0.0) {
  return detail::decoupled(solve_riemann_isothermal(gas_left, gas_right, cs, x0), rho_d_left, rho_d_right, v_d);
}

}  // namespace mote::exact
