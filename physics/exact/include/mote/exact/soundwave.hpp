// Linear sound wave travelling in +x: rho = rho0 (1 + A sin(k(x - c t) + phase)),
// v = c A sin(...), P = P0 + c^2 delta rho, u = u0 + (P0/rho0^2) delta rho (first-order
// linearisation of the Euler equations; adiabatic c^2 = gamma P0/rho0, isothermal P = c^2 rho).
#pragma once

namespace mote::exact {

struct WaveState {
  double rho, v, P, u;
};

struct SoundWave {
  double rho0 = 1.0;        // background density
  double cs = 1.0;          // sound speed c (adiabatic: sqrt(gamma P0/rho0); isothermal: P/rho)
  double amplitude = 1e-4;  // relative density amplitude A
  double wavenumber = 6.283185307179586;  // k = 2 pi / wavelength
  double phase = 0.0;       // added to k(x - c t)
};

// Adiabatic gamma-law gas: background P0 = rho0 c^2/gamma, u0 = P0/((gamma-1) rho0);
// P = P0 (1 + gamma A s), u = u0 (1 + (gamma-1) A s) with s = sin(k(x - c t) + phase).
WaveState sound_wave_adiabatic(const SoundWave& w, double gamma, double x, double t);

// Isothermal gas: P = c^2 rho. An isothermal gas evolves no internal energy; u is filled with
// the constant P/rho = c^2 only so that every field is defined; it is not a physical prediction.
WaveState sound_wave_isothermal(const SoundWave& w, double x, double t);

}  // namespace mote::exact
