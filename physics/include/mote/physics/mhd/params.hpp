// Parameters of the magnetohydrodynamics module (SPMHD, PHYSICS.md section 6): ideal MHD with the
// field B evolved directly, the Borve et al. (2001) tensile-instability correction, constrained
// hyperbolic/parabolic divergence cleaning of psi/c_h (Tricco & Price 2012; Tricco, Price & Bate
// 2016) and artificial resistivity, constant or with the Tricco & Price (2013) switch. Units with
// mu_0 = 1: the Alfven speed is |B| / sqrt(rho).
#pragma once
#include "mote/core/types.hpp"

namespace mote {

enum class Resistivity { None, Constant, Switch };

struct MhdParams {
  bool enabled = false;
  bool tensile_correction = true;  // subtract B (div B) from the magnetic force (Borve et al. 2001)
  bool cleaning = true;            // hyperbolic/parabolic cleaning with psi/c_h
  Real sigma = Real(0.3);          // parabolic damping: tau = h / (sigma c_h) (TP2012: 0.2-0.3 in 2D, 0.8-1.2 in 3D)
  Real overclean = 1;              // c_h = overclean * max_a c_fast,a
  Resistivity resistivity = Resistivity::Switch;
  Real alpha_B = 1;                // constant alpha_B, or the cap of the switch alpha_B = min(h |grad B| / |B|, alpha_B)
  // Non-ideal MHD (Wurster, Price & Ayliffe 2014): E = eta_O J + eta_H J x b - eta_A (J x b) x b,
  // b = B/|B|, dB/dt -= curl E; constant coefficients, or the strong-coupling ambipolar form
  // eta_A = |B|^2 / (gamma_AD rho_i rho) where gamma_AD > 0.
  Real eta_ohm = 0, eta_hall = 0, eta_ad = 0;
  Real gamma_ad = 0, rho_ion = 1;
  Real c_nonideal = Real(0.15915494309189535);  // dt < c h^2 / eta (1/(2 pi))
  bool sts = false;  // Ohmic and ambipolar terms by super-time-stepping (Alexiades et al. 1996)
  Real sts_nu = Real(0.01);  // STS damping parameter nu

  bool nonideal() const { return eta_ohm != 0 || eta_hall != 0 || eta_ad != 0 || gamma_ad > 0; }
  bool parabolic() const { return eta_ohm != 0 || eta_ad != 0 || gamma_ad > 0; }
};

}  // namespace mote
