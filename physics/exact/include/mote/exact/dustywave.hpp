// DUSTYWAVE (Laibe & Price 2011 §4; PHYSICS.md §7): the linear two-fluid gas-dust wave with
// constant drag K and isothermal gas, P = cs^2 rho_g. All four modes: the three roots of
// s^3 + K(1/rho_g0 + 1/rho_d0) s^2 + k^2 cs^2 s + k^2 cs^2 K/rho_d0 = 0 and the stationary
// dust-density mode s = 0; K = 0 gives the sound wave plus ballistic dust (secular rho_d).
#pragma once

#include <array>
#include <complex>

namespace mote::exact {

// Background state, drag and initial perturbation. Each initial field is
// f(x, 0) = amp_f sin(k x + phase) (absolute perturbations, not relative); phase = pi/2 is cos.
struct DustyWave {
  double rho_g0 = 1.0;  // background gas density
  double rho_d0 = 1.0;  // background dust density
  double cs = 1.0;      // isothermal sound speed
  double K = 1.0;       // drag coefficient (K >= 0); t_s = rho_g0 rho_d0 / (K (rho_g0 + rho_d0))
  double wavenumber = 6.283185307179586;  // k = 2 pi / wavelength
  double amp_vg = 1e-4;    // gas velocity
  double amp_vd = 1e-4;    // dust velocity
  double amp_rhog = 1e-4;  // gas density perturbation
  double amp_rhod = 1e-4;  // dust density perturbation
  double phase = 0.0;
};

// Complex Fourier amplitudes: f(x, t) = Re[f_hat(t) exp(i k x)].
// The sin convention A sin(kx + phase) is f_hat = -i A exp(i phase).
struct DustyWaveAmplitudes {
  std::complex<double> v_g, v_d, rho_g, rho_d;
};

// One root of the cubic with its eigenvector (time dependence exp(s t)). The (v_g, v_d, rho_g)
// part has unit 2-norm; rho_d = -i k rho_d0 v_d / s (set to 0 for the s = 0 root, which occurs
// only at K = 0, where the dust density grows secularly instead).
struct DustyWaveMode {
  std::complex<double> s;
  DustyWaveAmplitudes eigenvector;
  std::complex<double> amplitude;  // coefficient of this mode in the initial data
};

struct DustyWaveState {
  double v_g, v_d;
  double rho_g, rho_d;    // rho_g0 + drho_g, rho_d0 + drho_d
  double drho_g, drho_d;  // perturbations
};

// Kinetic energy of the perturbation integrated over one wavelength 2 pi/k:
// gas = int rho_g0 v_g^2/2 dx, dust = int rho_d0 v_d^2/2 dx (Laibe & Price 2012a, Fig. 9).
struct DustyWaveEnergy {
  double gas, dust, total;
};

struct DustyWaveSolution {
  DustyWave wave{};                 // parameters (the amp_* and phase are unused if complex data were given)
  DustyWaveAmplitudes initial{};    // f_hat(0)
  // modes[0]: the real root in [-K(1/rho_g0 + 1/rho_d0), 0]; modes[1], modes[2]: the other two,
  // Im s1 >= Im s2 (complex-conjugate sound modes unless all three roots are real).
  std::array<DustyWaveMode, 3> modes{};
  // Amplitude C of the stationary mode s = 0, eigenvector (0, 0, 0, 1): the conserved
  // C = rho_d_hat - (rho_d0/rho_g0) rho_g_hat - i k rho_d0^2 v_d_hat / K. NaN when K = 0.
  std::complex<double> stationary_dust_amplitude{};

  DustyWaveAmplitudes amplitudes(double t) const;  // f_hat(t)
  DustyWaveState sample(double x, double t) const;
  DustyWaveEnergy kinetic_energy(double t) const;  // closed form from f_hat(t): lambda rho0 |v_hat|^2/4
};

// The three roots of the cubic dispersion relation (modes[] order), polished by complex Newton.
std::array<std::complex<double>, 3> dustywave_dispersion_roots(double rho_g0, double rho_d0,
                                                                double cs, double K, double k);

// Sin-phase real amplitudes from w. Throws std::domain_error on rho <= 0, cs <= 0, K < 0, k <= 0,
// or at an (exactly) repeated root, where the eigenvectors do not span.
DustyWaveSolution solve_dustywave(const DustyWave& w);
// General complex initial data f(x, 0) = Re[initial.f exp(i k x)]; w's amp_* and phase are ignored.
DustyWaveSolution solve_dustywave(const DustyWave& w, const DustyWaveAmplitudes& initial);

}  // namespace mote::exact
