// Density summation with the smoothing length found per particle by Newton-Raphson on
// g(h) = sum_b m_b W_ab(h) - m_a (hfact/h)^d = 0 with a bisection fallback, and the grad-h term
// Omega_a = 1 + h_a/(d rho_a) sum_b m_b dW_ab/dh (Springel & Hernquist 2002; Price 2012 sec. 2.7).
// Gather form: particle a writes only its own h, rho, Omega, div v.
#pragma once
#include <cmath>
#include <cstdint>

#include "mote/backends/build_config.hpp"
#include "mote/core/aligned.hpp"
#include "mote/core/box.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {

template <int D, class K>
struct DensityFunctor {
  using Kern = KernelND<K, D>;
  const Real* x[D];
  const Real* m;
  const Real* rlist;          // radius up to which the cached list of a is complete
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  Real hfact, tol;
  int maxit;
  Real* h;
  Real* rho;
  Real* omega;
  std::uint8_t* status;       // 0 converged, 1 list too short (rebuild), 2 no convergence
  const std::int8_t* type = nullptr;  // two-fluid: each phase sums over its own particles only
  LocalIndex ngas = 0;                 // two-fluid: gas ordered first (phase_range), 0: not ordered
  // optional copy of (x[0 .. D), m) as one 4-slot record per particle (xm + 4 b), read by the
  // AVX-512 gather eight records at a time (AVX2: four); null: the fields are gathered one by one
  const Real* xm = nullptr;
  // Whether the gather reads xm for these phases: the AVX-512 one for single-phase scenes, the
  // AVX2 one also for two-fluid where the phases are ordered (ngas > 0: each range then holds a's
  // own phase only, whose m_b the record has); no build without either.
  static bool reads_xm([[maybe_unused]] const std::int8_t* ty, [[maybe_unused]] LocalIndex ng) {
#if defined(MOTE_HAVE_TRANSPOSE8)
    return !ty;
#elif defined(MOTE_HAVE_TRANSPOSE4)
    return !ty || ng > 0;
#else
    return false;
#endif
  }

