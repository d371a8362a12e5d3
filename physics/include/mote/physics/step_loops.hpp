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
#include "mote/core/neighbours.hpp"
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

// Displacement since the list was built, |x - x_build - u| (minimum image; u a reference
// displacement, zero unless set), written to out; with component >= 0, that component of
// x - x_build alone. A NaN position gives an infinite displacement, not a NaN, which a max would
// drop (and in an order of its own): the list check then fails, and the rebuild's check of its
// inputs stops the run naming the particle.
template <int D>
struct Displacement {
  const Real* x[D];
  const Real* xb[D];
  Box<D> box;
  double* out;
  Real u[D] = {};
  int component = -1;
  MOTE_INLINE Real value(std::size_t i) const {
    Real r2 = 0;
    for (int d = 0; d < D; ++d) {
      const Real dx = box.wrap_dx(d, x[d][i] - xb[d][i]) - u[d];
      r2 += dx * dx;
    }
    return r2 == r2 ? std::sqrt(r2) : Real(HUGE_VAL);
  }
  MOTE_INLINE void operator()(std::size_t i) const {
    out[i] = component >= 0 ? double(box.wrap_dx(component, x[component][i] - xb[component][i])) : double(value(i));
  }
};

// The relative form of the list check. With u any reference displacement (the centre of the
// displacements' bounding box: a bulk translation drops out), |dx_a - dx_b| <= |dx_a - u| +
// max_c |dx_c - u|, and a b within rlist_a of a now was within rlist_a + 2 max |dx - u| at the
// build, so b was binned in a cell of the build's grid within that reach of a's build position in
// every dimension. The displacements of all such b lie in the union U_a
// of the displacement boxes of those cells, so |dx_a - dx_b| is also at most the distance from
// dx_a to the farthest corner of U_a: a neighbourhood moving together (the Orszag-Tang vortex, a
// shearing flow) keeps its list where |dx_a| + max_b |dx_b| spent the skin in one step. Every value
// is a min or max (exact in any order), so every space gets the same bits.

#ifdef MOTE_USE_FLOAT
inline constexpr Real kRealBig = FLT_MAX;
#else
inline constexpr Real kRealBig = DBL_MAX;
#endif

// Per cell of the build's grid: the displacement box [lo, hi] of the particles binned there
// (cell c holds parts[start[c] .. start[c + 1])); an empty cell gets the empty box (+big, -big).
template <int D, class Start = LocalIndex>
struct CellDisplacementBox {
  const Real* x[D];
  const Real* xb[D];
  Box<D> box;
  const Start* start;
  const LocalIndex* parts;
  Real* lo[D];
  Real* hi[D];
  MOTE_INLINE void operator()(std::size_t c) const {
    Real l[D], u[D];
    for (int d = 0; d < D; ++d) {
      l[d] = kRealBig;
      u[d] = -kRealBig;
    }
    for (Start k = start[c]; k < start[c + 1]; ++k) {
      const LocalIndex i = parts[k];
      for (int d = 0; d < D; ++d) {
        const Real dx = box.wrap_dx(d, x[d][i] - xb[d][i]);
        l[d] = min_of(l[d], dx);
        u[d] = max_of(u[d], dx);
      }
    }
    for (int d = 0; d < D; ++d) {
      lo[d][c] = l[d];
      hi[d][c] = u[d];
    }
  }
};

