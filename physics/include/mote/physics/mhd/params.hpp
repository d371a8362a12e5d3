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
};

}  // namespace mote