  // rho_a(h) = sum_b m_b W_ab(h) (self term included) and its h-derivative.
  MOTE_INLINE void sums(std::size_t a, Real ha, Real& rsum, Real& dsum) const {
    const Real hinv = 1 / ha;
    rsum = m[a] * Kern::w(0, hinv);
    dsum = m[a] * Kern::dwdh(0, hinv);
    const Real rmax2 = (Kern::radius * ha) * (Kern::radius * ha);
    std::uint64_t kb, ke;
    phase_range(off, nbr, a, type ? ngas : 0, !type || type[a] == 1, kb, ke);
    for (std::uint64_t k = kb; k < ke; ++k) {
      const LocalIndex b = nbr[k];
      Real r2 = 0;
      for (int d = 0; d < D; ++d) {
        const Real dx = box.wrap_dx(d, x[d][a] - x[d][b]);
        r2 += dx * dx;
      }
      if (r2 >= rmax2 || (type && type[b] != type[a])) continue;
      const Real r = std::sqrt(r2);
      rsum += m[b] * Kern::w(r, hinv);
      dsum += m[b] * Kern::dwdh(r, hinv);
    }
  }

#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
  // SIMD path: the separations r_ab and masses of a's list are gathered once per particle into a
  // per-thread aligned buffer (padding and the other phase get m = 0), so every h iteration is a
  // pure streaming pass over that buffer with the kernels evaluated across neighbours (pairs
  // beyond the support give W = 0 by construction). Lanes are summed in a fixed order, so every
  // CPU backend and thread count gets the same bits.
  struct Scratch {
    aligned_vector<Real> r, m;
  };
  static Scratch& scratch() {
    thread_local Scratch s;
    return s;
  }
  MOTE_INLINE int gather(std::size_t a, Scratch& sc) const {
    std::uint64_t k0, ke;
    phase_range(off, nbr, a, type ? ngas : 0, !type || type[a] == 1, k0, ke);
    const int nk = static_cast<int>(ke - k0);
    const int npad = (nk + simd_width - 1) / simd_width * simd_width;
    if (sc.r.size() < static_cast<std::size_t>(npad)) {
      sc.r.resize(2 * npad);
      sc.m.resize(2 * npad);
    }
    Real* rb = sc.r.data();
    Real* mb = sc.m.data();
    int k = 0;
#if defined(__AVX512F__) && !defined(MOTE_USE_FLOAT)
    // eight neighbours at a time, from the packed records transposed in registers (xm) or by
    // hardware gathers, with the same operations in the same order
    // as the scalar loop below (minimum image as Box::wrap_dx, r^2 by fused multiply-adds as GCC
    // contracts it), so both give the same bits; the scalar loop takes the tail and two-fluid
    if (!type) {
      static_assert(D + 1 <= 4, "x and m fill a 4-slot record");
      __m512d xa[D], L[D], halfL[D];
      for (int d = 0; d < D; ++d) {
        xa[d] = _mm512_set1_pd(x[d][a]);
        L[d] = _mm512_set1_pd(box.hi[d] - box.lo[d]);
        halfL[d] = _mm512_set1_pd(Real(0.5) * (box.hi[d] - box.lo[d]));
      }
      for (; k + 8 <= nk; k += 8) {
        const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(nbr + k0 + k));
        __m512d xb[4];
        if (xm) {
          const Real* rec[8];
          for (int l = 0; l < 8; ++l) rec[l] = xm + 4 * static_cast<std::size_t>(nbr[k0 + k + l]);
          transpose8x4(rec, xb);
        } else {
          for (int d = 0; d < D; ++d) xb[d] = _mm512_i32gather_pd(idx, x[d], 8);
          xb[D] = _mm512_i32gather_pd(idx, m, 8);
        }
        __m512d r2 = _mm512_setzero_pd();
        for (int d = 0; d < D; ++d) {
          __m512d dx = _mm512_sub_pd(xa[d], xb[d]);
          if (box.periodic[d]) {
            const __mmask8 up = _mm512_cmp_pd_mask(dx, halfL[d], _CMP_GT_OQ);
            const __mmask8 dn = _mm512_cmp_pd_mask(dx, _mm512_sub_pd(_mm512_setzero_pd(), halfL[d]), _CMP_LT_OQ);
            dx = _mm512_mask_sub_pd(dx, up, dx, L[d]);
            dx = _mm512_mask_add_pd(dx, dn, dx, L[d]);
          }
          r2 = d == 0 ? _mm512_mul_pd(dx, dx) : _mm512_fmadd_pd(dx, dx, r2);
        }
        _mm512_storeu_pd(rb + k, r2);
        _mm512_storeu_pd(mb + k, xb[D]);
      }
    }
#elif defined(MOTE_HAVE_TRANSPOSE4)
    // the same at four neighbours, from the packed records transposed in registers (two-fluid
    // too: reads_xm); the periodic wrap as blends of both shifted values, each chosen by a
    // compare of the unshifted separation (at most one holds), as in Box::wrap_dx
    if (xm && reads_xm(type, ngas)) {
      static_assert(D + 1 <= 4, "x and m fill a 4-slot record");
      __m256d xa[D], L[D], halfL[D], mhalfL[D];
      for (int d = 0; d < D; ++d) {
        xa[d] = _mm256_set1_pd(x[d][a]);
        L[d] = _mm256_set1_pd(box.hi[d] - box.lo[d]);
        halfL[d] = _mm256_set1_pd(Real(0.5) * (box.hi[d] - box.lo[d]));
        mhalfL[d] = _mm256_set1_pd(Real(-0.5) * (box.hi[d] - box.lo[d]));
      }
      for (; k + 4 <= nk; k += 4) {
        const Real* rec[4];
        for (int l = 0; l < 4; ++l) rec[l] = xm + 4 * static_cast<std::size_t>(nbr[k0 + k + l]);
        __m256d xb[4];
        transpose4x4(rec, 0, xb);
        __m256d r2 = _mm256_setzero_pd();
        for (int d = 0; d < D; ++d) {
          __m256d dx = _mm256_sub_pd(xa[d], xb[d]);
          if (box.periodic[d]) {
            const __m256d up = _mm256_cmp_pd(dx, halfL[d], _CMP_GT_OQ);
            const __m256d dn = _mm256_cmp_pd(dx, mhalfL[d], _CMP_LT_OQ);
            dx = _mm256_blendv_pd(_mm256_blendv_pd(dx, _mm256_add_pd(dx, L[d]), dn), _mm256_sub_pd(dx, L[d]), up);
          }
#if defined(__FMA__)
          r2 = d == 0 ? _mm256_mul_pd(dx, dx) : _mm256_fmadd_pd(dx, dx, r2);
#else
          r2 = d == 0 ? _mm256_mul_pd(dx, dx) : _mm256_add_pd(r2, _mm256_mul_pd(dx, dx));
#endif
        }
        _mm256_storeu_pd(rb + k, r2);
        _mm256_storeu_pd(mb + k, xb[D]);
      }
    }
#endif
    for (; k < nk; ++k) {
      const LocalIndex b = nbr[k0 + k];
      Real r2 = 0;
      for (int d = 0; d < D; ++d) {
        const Real dx = box.wrap_dx(d, x[d][a] - x[d][b]);
        r2 += dx * dx;
      }
      rb[k] = r2;
      mb[k] = (!type || type[b] == type[a]) ? m[b] : Real(0);
    }
    for (k = nk; k < npad; ++k) {
      rb[k] = 0;
      mb[k] = 0;
    }
    for (k = 0; k < npad; k += simd_width) stdx::sqrt(load_aligned(rb + k)).copy_to(rb + k, stdx::vector_aligned);
    return npad;
  }
  MOTE_INLINE void sums_cached(std::size_t a, const Scratch& sc, int npad, Real ha, Real& rsum, Real& dsum) const {
    const Real hinv = 1 / ha;
    rsum = m[a] * Kern::w(0, hinv);
    dsum = m[a] * Kern::dwdh(0, hinv);
    const Real* rb = sc.r.data();
    const Real* mb = sc.m.data();
    RealV racc(Real(0)), dacc(Real(0));
    for (int k = 0; k < npad; k += simd_width) {
      const RealV r = load_aligned(rb + k);
      const RealV mk = load_aligned(mb + k);
      racc += mk * Kern::wv(r, hinv);
      dacc += mk * Kern::dwdhv(r, hinv);
    }
    for (int l = 0; l < simd_width; ++l) {
      rsum += racc[l];
      dsum += dacc[l];
    }
  }
