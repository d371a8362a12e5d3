// Primitive fluid state (density, velocity, pressure) shared by the exact solutions.
// Velocity is the component normal to the wave (x in 1D Riemann problems, radial for Sedov).
#pragma once

namespace mote::exact {

struct State {
  double rho;  // mass density
  double v;    // velocity along x (Riemann) or radial (Sedov)
  double P;    // pressure
};

// Specific internal energy of a gamma-law gas, u = P / ((gamma - 1) rho).
inline double specific_internal_energy(const State& s, double gamma) {
  return s.P / ((gamma - 1.0) * s.rho);
}

}  // namespace mote::exact
