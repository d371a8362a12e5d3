// Two-fluid drag (Laibe & Price 2012a, eqs. 38-40; PHYSICS.md section 2): dust as its own
// particles (type 7) coupled to gas particles (type 1) by a drag projected on the pair axis, with
// the double-hump kernel D = sigma_D q^2 f(q) at the gas particle's smoothing length and nu = d:
//   dv_a/dt = -nu sum_j m_j (v_aj . r_aj) r_aj D_aj / ((rho_a + rho_j) t_s,aj)
// so momentum and energy are conserved pairwise; the gas also gains the drag heating
// nu sum_j m_j (v_aj . r_aj)^2 D_aj / ((rho_a + rho_j) t_s,aj). Gather form.
//
// With an energy equation that rate, taken at the force evaluation's velocities v*, is exact only
// as dt / t_s -> 0 (at dt = 0.9 t_s it was 49 % off the energy the drag removed in a drag-dominated
// box). The heating is then integrated over the kicks instead, by the same functor's work pass. A
// pair's drag force, w m_a m_b (v*_ab . r) r with w = nu D / ((rho_a + rho_b) t_s), stays fixed
// over the two half kicks around its evaluation (the closing kick of this step and the opening
// kick of the next) while the velocities move linearly, v(t) = v1 + t a, v1 those after the
// closing kick. The kinetic energy the pair loses from t0 to t1 is then exactly
// int w m_a m_b (v*_ab . r)(v_ab(t) . r) dt, and that goes into the gas particle's u: per unit mass
//   q0_a = sum_b w m_b (v*_ab . r)(v1_ab . r),    q1_a = sum_b w m_b (v*_ab . r)(a_ab . r),
// and a kick of tau heats by tau (q0 -+ tau q1 / 2) (closing: -, opening: +). The work pass runs
// after the closing kick of v (work = true): it adds q0 to du/dt and writes q1 (0 on dust).
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "mote/core/box.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/dust/drag.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {

// The smallest pair stopping time of a particle without a pair of the other phase.
inline constexpr Real kNoStoppingTime = std::numeric_limits<Real>::max();

// Normalisation of the double-hump kernel, sigma_D = 1 / int q^2 f(q) dV_q (Simpson quadrature;
// PHYSICS.md quotes M4: 2, 70/(31 pi), 10/(9 pi) in 1D, 2D, 3D).
template <class K>
double double_hump_norm(int dim) {
  const int n = 20000;
  const double R = K::radius, dq = R / n;
  double s = 0;
  for (int k = 0; k <= n; ++k) {
    const double q = k * dq;
    double g = q * q * double(K::f(Real(q)));
    if (dim == 1) g *= 2;
    else if (dim == 2) g *= 2 * 3.14159265358979323846 * q;
    else g *= 4 * 3.14159265358979323846 * q * q;
    s += g * (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2));
  }
  return 1.0 / (s * dq / 3);
}

template <int D, class K>
struct TwoFluidDragFunctor {
  const Real* x[D];
  const Real* v[D];
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* cs;
  const std::int8_t* type;     // 1 gas, 7 dust
  LocalIndex ngas = 0;         // gas ordered first: the other phase is one part of each list
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  DustParams dust;
  Real sigma_d;                // double-hump normalisation for D dimensions
  Real* acc[D];                // added to (the work pass: read, the accelerations of the kicks)
  Real* dudt;                  // added to (gas only), may be null
  Real* tsmin;                 // smallest pair stopping time of a (drag time step; not the work pass)
  // CPU SIMD path: the force loop's packed records (HydroForceFunctor<D, K, None> layout), or null
  const Real* rec = nullptr;
  // the work pass (v: still the force evaluation's v*): the velocities after the closing kick, and q1
  bool work = false;
  const Real* v1[D] = {};
  Real* q1 = nullptr;

  // The laws whose stopping time the SIMD path evaluates (Stokes and the power law stay scalar).
  bool simd_law() const {
    return dust.drag == DragLaw::ConstantTs || dust.drag == DragLaw::ConstantK || dust.drag == DragLaw::Epstein;
  }