// One pass of the window union over the build's grid: dst(c) = the union of the boxes src over the
// cells c, c + e_dim, ..., c + (width - 1) e_dim (wrapping in a periodic dimension; past the last
// cell of an open one, nothing). One pass per dimension turns the boxes of the cells into those of
// blocks of width[0] x width[1] x ... cells, and a particle then unites a few overlapping blocks
// (min and max do not mind the overlap) instead of every cell within its reach.
template <int D>
struct CellWindowUnion {
  CellGrid<D> grid;
  int dim, width;
  const Real* slo[D];
  const Real* shi[D];
  Real* dlo[D];
  Real* dhi[D];
  MOTE_INLINE void operator()(std::size_t c) const {
    std::size_t stride = 1;
    for (int d = 0; d < dim; ++d) stride *= static_cast<std::size_t>(grid.ncell[d]);
    const int n = grid.ncell[dim];
    const int k = static_cast<int>((c / stride) % static_cast<std::size_t>(n));
    const std::size_t base = c - static_cast<std::size_t>(k) * stride;
    Real l[D], u[D];
    for (int d = 0; d < D; ++d) {
      l[d] = kRealBig;
      u[d] = -kRealBig;
    }
    for (int o = 0; o < width; ++o) {
      int kk = k + o;
      if (kk >= n) {
        if (!grid.periodic[dim]) break;
        kk -= n;
      }
      const std::size_t cc = base + static_cast<std::size_t>(kk) * stride;
      for (int d = 0; d < D; ++d) {
        l[d] = min_of(l[d], slo[d][cc]);
        u[d] = max_of(u[d], shi[d][cc]);
      }
    }
    for (int d = 0; d < D; ++d) {
      dlo[d][c] = l[d];
      dhi[d][c] = u[d];
    }
  }
};

// The list's slack per particle with the relative bound, R h + bound - rlist (> 0: rebuild), where bound = min(|dx_a - u| + max |dx - u|, the farthest corner from dx_a of
// the displacement boxes (lo, hi: CellDisplacementBox) of the build cells within reach
// rlist_a + r of a's build position in every dimension; r = 2 max |dx - u|). The bound then holds
// for every b within rlist_a of a now, so rlist_a - bound is a radius the list is complete to (the
// density iteration's limit), not only the check's R h_a. The cell range is widened by 1e-9 of the
// reach each way over the rounding of the binning; in a periodic dimension it wraps, and covers
// the row where it spans it. lo, hi hold the boxes of blocks of width[d] cells from each cell
// (CellWindowUnion; width 1: the cells' own): the range of count cells from c0 is covered by the
// blocks from c0, c0 + width, ... and the last from c0 + count - width, so a width at most the
// shortest count gives the same union as the cells one by one; a longer one, a larger union
// (still a bound).
template <int D>
struct RelativeListSlack {
  const Real* x[D];
  const Real* xb[D];
  Box<D> box;
  CellGrid<D> grid;
  const Real* lo[D];
  const Real* hi[D];
  const Real* h;
  const Real* rlist;
  Real u[D];  // the reference displacement; maxdisp = max |dx - u|
  int width[D];        // the block width of lo, hi per dimension
  Real R, maxdisp, r;  // r: the reach beyond rlist, 2 maxdisp
  double* out;
  Real* valid = nullptr;  // where set, also rlist - bound (the radius the list is complete to now)
  // not forced inline: the host calls it from several reductions
  MOTE_HOST_DEVICE Real bound(std::size_t i) const {
    Real dx[D], r2 = 0;
    for (int d = 0; d < D; ++d) {
      dx[d] = box.wrap_dx(d, x[d][i] - xb[d][i]);
      r2 += (dx[d] - u[d]) * (dx[d] - u[d]);
    }
    int first[D], count[D];
    const Real reach = (rlist[i] + r) * (1 + Real(1e-9));
    for (int d = 0; d < D; ++d) {
      const int n = grid.ncell[d];
      // the range in floating point, clamped before it becomes an int (floor_to_range): a
      // particle thrown far since the build makes the reach of every range many grids long
      const Real s0 = (xb[d][i] - reach - grid.lo[d]) / grid.cell[d];
      const Real s1 = (xb[d][i] + reach - grid.lo[d]) / grid.cell[d];
      int c0, c1;
      if (!grid.periodic[d]) {
        c0 = floor_to_range(s0, 0, n - 1);
        c1 = floor_to_range(s1, 0, n - 1);
      } else if (!(std::floor(s1) - std::floor(s0) + 1 < Real(n))) {  // (a NaN too: the whole row)
        c0 = 0;
        c1 = n - 1;
      } else {  // the build position is in the box and the range shorter than it: within +-2 n
        c0 = floor_to_range(s0, -2 * n, 2 * n);
        const int span = floor_to_range(s1, -2 * n, 2 * n) - c0;
        c0 = ((c0 % n) + n) % n;
        c1 = c0 + span;
      }
      first[d] = c0;
      count[d] = c1 - c0 + 1;
    }
    Real l[D], u[D];
    for (int d = 0; d < D; ++d) {
      l[d] = kRealBig;
      u[d] = -kRealBig;
    }
    int blocks[D];  // blocks per dimension: from first + j width, the last from first + count - width
    for (int d = 0; d < D; ++d) blocks[d] = count[d] <= width[d] ? 1 : (count[d] + width[d] - 1) / width[d];
    int o[3] = {0, 0, 0};
    for (o[2] = 0; o[2] < (D > 2 ? blocks[D - 1] : 1); ++o[2])
      for (o[1] = 0; o[1] < (D > 1 ? blocks[D > 1 ? 1 : 0] : 1); ++o[1])
        for (o[0] = 0; o[0] < blocks[0]; ++o[0]) {
          std::size_t c = 0;
          for (int d = D - 1; d >= 0; --d) {
            int cd = first[d] + (o[d] + 1 < blocks[d] ? o[d] * width[d] : max_of(count[d] - width[d], 0));
            if (cd >= grid.ncell[d]) cd -= grid.ncell[d];
            c = c * static_cast<std::size_t>(grid.ncell[d]) + static_cast<std::size_t>(cd);
          }
          for (int d = 0; d < D; ++d) {
            l[d] = min_of(l[d], lo[d][c]);
            u[d] = max_of(u[d], hi[d][c]);
          }
        }
    Real f2 = 0;
    for (int d = 0; d < D; ++d) {
      const Real far = max_of(dx[d] - l[d], u[d] - dx[d]);
      f2 += far * far;
    }
    return min_of(std::sqrt(r2) + maxdisp, std::sqrt(f2));
  }
  // R h - v with v = rlist - bound, or where valid is set the larger of that and valid (the
  // radius an earlier bound left there: both hold, so the larger does), stored back in valid
  MOTE_HOST_DEVICE Real slack(std::size_t i) const {
    Real v = rlist[i] - bound(i);
    if (valid) {
      v = max_of(v, valid[i]);
      valid[i] = v;
    }
    return R * h[i] - v;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = double(slack(i)); }
};

