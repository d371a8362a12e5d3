// The per-particle loops of the step outside the pair loops, as named loop bodies that the CPU
// backends and the device run alike (MOTE_INLINE: __host__ __device__ under nvcc): the kicks and
// predictors, the drift, the decay of Delta v, the viscosity switches, the fast magnetosonic
// speed, the dust state and stopping time, external forces, and the per-particle values that the
// time step and the list check reduce. Each computes exactly what the host solver computes
// (hydro_solver.cpp), operation for operation, so a device step rounds as a CPU step does.
// Reductions are left to the caller: a body writes its per-particle value (double) and the
// caller reduces with the pattern of its space (parallel_reduce on the CPU, device::reduce_* on
// the GPU); min and max are exact in any order.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cfloat>

#include "mote/core/box.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/dust/drag.hpp"
#include "mote/physics/dust/params.hpp"
#include "mote/physics/external.hpp"
#include "mote/physics/hydro/params.hpp"
#include "mote/physics/mhd/params.hpp"

namespace mote::loops {

// std::min / std::max with their exact semantics (first argument on ties), usable on the device.
template <class T>
MOTE_INLINE T min_of(T a, T b) { return b < a ? b : a; }
template <class T>
MOTE_INLINE T max_of(T a, T b) { return a < b ? b : a; }

// y += c dy (a kick).
struct Axpy {
  Real* y;
  const Real* dy;
  Real c;
  MOTE_INLINE void operator()(std::size_t i) const { y[i] += c * dy[i]; }
};

// out = y + c dy, or out = y where dy is null (a predictor).
struct Predict {
  Real* out;
  const Real* y;
  const Real* dy;
  Real c;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = dy ? y[i] + c * dy[i] : y[i]; }
};

// out = in (one component).
struct Copy {
  Real* out;
  const Real* in;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = in[i]; }
};

// Drift x += dt v (wrapped into a periodic box), with h predicted from dh/dt = h div v / D as
// h *= 1 + dt div v / D, the factor held within [0.8, 1.25].
template <int D>
struct Drift {
  Real* x[D];
  const Real* v[D];
  Real* h;
  const Real* divv;
  Box<D> box;
  Real dt;
  MOTE_INLINE void operator()(std::size_t i) const {
    for (int d = 0; d < D; ++d) x[d][i] = box.wrap_x(d, x[d][i] + dt * v[d][i]);
    Real fac = 1 + dt * divv[i] / D;
    fac = fac < Real(0.8) ? Real(0.8) : (Real(1.25) < fac ? Real(1.25) : fac);
    h[i] *= fac;
  }
};

// Delta v over tau with the stiff drag exact: Dv e^{-x} + F tau (1 - e^{-x}) / x, x = tau / t_s
// (finite for t_s -> infinity).
struct DecayDeltav {
  Real* out;
  const Real* in;
  const Real* F;
  const Real* ts;
  Real tau;
  MOTE_INLINE void operator()(std::size_t i) const {
    const Real x = tau / ts[i];
    const Real e = std::exp(-x);
    const Real phi = x < Real(1e-5) ? 1 - Real(0.5) * x : (1 - e) / x;
    out[i] = in[i] * e + F[i] * tau * phi;
  }
};

// Viscosity switches (PHYSICS.md 1.3): Morris & Monaghan (1997) integrated implicitly over dt;
// Cullen & Dehnen (2010) in the Phantom form, with the time difference of div v (divv: the
// previous evaluation's, dnew: this one's).
struct ViscositySwitchUpdate {
  ViscositySwitch kind;
  Real sigma_decay, alpha_min, alpha_max;
  Real* alpha;
  const Real* h;
  const Real* cs;
  const Real* divv;
  const Real* dnew;
  const Real* curl;  // Cullen-Dehnen with D > 1: |curl v|, else null
  Real dt;
  MOTE_INLINE void operator()(std::size_t i) const {
    const Real tau = h[i] / (sigma_decay * cs[i]);
    if (kind == ViscositySwitch::MorrisMonaghan) {
      const Real S = max_of(-dnew[i], Real(0));
      const Real a = (alpha[i] + dt * (alpha_min / tau + S * alpha_max)) / (1 + dt * (1 / tau + S));
      alpha[i] = a < alpha_min ? alpha_min : (alpha_max < a ? alpha_max : a);
    } else {
      const Real ddivdt = dt > 0 ? (dnew[i] - divv[i]) / dt : Real(0);
      Real xi = 1;
      if (curl) {
        const Real d2 = dnew[i] * dnew[i], c2 = curl[i] * curl[i];
        xi = d2 + c2 > 0 ? d2 / (d2 + c2) : Real(1);
      }
      const Real A = xi * max_of(-ddivdt, Real(0));
      Real aloc = min_of(10 * h[i] * h[i] * A / (cs[i] * cs[i]), alpha_max);
      aloc = max_of(aloc, alpha_min);
      alpha[i] = aloc > alpha[i] ? aloc : aloc + (alpha[i] - aloc) * std::exp(-dt / tau);
    }
  }
};