#endif

  MOTE_INLINE void operator()(std::size_t a) const {
    Real ha = h[a];
    Real lo = 0, hi = 0;  // bisection bracket (hi == 0: none yet)
    std::uint8_t st = 2;
    Real rsum = 0, dsum = 0;
#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
    Scratch& sc = scratch();
    const int npad = gather(a, sc);
#endif
    for (int it = 0; it < maxit; ++it) {
      if (Kern::radius * ha > rlist[a]) {
        st = 1;
        break;
      }
#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
      sums_cached(a, sc, npad, ha, rsum, dsum);
#else
      sums(a, ha, rsum, dsum);
#endif
      Real hd = hfact / ha;
      Real rho_h = m[a];
      for (int d = 0; d < D; ++d) rho_h *= hd;
      const Real g = rsum - rho_h;
      const Real gp = dsum + D * rho_h / ha;
      // converged when g is at the rounding level of the density sum itself (what single
      // precision reaches before a relative step of tol does)
      constexpr Real eps_real = sizeof(Real) == 4 ? Real(1.1920929e-7) : Real(2.220446049250313e-16);
      if (std::fabs(g) <= 64 * eps_real * rsum) {
        st = 0;
        break;
      }
      if (g > 0) hi = ha;  // too much mass inside: h too large
      else lo = ha;
      Real hnew = gp > 0 ? ha - g / gp : Real(-1);
      if (!(hnew > 0 && hnew >= lo && (hi == 0 || hnew <= hi))) {
        // Newton left the bracket: bisect, or expand/shrink until bracketed
        hnew = (hi > 0 && lo > 0) ? Real(0.5) * (lo + hi) : (hi == 0 ? ha * Real(1.25) : ha * Real(0.8));
      }
      if (std::fabs(hnew - ha) < tol * ha) {
        st = 0;
        break;
      }
      ha = hnew;
    }
    status[a] = st;
    h[a] = ha;
    if (st == 0) {
      rho[a] = rsum;
      omega[a] = 1 + ha * dsum / (D * rsum);
    }
  }
};

// Velocity divergence (and curl magnitude for D > 1) at the converged h:
// (div v)_a = -1/(Omega_a rho_a) sum_b m_b v_ab . grad_a W_ab(h_a).
template <int D, class K>
struct VelocityDerivsFunctor {
  using Kern = KernelND<K, D>;
  const Real* x[D];
  const Real* v[D];
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* omega;
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  Real* divv;
  Real* curlv;   // may be null
  const std::int8_t* type = nullptr;  // two-fluid: own phase only
  LocalIndex ngas = 0;                 // two-fluid: gas ordered first (phase_range)

  MOTE_INLINE void operator()(std::size_t a) const {
    const Real ha = h[a], hinv = 1 / ha;
    const Real rmax2 = (Kern::radius * ha) * (Kern::radius * ha);
    Real div = 0, c[3] = {0, 0, 0};
    std::uint64_t kb, ke;
    phase_range(off, nbr, a, type ? ngas : 0, !type || type[a] == 1, kb, ke);
    for (std::uint64_t k = kb; k < ke; ++k) {
      const LocalIndex b = nbr[k];
      Real dx[D], r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = box.wrap_dx(d, x[d][a] - x[d][b]);
        r2 += dx[d] * dx[d];
      }
      if (r2 >= rmax2 || r2 <= 0 || (type && type[b] != type[a])) continue;
      const Real r = std::sqrt(r2);
      const Real fr = m[b] * Kern::grad(r, hinv) / r;  // grad W = dx * fr / m_b
      Real dv[D];
      for (int d = 0; d < D; ++d) dv[d] = v[d][a] - v[d][b];
      for (int d = 0; d < D; ++d) div += dv[d] * dx[d] * fr;
      if constexpr (D == 2) c[2] += (dv[1] * dx[0] - dv[0] * dx[1]) * fr;
      if constexpr (D == 3) {
        c[0] += (dv[2] * dx[1] - dv[1] * dx[2]) * fr;
        c[1] += (dv[0] * dx[2] - dv[2] * dx[0]) * fr;
        c[2] += (dv[1] * dx[0] - dv[0] * dx[1]) * fr;
      }
    }
    const Real f = -1 / (omega[a] * rho[a]);
    divv[a] = f * div;
    if (curlv) curlv[a] = std::fabs(f) * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
};

}  // namespace mote
