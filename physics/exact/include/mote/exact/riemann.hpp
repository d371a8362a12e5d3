// Exact solution of the 1D Riemann problem for a gamma-law gas (Toro 2009, ch. 4: pressure
// function eqs 4.5-4.8, star states 4.53-4.60, rarefaction fans 4.56 and 4.63) and for an
// isothermal gas P = c^2 rho (shock: isothermal Rankine-Hugoniot; rarefaction: v +- c ln rho = const).
// The interface sits at x0 at t = 0; sample(x, t) returns the self-similar state at x/t.
#pragma once

#include "mote/exact/state.hpp"

namespace mote::exact {

enum class GasModel { Adiabatic, Isothermal };

struct RiemannSolution {
  // Star region (between the left and right waves); the contact separates rho_star_left/right.
  double p_star = 0.0;
  double v_star = 0.0;
  double rho_star_left = 0.0;
  double rho_star_right = 0.0;

  // Wave structure. A shock has head == tail == its speed; a rarefaction has head (the
  // characteristic bounding the undisturbed state) and tail (bounding the star state).
  bool left_is_shock = false;
  bool right_is_shock = false;
  double left_head_speed = 0.0;
  double left_tail_speed = 0.0;
  double right_head_speed = 0.0;
  double right_tail_speed = 0.0;
  int iterations = 0;  // Newton/bisection iterations used for the star state

  // Problem data.
  State left{};
  State right{};
  GasModel model = GasModel::Adiabatic;
  double gamma = 1.4;  // adiabatic index (Adiabatic only)
  double cs = 1.0;     // isothermal sound speed (Isothermal only)
  double x0 = 0.0;     // initial interface position

  // State at position x and time t > 0 (at t <= 0 the initial left/right data).
  State sample(double x, double t) const;
  // Same, sampled on the self-similar variable S = (x - x0)/t.
  State sample_speed(double s) const;
};

// gamma-law gas. Throws std::domain_error if the data generate vacuum (Toro eq. 4.40) or are
// not physical (rho <= 0, P < 0, gamma <= 1).
RiemannSolution solve_riemann_adiabatic(State left, State right, double gamma, double x0 = 0.0);

// Isothermal gas with sound speed cs; the P members of left/right are ignored on input
// (P = cs^2 rho) and are set consistently in the result. Throws std::domain_error on
// rho <= 0 or cs <= 0.
RiemannSolution solve_riemann_isothermal(State left, State right, double cs, double x0 = 0.0);

}  // namespace mote::exact