// Fast magnetosonic speed sqrt(c_s^2 + |B|^2 / rho).
struct FastSpeed {
  const Real* cs;
  const Real* rho;
  const Real* B[3];
  Real* cf;
  MOTE_INLINE void operator()(std::size_t i) const {
    const Real B2 = B[0][i] * B[0][i] + B[1][i] * B[1][i] + B[2][i] * B[2][i];
    cf[i] = std::sqrt(cs[i] * cs[i] + B2 / rho[i]);
  }
};

// 1/(Omega rho^2) and 1/h per particle (the MHD pair loop's factors).
struct MhdFactors {
  const Real* h;
  const Real* rho;
  const Real* omega;
  Real* rfac;
  Real* hinv;
  MOTE_INLINE void operator()(std::size_t i) const {
    rfac[i] = 1 / (omega[i] * rho[i] * rho[i]);
    hinv[i] = 1 / h[i];
  }
};

// One-fluid dust fraction from the evolved variable: eps, or s^2 / rho with s = sqrt(eps rho).
struct DustFraction {
  const Real* ev;
  const Real* rho;
  Real* eps;
  bool sqrt_var;
  MOTE_INLINE void operator()(std::size_t i) const { eps[i] = sqrt_var ? ev[i] * ev[i] / rho[i] : ev[i]; }
};

// Stopping time from the drag law, with |Delta v| of the full one fluid (dv[0] null: the linear limit).
template <int D>
struct StoppingTime {
  DustParams dust;
  const Real* eps;
  const Real* rho;
  const Real* cs;
  const Real* dv[D];
  Real* ts;
  MOTE_INLINE void operator()(std::size_t i) const {
    Real dv2 = 0;
    if (dv[0])
      for (int d = 0; d < D; ++d) dv2 += dv[d][i] * dv[d][i];
    ts[i] = dust::stopping_time(dust, rho[i], eps[i], cs[i], std::sqrt(dv2));
  }
};