  // Drag couples the two phases only: whether b is of the other phase than a (gas_a: a is gas).
  // Where the phases are ordered a's range already is the other phase; the test stays for the rest.
  MOTE_INLINE bool other_phase(LocalIndex b, bool gas_a) const { return (type[b] == 1) != gas_a; }

  MOTE_INLINE void operator()(std::size_t a) const {
    const bool gas_a = type[a] == 1;
    if (work && !gas_a) {
      q1[a] = 0;
      return;
    }
    Real fa[D];
    for (int d = 0; d < D; ++d) fa[d] = 0;
    Real heat = 0, tmin = kNoStoppingTime, s0 = 0, s1 = 0;
#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
    if (rec && simd_law()) {
      std::uint64_t kb, ke;
      phase_range(off, nbr, a, ngas, !gas_a, kb, ke);
      if (work) {
        simd_pairs<true>(a, kb, ke, gas_a, fa, heat, tmin, s0, s1);
        dudt[a] += s0;
        q1[a] = s1;
        return;
      }
      simd_pairs<false>(a, kb, ke, gas_a, fa, heat, tmin, s0, s1);
      for (int d = 0; d < D; ++d) acc[d][a] += fa[d];
      if (dudt && gas_a) dudt[a] += heat;
      tsmin[a] = tmin;
      return;
    }
#endif
    const bool need_dv = dust.velocity_dependent_drag();  // else |v_a - v_b| is not needed
    // a gas particle's pairs all use its own h: hoist 1/h and h^-d
    Real hinv_a = 1 / h[a], hinvd_a = hinv_a;
    for (int d = 1; d < D; ++d) hinvd_a *= hinv_a;
    std::uint64_t kb, ke;
    phase_range(off, nbr, a, ngas, !gas_a, kb, ke);  // the other phase's part of the list
    for (std::uint64_t k = kb; k < ke; ++k) {
      const LocalIndex b = nbr[k];
      if (!other_phase(b, gas_a)) continue;
      const LocalIndex g = gas_a ? static_cast<LocalIndex>(a) : b;  // the pair's gas particle
      Real dx[D], r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = box.wrap_dx(d, x[d][a] - x[d][b]);
        r2 += dx[d] * dx[d];
      }
      Real hinv = hinv_a, hinvd = hinvd_a;
      if (!gas_a) {
        hinv = 1 / h[g];
        hinvd = hinv;
        for (int d = 1; d < D; ++d) hinvd *= hinv;
      }
      if (r2 * (hinv * hinv) >= K::radius * K::radius || r2 <= 0) continue;
      const Real r = std::sqrt(r2), rinv = 1 / r;
      const Real q = r * hinv;
      const Real Dk = sigma_d * hinvd * q * q * K::f(q);
      const Real rhog = rho[g], rhod = gas_a ? rho[b] : rho[a];
      const Real rhomix = rhog + rhod;
      Real vdotr = 0, dv2 = 0;
      for (int d = 0; d < D; ++d) {
        const Real dvd = v[d][a] - v[d][b];
        vdotr += dvd * dx[d];
        dv2 += dvd * dvd;
      }
      const Real ts = dust::stopping_time(dust, rhomix, rhod / rhomix, cs[g], need_dv ? std::sqrt(dv2) : Real(0));
      tmin = ts < tmin ? ts : tmin;
      vdotr *= rinv;
      const Real coef = Real(D) * m[b] * Dk / (rhomix * ts);
      if (work) {
        Real v1r = 0, ar = 0;
        for (int d = 0; d < D; ++d) {
          v1r += (v1[d][a] - v1[d][b]) * dx[d];
          ar += (acc[d][a] - acc[d][b]) * dx[d];
        }
        const Real c = coef * vdotr * rinv;
        s0 += c * v1r;
        s1 += c * ar;
        continue;
      }
      for (int d = 0; d < D; ++d) fa[d] -= coef * vdotr * dx[d] * rinv;
      if (gas_a) heat += coef * vdotr * vdotr;
    }
    if (work) {
      dudt[a] += s0;
      q1[a] = s1;
      return;
    }
    for (int d = 0; d < D; ++d) acc[d][a] += fa[d];
    if (dudt && gas_a) dudt[a] += heat;
    tsmin[a] = tmin;
  }

