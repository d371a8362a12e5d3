// DUSTYDIFFUSE (Price & Laibe 2015; PHYSICS.md §7): Barenblatt solution of the porous-medium
// equation d eps/dt = div(eta eps grad eps), eta = t_s cs^2 (m = 2), in d = 1, 2, 3 dimensions:
// eps = max[A T^(-d/(d+2)) - r^2/T, 0], T = B + 2(d+2) eta t, B = r_c^2/eps0, A = eps0 B^(d/(d+2));
// for d = 3 this is PHYSICS.md's max[A (B + 10 eta t)^(-0.6) - r^2/(B + 10 eta t), 0].
#pragma once

namespace mote::exact {

// Initial profile eps(r, 0) = eps0 (1 - r^2/r_c^2) for r < r_c, 0 outside (the setup's 1e-4 floor
// is not part of the exact solution).
struct DustyDiffuse {
  double eps0 = 0.1;  // central dust fraction at t = 0
  double r_c = 0.25;  // initial support radius
  double t_s = 0.1;   // stopping time (constant)
  double cs = 1.0;    // isothermal sound speed
  int dim = 3;        // 1, 2 or 3
};

// eps(r, t) for r >= 0 (|x| in 1D), t >= 0. Throws std::domain_error on invalid parameters.
double dustydiffuse_epsilon(const DustyDiffuse& p, double r, double t);

// Radius of the support, R(t) = sqrt(A) T^(1/(d+2)).
double dustydiffuse_support_radius(const DustyDiffuse& p, double t);

// Total int eps dV = omega_d A T^(-d/(d+2)) R^d * 2/(d (d+2)), omega_d = 2, 2 pi, 4 pi;
// independent of t (the equation is in divergence form).
double dustydiffuse_total(const DustyDiffuse& p, double t);

}  // namespace mote::exact