// Terminal-velocity dust: the diffusion step c_diff h^2 / (eps t_s c_s^2) (PHYSICS.md section 4),
// DBL_MAX where eps t_s = 0 (written to out).
struct DiffusionStep {
  const Real* h;
  const Real* eps;
  const Real* ts;
  const Real* cs;
  double c;
  double* out;
  MOTE_INLINE double value(std::size_t i) const {
    const double diff = double(eps[i]) * ts[i] * cs[i] * cs[i];
    return diff > 0 ? c * double(h[i]) * h[i] / diff : DBL_MAX;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// The validity of the terminal-velocity approximation, t_s against the time step: t_s itself
// (count false: for the largest t_s / dt) or 1 where t_s > dt, else 0 (count true), written to out.
struct StoppingTimeOverStep {
  const Real* ts;
  double dt;
  bool count;
  double* out;
  MOTE_INLINE double value(std::size_t i) const { return count ? (double(ts[i]) > dt ? 1.0 : 0.0) : double(ts[i]); }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// Non-ideal MHD coefficients per particle: eta_O and eta_H the constants, eta_A the constant or
// the strong-coupling form |B|^2 / (gamma_AD rho_i rho).
struct NonIdealCoefficients {
  MhdParams p;
  const Real* B[3];
  const Real* rho;
  Real* eta[3];  // eta_O, eta_H, eta_A
  MOTE_INLINE void operator()(std::size_t i) const {
    eta[0][i] = p.eta_ohm;
    eta[1][i] = p.eta_hall;
    const Real b2 = B[0][i] * B[0][i] + B[1][i] * B[1][i] + B[2][i] * B[2][i];
    eta[2][i] = p.gamma_ad > 0 ? b2 / (p.gamma_ad * p.rho_ion * rho[i]) : p.eta_ad;
  }
};

// Non-ideal step limit c h^2 / eta, with eta = |eta_H| (hall) + eta_O + eta_A (parabolic: the
// explicit Ohmic and ambipolar terms); DBL_MAX where eta = 0 (written to out).
struct NonIdealStep {
  const Real* h;
  const Real* eta[3];
  double c;
  bool hall, parabolic;
  double* out;
  MOTE_INLINE double value(std::size_t i) const {
    const double e = (hall ? std::fabs(double(eta[1][i])) : 0.0) + (parabolic ? double(eta[0][i]) + eta[2][i] : 0.0);
    return e > 0 ? c * double(h[i]) * h[i] / e : DBL_MAX;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// External accelerations added to a.
template <int D>
struct ExternalForce {
  ExternalForces ext;
  const Real* x[D];
  Real* a[D];
  MOTE_INLINE void operator()(std::size_t i) const {
    Real xi[D], ai[D];
    for (int d = 0; d < D; ++d) {
      xi[d] = x[d][i];
      ai[d] = a[d][i];
    }
    external_accel<D>(ext, xi, ai);
    for (int d = 0; d < D; ++d) a[d][i] = ai[d];
  }
};

// Two-fluid: 1 for a gas particle (type 1), 0 for dust (the device counts the gas particles, which
// a rebuild orders first).
struct GasFlag {
  const std::int8_t* type;
  double* out;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = type[i] == 1 ? 1.0 : 0.0; }
};

// Accretion: particle i lies closer than external.accretion_radius to the point mass (out[i]: 1
// inside, 0 outside; the device counts them with a sum).
template <int D>
struct Accreted {
  ExternalForces ext;
  const Real* x[D];
  double* out;
  MOTE_INLINE bool inside(std::size_t i) const {
    Real r2 = 0;
    for (int d = 0; d < D; ++d) r2 += (x[d][i] - ext.centre[d]) * (x[d][i] - ext.centre[d]);
    return r2 < ext.accretion_radius * ext.accretion_radius;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = inside(i) ? 1.0 : 0.0; }
};

// Per-particle step, min(C_cour h / max(vsig, c_h), C_force sqrt(h / |a|)) (written to out).
template <int D>
struct StepLimit {
  const Real* h;
  const Real* vsig;
  const Real* a[D];
  Real c_cour, c_force;
  double ch;  // cleaning speed (0 without)
  bool fixed;
  double* out;
  MOTE_INLINE double value(std::size_t i) const {
    double dti = fixed ? DBL_MAX : c_cour * h[i] / max_of(double(vsig[i]), ch);
    if (!fixed) {
      double a2 = 0;
      for (int d = 0; d < D; ++d) a2 += double(a[d][i]) * a[d][i];
      if (a2 > 0) dti = min_of(dti, c_force * std::sqrt(h[i] / std::sqrt(a2)));
    }
    return dti;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// Displacement since the list was built, |x - x_build| (minimum image), written to out.
template <int D>
struct Displacement {
  const Real* x[D];
  const Real* xb[D];
  Box<D> box;
  double* out;
  MOTE_INLINE Real value(std::size_t i) const {
    Real r2 = 0;
    for (int d = 0; d < D; ++d) {
      const Real dx = box.wrap_dx(d, x[d][i] - xb[d][i]);
      r2 += dx * dx;
    }
    return std::sqrt(r2);
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// The cached list's slack per particle, R h + |dx| + max |dx| - rlist (> 0: rebuild), and how far
// pairs have approached in units of R h, (|dx| + max |dx|) / (R h).
template <int D>
struct ListSlack {
  Displacement<D> disp;
  const Real* h;
  const Real* rlist;
  Real R, maxdisp;
  bool approach;  // false: the slack, true: the approach
  double* out;
  MOTE_INLINE void operator()(std::size_t i) const {
    out[i] = approach ? double((disp.value(i) + maxdisp) / (R * h[i])) : double(R * h[i] + disp.value(i) + maxdisp - rlist[i]);
  }
};

// The density loop's status (0 converged, 1 list too short, 2 no convergence) as a double.
struct StatusValue {
  const std::uint8_t* status;
  double* out;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = status[i]; }
};

// 1 where a value is NaN or infinite, else 0 (x - x is 0 exactly for every finite x).
struct NonFinite {
  const Real* a;
  double* out;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = a[i] - a[i] == 0 ? 0.0 : 1.0; }
};

// rlist = fac h (the radius of the next list).
struct ListRadius {
  const Real* h;
  Real* rlist;
  Real fac;
  MOTE_INLINE void operator()(std::size_t i) const { rlist[i] = fac * h[i]; }
};

}  // namespace mote::loops
