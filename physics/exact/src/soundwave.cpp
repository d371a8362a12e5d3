// Linear sound wave solutions (first-order perturbation of the 1D Euler equations:
// delta v = c delta rho / rho0 for a right-going wave, delta P = c^2 delta rho).
#include "mote/exact/soundwave.hpp"

#include <cmath>
#include <stdexcept>

namespace mote::exact {

WaveState sound_wave_adiabatic(const SoundWave& w, double gamma, double x, double t) {
  if (!(gamma > 1.0)) throw std::domain_error("mote::exact: adiabatic sound wave needs gamma > 1");
  const double s = std::sin(w.wavenumber * (x - w.cs * t) + w.phase);
  const double p0 = w.rho0 * w.cs * w.cs / gamma;
  const double u0 = p0 / ((gamma - 1.0) * w.rho0);
  return {w.rho0 * (1.0 + w.amplitude * s), w.cs * w.amplitude * s,
          p0 * (1.0 + gamma * w.amplitude * s), u0 * (1.0 + (gamma - 1.0) * w.amplitude * s)};
}

WaveState sound_wave_isothermal(const SoundWave& w, double x, double t) {
  const double s = std::sin(w.wavenumber * (x - w.cs * t) + w.phase);
  const double rho = w.rho0 * (1.0 + w.amplitude * s);
  return {rho, w.cs * w.amplitude * s, w.cs * w.cs * rho, w.cs * w.cs};
}

}  // namespace mote::exact