// The absolute form, tried first (nothing moved: nothing to unite): |dx_a - dx_b| <= |dx_a| +
// max |dx|. Writes v = rlist - |dx_a| - max |dx| to valid and the slack R h - v to out.
template <int D>
struct AbsoluteListSlack {
  Displacement<D> disp;  // u = 0
  const Real* h;
  const Real* rlist;
  Real R, maxdisp;  // max |dx|
  double* out;
  Real* valid;
  MOTE_INLINE Real slack(std::size_t i) const {
    const Real v = rlist[i] - (disp.value(i) + maxdisp);
    valid[i] = v;
    return R * h[i] - v;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = double(slack(i)); }
};

// The passes of CellWindowUnion that turn the cells' boxes into the blocks' boxes for sl. box holds
// two sets of 2 D arrays (set k: lo of each dimension at box[2 D k + d], hi at box[2 D k + D + d]),
// the cells' boxes in set 0 on entry; launch(pass) runs one pass over the grid's cells (host or
// device). Points sl.lo, sl.hi at the set that ends up holding the blocks' boxes.
template <int D, class Boxes, class Launch>
void unite_blocks(const CellGrid<D>& g, Boxes& box, RelativeListSlack<D>& sl, const Launch& launch) {
  int src = 0;
  for (int dim = 0; dim < D; ++dim) {
    if (sl.width[dim] == 1) continue;
    CellWindowUnion<D> wu;
    wu.grid = g;
    wu.dim = dim;
    wu.width = sl.width[dim];
    for (int d = 0; d < D; ++d) {
      wu.slo[d] = box[2 * D * src + d].data();
      wu.shi[d] = box[2 * D * src + D + d].data();
      wu.dlo[d] = box[2 * D * (1 - src) + d].data();
      wu.dhi[d] = box[2 * D * (1 - src) + D + d].data();
    }
    launch(wu);
    src = 1 - src;
  }
  for (int d = 0; d < D; ++d) {
    sl.lo[d] = box[2 * D * src + d].data();
    sl.hi[d] = box[2 * D * src + D + d].data();
  }
}