#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
  // The pair sums across neighbours of the other phase, from the packed records: neighbours are
  // gathered into short aligned buffers, the double-hump kernel, t_s and the projected drag are
  // evaluated a vector at a time (pairs outside the gas particle's support, and padding, get
  // m_b = 0), lanes are summed in a fixed order. Work: the work pass's sums q0 and q1 instead of the
  // force, heating and t_s (a gas), with the neighbours' v1 and a gathered from the arrays.
  template <bool Work>
  MOTE_INLINE void simd_pairs(std::size_t a, std::uint64_t kb, std::uint64_t ke, bool gas_a, Real* fa, Real& heat,
                              Real& tmin, Real& q0, Real& q1s) const {
    using Rec = HydroForceFunctor<D, K, DustTerms::None>;
    constexpr int S = Rec::stride, chunk = 32;
    // the neighbours' records in slot-major rows (only the slots read below are filled; the raw
    // mass row holds m_b for the other phase, 0 for the own phase and padding)
    alignas(64) Real buf[S][chunk];
    alignas(64) Real wbuf[Work ? 2 * D : 1][chunk];  // (work) v1_b then a_b, slot-major
    Real* const bhinv = buf[Rec::shinv];
    Real* const brho = buf[Rec::srho];
    Real* const bcs = buf[Rec::scs];
    const Real* ra = rec + a * S;
    const Real hinv_a = ra[Rec::shinv], rho_a = ra[Rec::srho], cs_a = ra[Rec::scs];
    const Real rad2 = K::radius * K::radius;
    RealV vfa[D], vheat(Real(0)), vtmin(std::numeric_limits<Real>::max()), vs0(Real(0)), vs1(Real(0));
    RealV xa[D], va[D], Lv[D], halfL[D], v1a[D], aa[D];
    for (int d = 0; d < D; ++d) {
      vfa[d] = RealV(Real(0));
      xa[d] = RealV(ra[Rec::sx + d]);
      va[d] = RealV(ra[Rec::sv + d]);
      if constexpr (Work) {
        v1a[d] = RealV(v1[d][a]);
        aa[d] = RealV(acc[d][a]);
      }
      Lv[d] = RealV(box.hi[d] - box.lo[d]);
      halfL[d] = Real(0.5) * Lv[d];
    }
    for (std::uint64_t k0 = kb; k0 < ke; k0 += chunk) {
      const int nk = static_cast<int>(ke - k0 < chunk ? ke - k0 : chunk);
      int k1 = 0;
#if defined(MOTE_HAVE_TRANSPOSE4)
      static_assert((Rec::smraw + 1 + 3) / 4 * 4 <= S, "the 4-slot blocks stay within a record");
      for (; k1 + 4 <= nk; k1 += 4) {  // four records at a time, transposed in registers
        const Real* rb[4];
        for (int l = 0; l < 4; ++l) rb[l] = rec + static_cast<std::size_t>(nbr[k0 + k1 + l]) * S;
        transpose4_rows(rb, Rec::smraw + 1, &buf[0][k1], chunk);
        for (int l = 0; l < 4; ++l)
          if (!other_phase(nbr[k0 + k1 + l], gas_a)) buf[Rec::smraw][k1 + l] = Real(0);
      }
#endif
      for (int k = k1; k < nk; ++k) {
        const LocalIndex b = nbr[k0 + k];
        const Real* rb = rec + static_cast<std::size_t>(b) * S;
        for (int d = 0; d < D; ++d) {
          buf[Rec::sx + d][k] = rb[Rec::sx + d];
          buf[Rec::sv + d][k] = rb[Rec::sv + d];
        }
        buf[Rec::smraw][k] = other_phase(b, gas_a) ? rb[Rec::smraw] : Real(0);
        bhinv[k] = rb[Rec::shinv];
        brho[k] = rb[Rec::srho];
        bcs[k] = rb[Rec::scs];
      }
      const int npad = (nk + simd_width - 1) / simd_width * simd_width;
      if constexpr (Work)
        for (int k = 0; k < npad; ++k) {
          const bool real = k < nk;
          const LocalIndex b = real ? nbr[k0 + k] : 0;
          for (int d = 0; d < D; ++d) {
            wbuf[d][k] = real ? v1[d][b] : Real(0);
            wbuf[D + d][k] = real ? acc[d][b] : Real(0);
          }
        }
      for (int k = nk; k < npad; ++k) {
        for (int d = 0; d < D; ++d) {
          buf[Rec::sx + d][k] = ra[Rec::sx + d];
          buf[Rec::sv + d][k] = 0;
        }
        buf[Rec::smraw][k] = 0;
        bhinv[k] = brho[k] = bcs[k] = Real(1);
      }
      for (int k = 0; k < npad; k += simd_width) {
        RealV dx[D], r2(Real(0)), vdotr(Real(0)), dv2(Real(0));
        for (int d = 0; d < D; ++d) {
          dx[d] = xa[d] - load_aligned(buf[Rec::sx + d] + k);
          if (box.periodic[d]) {
            stdx::where(dx[d] > halfL[d], dx[d]) -= Lv[d];
            stdx::where(dx[d] < -halfL[d], dx[d]) += Lv[d];
          }
          r2 += dx[d] * dx[d];
          const RealV dvd = va[d] - load_aligned(buf[Rec::sv + d] + k);
          vdotr += dvd * dx[d];
          dv2 += dvd * dvd;
        }
        const RealV hb = load_aligned(bhinv + k), rhob = load_aligned(brho + k), csb = load_aligned(bcs + k);
        const RealV hinv = gas_a ? RealV(hinv_a) : hb;  // the pair's gas particle sets the kernel
        RealV mb = load_aligned(buf[Rec::smraw] + k);
        const auto in = (r2 > Real(0)) && (r2 * (hinv * hinv) < rad2) && (mb > Real(0));
        stdx::where(!in, mb) = Real(0);
        stdx::where(!in, r2) = Real(1);
        const RealV r = stdx::sqrt(r2), rinv = Real(1) / r;
        const RealV q = r * hinv;
        RealV hd = hinv;
        for (int d = 1; d < D; ++d) hd *= hinv;
        const RealV Dk = sigma_d * hd * q * q * K::f(q);
        const RealV rhog = gas_a ? RealV(rho_a) : rhob, rhod = gas_a ? rhob : RealV(rho_a);
        const RealV csg = gas_a ? RealV(cs_a) : csb;
        const RealV rhomix = rhog + rhod;
        RealV ts;
        if (dust.drag == DragLaw::ConstantTs) {
          ts = RealV(dust.ts);
        } else if (dust.drag == DragLaw::ConstantK) {
          ts = rhog * rhod / (dust.K * rhomix);
        } else {  // Epstein, with the Kwok (1975) supersonic correction
          ts = dust.kwok ? dust::epstein_kwok_stopping_time(dust.grain_density, dust.grain_size, rhomix, csg, dv2)
                         : dust::epstein_stopping_time(dust.grain_density, dust.grain_size, rhomix, csg);
        }
        stdx::where(in, vtmin) = stdx::min(vtmin, ts);
        vdotr *= rinv;
        const RealV coef = Real(D) * mb * Dk / (rhomix * ts);
        if constexpr (Work) {
          RealV v1r(Real(0)), ar(Real(0));
          for (int d = 0; d < D; ++d) {
            v1r += (v1a[d] - load_aligned(wbuf[d] + k)) * dx[d];
            ar += (aa[d] - load_aligned(wbuf[D + d] + k)) * dx[d];
          }
          const RealV c = coef * vdotr * rinv;
          vs0 += c * v1r;
          vs1 += c * ar;
        } else {
          for (int d = 0; d < D; ++d) vfa[d] -= coef * vdotr * dx[d] * rinv;
          vheat += coef * vdotr * vdotr;
        }
      }
    }
    if constexpr (Work) {
      for (int l = 0; l < simd_width; ++l) {
        q0 += vs0[l];
        q1s += vs1[l];
      }
      return;
    }
    for (int l = 0; l < simd_width; ++l) {
      for (int d = 0; d < D; ++d) fa[d] += vfa[d][l];
      if (gas_a) heat += vheat[l];
      tmin = vtmin[l] < tmin ? vtmin[l] : tmin;
    }
  }
