// Sedov-Taylor point-blast similarity solution in a uniform, cold medium (Sedov 1959;
// Kamm & Timmes 2007, LA-UR-07-2849, standard case), for planar (1D), cylindrical (2D) and
// spherical (3D) symmetry, from numerical integration of the similarity ODEs inward from the
// strong shock. R(t) = xi0 (E t^2/rho0)^{1/(d+2)}, xi0 fixed by energy conservation.
#pragma once

#include <vector>

#include "mote/exact/state.hpp"

namespace mote::exact {

// Dimensionless profiles at lambda = r/R: v = Rdot f, rho = rho0 g, P = rho0 Rdot^2 h.
struct SedovProfile {
  double f, g, h;
};

class SedovSolution {
 public:
  // energy: total blast energy (1D: summed over both sides of x = 0; 2D: per unit length).
  // ambient_pressure: returned ahead of the shock only; the interior is the strong-shock
  // (P0 = 0) similarity solution. Throws std::domain_error on invalid input and outside the
  // standard case (checked: swept-up mass of the profile = rho0 V(R) to 1e-4; e.g. the
  // central-vacuum solutions for gamma > 7 in 3D are refused). Checked for 1.05 <= gamma <= 7.
  SedovSolution(double gamma, int ndim, double energy = 1.0, double rho0 = 1.0,
                double ambient_pressure = 0.0);

  double gamma() const { return gamma_; }
  int ndim() const { return ndim_; }
  double energy() const { return energy_; }
  double rho0() const { return rho0_; }
  // Dimensionless shock-position constant xi0.
  double xi0() const { return xi0_; }
  // Energy integral I = int_0^1 (g f^2/2 + h/(gamma-1)) lambda^{d-1} dlambda (see sedov.cpp).
  double energy_integral() const { return energy_integral_; }

  double shock_radius(double t) const;  // R(t)
  double shock_speed(double t) const;   // dR/dt = (2/(d+2)) R/t

  SedovProfile profile(double lambda) const;  // lambda = r/R in [0, 1]; lambda > 1: zeros
  // State at radius r >= 0 (|x| in 1D) and time t > 0; v is the radial velocity.
  State sample(double r, double t) const;

 private:
  double gamma_, energy_, rho0_, ambient_pressure_;
  int ndim_;
  double xi0_ = 0.0, energy_integral_ = 0.0;
  // Table on a uniform grid in s = ln(lambda) from 0 inwards to where the centre power laws
  // take over: f, ln g, ln h and their s-derivatives (for cubic Hermite interpolation).
  double ds_ = 0.0;
  std::vector<double> f_, lg_, lh_, df_, dlg_, dlh_;
};

}  // namespace mote::exact