// The block widths of CellWindowUnion for reaches of at least rmin on grid g: every particle's
// range then spans at least floor(2 rmin / cell) + 1 cells (fewer only where an open edge cuts it).
template <int D>
inline void window_widths(const CellGrid<D>& g, Real rmin, int width[D]) {
  for (int d = 0; d < D; ++d) {
    width[d] = floor_to_range(std::floor(2 * rmin / g.cell[d]) + 1, 1, g.ncell[d]);
  }
}

// A field's value as a double (to reduce).
struct Value {
  const Real* a;
  double* out;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = double(a[i]); }
};

// How far pairs have approached since the build in units of R h, (rlist - valid) / (R h), from
// the radius RelativeListSlack left in valid (the skin of the next list follows it).
struct ListApproach {
  const Real* rlist;
  const Real* valid;
  const Real* h;
  Real R;
  double* out;
  MOTE_INLINE Real value(std::size_t i) const { return (rlist[i] - valid[i]) / (R * h[i]); }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// The density loop's status (0 converged, 1 list too short, 2 no convergence) as a double.
struct StatusValue {
  const std::uint8_t* status;
  double* out;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = status[i]; }
};

// 1 where any of up to `capacity` components holds a NaN or an infinity at i, else 0 (x - x is 0
// exactly for every finite x): check_finite's pass over a scene's written fields, one loop for
// each `capacity` of them (the pointers travel in the kernel's argument, 8 bytes each; 24 covers
// the dust scenes in one loop and the MHD ones in two).
struct NonFinite {
  static constexpr int capacity = 24;
  const Real* a[capacity] = {};
  int ncomp = 0;
  double* out = nullptr;
  MOTE_INLINE void operator()(std::size_t i) const {
    Real s = 0;
    for (int c = 0; c < ncomp; ++c) s += a[c][i] - a[c][i];  // stays 0 unless one is NaN or infinite
    out[i] = s == 0 ? 0.0 : 1.0;
  }
};

// One particle's term of a diagnostic (Solver::diagnostics; physics/src/diagnostics.hpp sums,
// minimises or maximises them): the host's sums and the device's reductions take their values
// from here, so both add the same numbers. kind picks the term and comp its component; the
// pointers a scene does not use stay null.
template <int D>
struct DiagnosticTerm {
  enum Kind : int {
    Mass,          // m
    Ekin,          // m v^2 / 2, plus m eps (1 - eps) Delta v^2 / 2 in the full one fluid (both phases')
    Etherm,        // m (1 - eps) u
    TypeMass,      // m of the particles of type `type_of` (two-fluid)
    TypeEkin,      // m v^2 / 2 of the particles of type `type_of` (two-fluid)
    PhaseEkin,     // one fluid: the gas's (comp 0) or the dust's (comp 1) m (1 - eps or eps) v_phase^2 / 2
    DustMass,      // m eps (one fluid)
    Eps,           // eps
    Epot,          // m Phi (external potential)
    EkinOut,       // m v_out,comp^2 / 2 (2.5D, 1.5D MHD)
    Emag,          // m B^2 / (2 rho)
    Epsi,          // m (psi/c_h)^2 / (2 rho)
    Magnetised,    // 1 where B != 0
    DivBRatio,     // h |div B| / |B| where B != 0
    Momentum,      // m v_comp
    MomentumScale, // m |v|
    AngularMomentum,  // m (x v_y - y v_x)
    Density,       // rho
    Alpha,         // the viscosity parameter
  };
  const Real* m = nullptr;
  const Real* rho = nullptr;
  const Real* x[D] = {};
  const Real* v[D] = {};
  const Real* u = nullptr;
  const Real* eps = nullptr;
  const Real* deltav[D] = {};  // full one fluid (null otherwise: Delta v = 0)
  const std::int8_t* type = nullptr;
  const Real* B[3] = {};
  const Real* psi = nullptr;
  const Real* h = nullptr;
  const Real* divB = nullptr;
  const Real* vout[3] = {};
  const Real* alpha = nullptr;
  ExternalForces ext;
  int kind = Mass, comp = 0, type_of = 1;
  double* out = nullptr;