#endif
};

}  // namespace mote

namespace mote {

namespace detail {
// Largest eigenvalue of a symmetric D x D matrix given by its upper triangle
// (1D: a00; 2D: a00 a01 a11; 3D: a00 a01 a02 a11 a12 a22), closed form (Smith 1961 in 3D).
template <int D>
MOTE_INLINE Real max_eigenvalue(const Real* m) {
  if constexpr (D == 1) {
    return m[0];
  } else if constexpr (D == 2) {
    const Real h = Real(0.5) * (m[0] - m[2]);
    return Real(0.5) * (m[0] + m[2]) + std::sqrt(h * h + m[1] * m[1]);
  } else {
    const Real a00 = m[0], a01 = m[1], a02 = m[2], a11 = m[3], a12 = m[4], a22 = m[5];
    const Real p1 = a01 * a01 + a02 * a02 + a12 * a12;
    const Real q = (a00 + a11 + a22) / 3;
    if (p1 <= 0) return std::fmax(a00, std::fmax(a11, a22));
    const Real b00 = a00 - q, b11 = a11 - q, b22 = a22 - q;
    const Real p = std::sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2 * p1) / 6);
    const Real det = b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02);
    Real r = det / (2 * p * p * p);
    r = r < -1 ? Real(-1) : (r > 1 ? Real(1) : r);
    return q + 2 * p * std::cos(std::acos(r) / 3);
  }
}
}  // namespace detail

