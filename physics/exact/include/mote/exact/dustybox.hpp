// DUSTYBOX (Laibe & Price 2011 §3; PHYSICS.md §7): a uniform gas-dust mixture with a relative
// velocity Dv = v_d - v_g that decays by drag, dDv/dt = -K(|Dv|) (1/rho_g + 1/rho_d) Dv, while the
// barycentric velocity (rho_g v_g + rho_d v_d)/rho is conserved. Closed forms for linear drag
// (constant K or constant t_s), power-law drag K0 |Dv|^a and Epstein-Kwok drag K0 sqrt(1 + alpha^2 Dv^2).
#pragma once

#include <complex>
#include <vector>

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

// A small perturbation of the dusty box along x: the complex amplitudes of one Fourier mode
// exp(i k x) of the gas and dust densities and velocities (Eulerian perturbations).
struct DustyBoxMode {
  std::complex<double> rho_g, v_g, rho_d, v_d;
};

// The mode at time t from its amplitudes at t = 0, for an isothermal gas of sound speed cs and
// pressureless dust: the two-fluid equations linearised about the drifting box above (its
// velocities and drag decay with dustybox_state), integrated in the barycentre's frame by
// fourth-order Runge-Kutta in steps of at most a hundredth of the fastest rate's e-folding time
// (advection relative to the barycentre, sound, drag; within 1e-10 of |rho_d| of an independent
// integration over t = 10 at k = 8 pi, and 2.5e-9 off a sound wave's closed form after 36
// radians). The drag force density F = K(rho_g, rho_d, |Dv|) Dv is perturbed through every
// dependence of K:
//   dF = K (1 + n_v) (dv_d - dv_g) + F (n_g drho_g / rho_g + n_d drho_d / rho_d),
//   n_g, n_d, n_v = dlnK/dln rho_g, dlnK/dln rho_d, dlnK/dln|Dv|:
//   ConstantK 0, 0, 0; ConstantStoppingTime (K = rho_g rho_d / (rho t_s)) rho_d/rho, rho_g/rho, 0;
//   PowerLaw 0, 0, a; EpsteinKwok (K0 at the box's densities, K proportional to rho_g rho_d) 1, 1,
//   u^2/(1 + u^2) with u = alpha |Dv|.
// The dust's drag per unit mass, F / rho_d, falls where the dust is denser when n_d < 1 (constant
// K, constant t_s): a denser patch is slowed less, runs into the dust ahead and grows. With a
// drift Dv this is a linear instability of the equations themselves, faster at shorter
// wavelengths (on a frozen background its rate rises as sqrt(k Dv)): e.g. constant K = 0.01,
// rho_g = rho_d = cs = 1, v_d0 - v_g0 = 1 (t_s = 50), the dust-density mode k = 8 pi grows 2.73
// times by t = 5 and 14.6 times by t = 10. Epstein drag (n_g = n_d = 1) has no such term.
// Throws std::domain_error for a box dustybox_delta_v refuses, cs <= 0, t < 0 or a non-finite k.
DustyBoxMode dustybox_mode(const DustyBox& box, double cs, double k, const DustyBoxMode& at0, double t);
// The mode at each of the ascending times (>= 0), by one integration through them (each interval
// in steps as above; {t} gives the call above's result).
std::vector<DustyBoxMode> dustybox_mode(const DustyBox& box, double cs, double k, const DustyBoxMode& at0,
                                        const std::vector<double>& times);

}  // namespace mote::exact