  MOTE_INLINE double v2(std::size_t i) const {
    double s = 0;
    for (int d = 0; d < D; ++d) s += double(v[d][i]) * v[d][i];
    return s;
  }
  MOTE_INLINE double B2(std::size_t i) const {
    return double(B[0][i]) * B[0][i] + double(B[1][i]) * B[1][i] + double(B[2][i]) * B[2][i];
  }
  // the gas's (dust false) or the dust's velocity: v - eps Dv, v + (1 - eps) Dv
  MOTE_INLINE double vphase(std::size_t i, int d, bool dust) const {
    const double dvi = deltav[0] ? double(deltav[d][i]) : 0.0;
    return double(v[d][i]) + (dust ? (1 - eps[i]) * dvi : -eps[i] * dvi);
  }
  MOTE_INLINE double value(std::size_t i) const {
    switch (kind) {
      case Mass: return double(m[i]);
      case Ekin: {
        // the full one fluid's kinetic energy is the two phases', (1 - eps) v_g^2 + eps v_d^2 =
        // v^2 + eps (1 - eps) Delta v^2 per unit mass: the drag turns the second part into heat
        double e = v2(i);
        if (deltav[0]) {
          double dv2 = 0;
          for (int d = 0; d < D; ++d) dv2 += double(deltav[d][i]) * deltav[d][i];
          e += double(eps[i]) * (1 - eps[i]) * dv2;
        }
        return 0.5 * m[i] * e;
      }
      case Etherm: return double(m[i]) * (eps ? 1 - eps[i] : Real(1)) * u[i];
      case TypeMass: return type[i] == type_of ? double(m[i]) : 0.0;
      case TypeEkin: return type[i] == type_of ? 0.5 * m[i] * v2(i) : 0.0;
      case PhaseEkin: {
        const bool dust = comp == 1;
        double s = 0;
        for (int d = 0; d < D; ++d) s += vphase(i, d, dust) * vphase(i, d, dust);
        return 0.5 * m[i] * (dust ? eps[i] : 1 - eps[i]) * s;
      }
      case DustMass: return double(m[i]) * eps[i];
      case Eps: return double(eps[i]);
      case Epot: {
        Real xi[D], acc[D];
        for (int d = 0; d < D; ++d) {
          xi[d] = x[d][i];
          acc[d] = 0;
        }
        return double(m[i]) * external_accel<D>(ext, xi, acc);
      }
      case EkinOut: return 0.5 * m[i] * double(vout[comp][i]) * vout[comp][i];
      case Emag: return 0.5 * m[i] * B2(i) / rho[i];
      case Epsi: return 0.5 * m[i] * double(psi[i]) * psi[i] / rho[i];
      case Magnetised: return B2(i) > 0 ? 1.0 : 0.0;
      case DivBRatio: {
        const double b = std::sqrt(B2(i));
        return b > 0 ? h[i] * std::fabs(divB[i]) / b : 0.0;
      }
      case Momentum: return double(m[i]) * v[comp][i];
      case MomentumScale: return m[i] * std::sqrt(v2(i));
      case AngularMomentum:
        if constexpr (D >= 2) return double(m[i]) * (double(x[0][i]) * v[1][i] - double(x[1][i]) * v[0][i]);
        return 0.0;
      case Density: return double(rho[i]);
      case Alpha: return double(alpha[i]);
    }
    return 0.0;
  }
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = value(i); }
};

// rlist = fac h (the radius of the next list).
struct ListRadius {
  const Real* h;
  Real* rlist;
  Real fac;
  MOTE_INLINE void operator()(std::size_t i) const { rlist[i] = fac * h[i]; }
};

}  // namespace mote::loops