// Implicit two-fluid drag, applied as an operator over each half kick tau (PHYSICS.md section 2,
// in the spirit of Lorén-Aguilar & Bate 2014): every pair's explicit change is multiplied by
// phi(Lambda tau) = (1 - e^{-Lambda tau}) / (Lambda tau), with Lambda the larger of the two
// particles' relaxation rates (the largest eigenvalue of sum_b w_ab (m_a + m_b) r r^T). The
// factor is symmetric in the pair, so momentum is conserved pairwise; the relative velocity of a
// uniform mixture decays exactly as e^{-tau/t_s}; and no pair can overshoot, so any tau >> t_s is
// stable. Pass Rate computes Lambda_a, pass Update the new velocities, and pass Heat the gas's
// heating from the velocities before and after: a pair's drag changes the kinetic energy by
// -tau w f m_a m_b (v_ab . r)(vbar_ab . r), vbar the mean of the two, and exactly that goes into the
// gas particle's u, so the total energy is conserved to round-off at any tau. (The heating of a
// pair alone, (v_ab . r)^2 (1 - s/2), counted each pair as if it were the only one: with many
// neighbours at tau >> t_s the gas gained up to 1.75 times the energy the drag removed.)
template <int D, class K>
struct ImplicitDragFunctor {
  const Real* x[D];
  const Real* v[D];            // velocities before the drag operator
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* cs;
  const std::int8_t* type;
  LocalIndex ngas = 0;         // gas ordered first: the other phase is one part of each list
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  DustParams dust;
  Real sigma_d;
  Real tau;
  enum Pass : int { Rate, Update, Heat };
  Pass pass = Rate;            // Rate: write rate[a]; Update: write vnew; Heat: add to u (gas)
  Real* rate;                  // Lambda_a (written in pass Rate, read by the others)
  Real* vnew[D];               // written in pass Update, read in pass Heat
  Real* u;                     // gas energy, may be null
  Real* tsmin;

