// DUSTYBOX (Laibe & Price 2011 §3; PHYSICS.md §7): a uniform gas-dust mixture with a relative
// velocity Dv = v_d - v_g that decays by drag, dDv/dt = -K(|Dv|) (1/rho_g + 1/rho_d) Dv, while the
// barycentric velocity (rho_g v_g + rho_d v_d)/rho is conserved. Closed forms for linear drag
// (constant K or constant t_s), power-law drag K0 |Dv|^a and Epstein-Kwok drag K0 sqrt(1 + alpha^2 Dv^2).
#pragma once

namespace mote::exact {

enum class DragLaw {
  ConstantK,             // K = K0: Dv = Dv0 exp(-t/t_s), t_s = rho_g rho_d / (K0 (rho_g + rho_d))
  ConstantStoppingTime,  // Dv = Dv0 exp(-t/t_s) with t_s given
  PowerLaw,              // K = K0 |Dv|^a, a >= 0: |Dv| = |Dv0| (1 + a K0 |Dv0|^a t / rho_*)^(-1/a)
  EpsteinKwok            // K = K0 sqrt(1 + alpha^2 Dv^2), alpha^2 = 9 pi / (128 cs^2):
                         //   alpha |Dv| = 1 / sinh(asinh(1/(alpha |Dv0|)) + K0 t / rho_*)
};

// rho_* is the reduced density, 1/rho_* = 1/rho_g + 1/rho_d. Velocities are one Cartesian component.
struct DustyBox {
  double rho_g = 1.0;  // gas density (uniform)
  double rho_d = 1.0;  // dust density (uniform)
  double v_g0 = 0.0;   // initial gas velocity
  double v_d0 = 1.0;   // initial dust velocity
  DragLaw law = DragLaw::ConstantK;
  double K0 = 1.0;        // drag coefficient (ConstantK, PowerLaw, EpsteinKwok)
  double t_s = 1.0;       // stopping time (ConstantStoppingTime only)
  double exponent = 0.0;  // a (PowerLaw only); a = 0 is the linear law
  double cs = 1.0;        // gas sound speed in alpha (EpsteinKwok only)
};

struct DustyBoxState {
  double v_g;      // gas velocity
  double v_d;      // dust velocity
  double delta_v;  // v_d - v_g
};

// Drag coefficient K(|Dv|) of the chosen law (for ConstantStoppingTime, K = rho_g rho_d/(rho t_s)).
double dustybox_drag_coefficient(const DustyBox& box, double abs_delta_v);

// Barycentric velocity (rho_g v_g0 + rho_d v_d0)/(rho_g + rho_d), constant in time.
double dustybox_barycentric_velocity(const DustyBox& box);

// Dv(t) = v_d - v_g at time t >= 0 (the sign of Dv0 is kept; Dv never changes sign).
// Throws std::domain_error for non-positive densities, t_s, K0 < 0, a < 0, cs <= 0 or t < 0.
double dustybox_delta_v(const DustyBox& box, double t);

// v_g = v_bar - (rho_d/rho) Dv, v_d = v_bar + (rho_g/rho) Dv.
DustyBoxState dustybox_state(const DustyBox& box, double t);

// Kinetic energy per unit volume of the mixture, rho_g v_g^2/2 + rho_d v_d^2/2
// = rho v_bar^2/2 + rho_* Dv^2/2 (the drag dissipates only the second term).
double dustybox_kinetic_energy(const DustyBox& box, double t);

}  // namespace mote::exact