  // w_ab = nu D_ab / ((rho_a + rho_b) t_s): the explicit pair acceleration of a is -w m_b (v_ab.r) r
  MOTE_INLINE bool pair(std::size_t a, LocalIndex b, Real* rhat, Real& w, Real& vdotr, Real& ts) const {
    const bool gas_a = type[a] == 1;
    const LocalIndex g = gas_a ? static_cast<LocalIndex>(a) : b;
    const Real hg = h[g];
    Real r2 = 0;
    for (int d = 0; d < D; ++d) {
      rhat[d] = box.wrap_dx(d, x[d][a] - x[d][b]);
      r2 += rhat[d] * rhat[d];
    }
    const Real hinv = 1 / hg;
    if (r2 * (hinv * hinv) >= K::radius * K::radius || r2 <= 0) return false;
    const Real r = std::sqrt(r2), rinv = 1 / r, q = r * hinv;
    Real hinvd = hinv;
    for (int d = 1; d < D; ++d) hinvd *= hinv;
    const Real Dk = sigma_d * hinvd * q * q * K::f(q);
    const Real rhog = rho[g], rhod = gas_a ? rho[b] : rho[a], rhomix = rhog + rhod;
    Real dv2 = 0;
    vdotr = 0;
    for (int d = 0; d < D; ++d) {
      rhat[d] *= rinv;
      const Real dvd = v[d][a] - v[d][b];
      vdotr += dvd * rhat[d];
      dv2 += dvd * dvd;
    }
    ts = dust::stopping_time(dust, rhomix, rhod / rhomix, cs[g],
                             dust.velocity_dependent_drag() ? std::sqrt(dv2) : Real(0));
    w = Real(D) * Dk / (rhomix * ts);
    return true;
  }

  MOTE_INLINE static Real phi(Real x) { return x < Real(1e-6) ? 1 - Real(0.5) * x : (1 - std::exp(-x)) / x; }

  MOTE_INLINE void operator()(std::size_t a) const {
    const bool gas_a = type[a] == 1;
    if (pass == Heat && (!gas_a || !u)) return;
    const bool rate_pass = pass == Rate;
    Real mat[D * (D + 1) / 2] = {};
    Real dva[D] = {};
    Real heat = 0, tmin = kNoStoppingTime;
    std::uint64_t kb, ke;
    phase_range(off, nbr, a, ngas, !gas_a, kb, ke);
    for (std::uint64_t k = kb; k < ke; ++k) {
      const LocalIndex b = nbr[k];
      if ((type[b] == 1) == gas_a) continue;
      Real rhat[D], w, vdotr, ts;
      if (!pair(a, b, rhat, w, vdotr, ts)) continue;
      if (rate_pass) {
        const Real c = w * (m[a] + m[b]);
        int idx = 0;
        for (int i = 0; i < D; ++i)
          for (int j = i; j < D; ++j) mat[idx++] += c * rhat[i] * rhat[j];
        tmin = ts < tmin ? ts : tmin;
      } else {
        const Real lam = rate[a] > rate[b] ? rate[a] : rate[b];
        const Real f = phi(lam * tau);
        if (pass == Update) {
          const Real dv = -tau * w * m[b] * vdotr * f;
          for (int d = 0; d < D; ++d) dva[d] += dv * rhat[d];
        } else {
          Real vbar = 0;  // (v_ab + vnew_ab) . r / 2
          for (int d = 0; d < D; ++d) vbar += (v[d][a] - v[d][b] + vnew[d][a] - vnew[d][b]) * rhat[d];
          heat += tau * w * m[b] * f * vdotr * (Real(0.5) * vbar);
        }
      }
    }
    if (rate_pass) {
      rate[a] = detail::max_eigenvalue<D>(mat);
      tsmin[a] = tmin;
    } else if (pass == Update) {
      for (int d = 0; d < D; ++d) vnew[d][a] = v[d][a] + dva[d];
    } else {
      u[a] += heat;
    }
  }
};

}  // namespace mote
