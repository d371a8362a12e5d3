// The SPMHD pair loop (PHYSICS.md section 6), run after the hydro force loop, which already holds
// the pressure and the viscosity with the fast magnetosonic speed as signal speed. Per particle a:
//   magnetic stress  dv_a/dt += sum_b m_b [M_a/(Omega_a rho_a^2) grad_a W_ab(h_a) + M_b/(Omega_b rho_b^2) grad_a W_ab(h_b)],
//                    M = B B - B^2/2 I (the -P I part of the stress is the hydro loop's);
//   tensile fix      dv_a/dt -= B_a sum_b m_b [B_a/(Omega_a rho_a^2) . grad W(h_a) + B_b/(Omega_b rho_b^2) . grad W(h_b)]
//                    (Borve, Omang & Trulsen 2001: B_a (div B)_a / rho_a in the symmetric form);
//   induction        dB_a/dt = -1/(Omega_a rho_a) sum_b m_b [v_ab (B_a . grad W_a) - B_a (v_ab . grad W_a)];
//   cleaning         dB_a/dt -= grad psi (symmetric form, conjugate to the difference-form div B),
//                    d(psi/c_h)/dt = -c_h div B - (psi/c_h) sigma c_h / h - (psi/c_h) div v / 2 (TPB2016);
//   resistivity      dB_a/dt += rho_a sum_b m_b alpha_ab v_sig,ab / rhobar_ab^2 (B_a - B_b) Fbar_ab, with
//                    the heating du_a/dt -= sum_b m_b alpha_ab v_sig,ab / (2 rhobar_ab^2) |B_ab|^2 Fbar_ab, so
//                    the magnetic plus thermal energy is conserved; v_sig = mean fast speed;
//   diagnostics      div B and curl B in the difference form, and the switch of the next
//                    evaluation, alpha_B = min(h |grad B| / |B|, alpha_max) (|grad B| the Frobenius
//                    norm of the difference-form gradient tensor).
// B, v and the accelerations are 3-vectors in every dimension: components beyond D are the
// out-of-plane ones (2.5D / 1.5D MHD), which move with the particle but do not move it.
#pragma once
#include <cmath>
#include <cstdint>

#include "mote/backends/build_config.hpp"
#include "mote/core/box.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/mhd/params.hpp"

namespace mote {

// Non-ideal electric field E = eta_O J + eta_H J x b - eta_A (J x b) x b (b = B/|B|); the
// parabolic (Ohmic, ambipolar) and Hall parts can be taken separately. The Joule heating
// (eta_O J^2 + eta_A |J x b|^2) / rho is returned in q (per unit volume, before the 1/rho).
MOTE_INLINE void nonideal_emf(const Real* J, const Real* B, Real eo, Real eh, Real ea, Real* E, Real& q) {
  const Real b2 = B[0] * B[0] + B[1] * B[1] + B[2] * B[2];
  const Real binv = b2 > 0 ? 1 / std::sqrt(b2) : Real(0);
  const Real b[3] = {B[0] * binv, B[1] * binv, B[2] * binv};
  const Real jxb[3] = {J[1] * b[2] - J[2] * b[1], J[2] * b[0] - J[0] * b[2], J[0] * b[1] - J[1] * b[0]};
  const Real jxbxb[3] = {jxb[1] * b[2] - jxb[2] * b[1], jxb[2] * b[0] - jxb[0] * b[2], jxb[0] * b[1] - jxb[1] * b[0]};
  for (int i = 0; i < 3; ++i) E[i] = eo * J[i] + eh * jxb[i] - ea * jxbxb[i];
  q = eo * (J[0] * J[0] + J[1] * J[1] + J[2] * J[2]) + ea * (jxb[0] * jxb[0] + jxb[1] * jxb[1] + jxb[2] * jxb[2]);
}

// A pair inside the larger of the two smoothing spheres: the unit separation r_hat (a 3-vector,
// zero beyond D) and the kernel gradients dW/dr at h_a and at h_b (zero outside each support).
struct PairGeometry {
  Real r, rh[3], Fa, Fb;
};
template <int D, class Kern>
MOTE_INLINE bool pair_geometry(const Real* const* x, const Box<D>& box, std::size_t a, std::size_t b, Real ha,
                               Real hainv, Real hb, Real hbinv, PairGeometry& g) {
  Real dx[D], r2 = 0;
  for (int d = 0; d < D; ++d) {
    dx[d] = box.wrap_dx(d, x[d][a] - x[d][b]);
    r2 += dx[d] * dx[d];
  }
  const Real hmax = ha > hb ? ha : hb;
  if (r2 >= Kern::radius * Kern::radius * hmax * hmax || r2 <= 0) return false;
  g.r = std::sqrt(r2);
  const Real rinv = 1 / g.r;
  for (int d = 0; d < 3; ++d) g.rh[d] = d < D ? dx[d] * rinv : Real(0);
  g.Fa = g.r < Kern::radius * ha ? Kern::grad(g.r, hainv) : Real(0);
  g.Fb = g.r < Kern::radius * hb ? Kern::grad(g.r, hbinv) : Real(0);
  return true;
}

// Current density J = curl B in the difference form, for the super-time-stepping substeps (in a
// full evaluation the MHD loop writes it); the non-ideal terms need J on both particles of a pair.
template <int D, class K>
struct CurlBFunctor {
  using Kern = KernelND<K, D>;
  const Real* x[D];
  const Real* B[3];
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* omega;
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  const std::int8_t* type = nullptr;
  LocalIndex ngas = 0;
  Real* J[3];

  MOTE_INLINE void operator()(std::size_t a) const {
    Real c[3] = {0, 0, 0};
    if (!type || type[a] == 1) {
      const Real ha = h[a], hainv = 1 / ha;
      std::uint64_t kbeg, kend;
      phase_range(off, nbr, a, type ? ngas : 0, true, kbeg, kend);
      for (std::uint64_t k = kbeg; k < kend; ++k) {
        const LocalIndex b = nbr[k];
        if (type && type[b] != 1) continue;
        PairGeometry g;  // gather: inside a's own support
        if (!pair_geometry<D, Kern>(x, box, a, b, ha, hainv, ha, hainv, g)) continue;
        const Real* rh = g.rh;
        const Real w = m[b] * g.Fa;
        const Real dB[3] = {B[0][a] - B[0][b], B[1][a] - B[1][b], B[2][a] - B[2][b]};
        c[0] += w * (dB[1] * rh[2] - dB[2] * rh[1]);
        c[1] += w * (dB[2] * rh[0] - dB[0] * rh[2]);
        c[2] += w * (dB[0] * rh[1] - dB[1] * rh[0]);
      }
      const Real f = 1 / (omega[a] * rho[a]);
      for (int i = 0; i < 3; ++i) c[i] *= f;
    }
    for (int i = 0; i < 3; ++i) J[i][a] = c[i];
  }
};

// The non-ideal terms alone, dB_a/dt = rho_a sum_b m_b [E_a/(Omega_a rho_a^2) F_a + E_b/(Omega_b rho_b^2) F_b] x r_hat
// (= -curl E in the symmetric form) and the heating du_a/dt = q_a / rho_a (q_a / ((1 - eps_a) rho_a)
// with one-fluid dust, whose u is the gas's alone); written (not added) to
// dB and dudt when `assign`, added otherwise. Used inside the MHD loop and alone in the
// super-time-stepping substeps (parabolic terms only).
template <int D, class K>
struct NonIdealFunctor {
  using Kern = KernelND<K, D>;
  const Real* x[D];
  const Real* B[3];
  const Real* J[3];
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* omega;
  const Real* eta[3];  // per particle eta_O, eta_H, eta_A
  bool ohm_ad = true, hall = true;
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  const std::int8_t* type = nullptr;
  LocalIndex ngas = 0;
  Real* dB[3];
  Real* dudt = nullptr;
  bool assign = false;
  const Real* eps = nullptr;  // one-fluid dust (any form): the heating is the gas's alone

  MOTE_INLINE void emf(std::size_t i, Real* E, Real& q) const {
    const Real Ji[3] = {J[0][i], J[1][i], J[2][i]}, Bi[3] = {B[0][i], B[1][i], B[2][i]};
    nonideal_emf(Ji, Bi, ohm_ad ? eta[0][i] : Real(0), hall ? eta[1][i] : Real(0), ohm_ad ? eta[2][i] : Real(0), E, q);
  }

  MOTE_INLINE void operator()(std::size_t a) const {
    Real s[3] = {0, 0, 0}, qa = 0;
    if (!type || type[a] == 1) {
      const Real ha = h[a], hainv = 1 / ha;
      Real Ea[3];
      emf(a, Ea, qa);
      const Real ra = 1 / (omega[a] * rho[a] * rho[a]);
      std::uint64_t kbeg, kend;
      phase_range(off, nbr, a, type ? ngas : 0, true, kbeg, kend);
      for (std::uint64_t k = kbeg; k < kend; ++k) {
        const LocalIndex b = nbr[k];
        if (type && type[b] != 1) continue;
        PairGeometry g;
        if (!pair_geometry<D, Kern>(x, box, a, b, ha, hainv, h[b], 1 / h[b], g)) continue;
        const Real* rh = g.rh;
        const Real Fa = g.Fa, Fb = g.Fb;
        Real Eb[3], qb;
        emf(b, Eb, qb);
        const Real rb = 1 / (omega[b] * rho[b] * rho[b]);
        Real Ebar[3];
        for (int i = 0; i < 3; ++i) Ebar[i] = m[b] * (Ea[i] * ra * Fa + Eb[i] * rb * Fb);
        s[0] += Ebar[1] * rh[2] - Ebar[2] * rh[1];
        s[1] += Ebar[2] * rh[0] - Ebar[0] * rh[2];
        s[2] += Ebar[0] * rh[1] - Ebar[1] * rh[0];
      }
      for (int i = 0; i < 3; ++i) s[i] *= rho[a];
      qa /= eps ? (1 - eps[a]) * rho[a] : rho[a];
    }
    for (int i = 0; i < 3; ++i) dB[i][a] = assign ? s[i] : dB[i][a] + s[i];
    if (dudt) dudt[a] = assign ? qa : dudt[a] + qa;
  }
};

template <int D, class K>
struct MhdForceFunctor {
  using Kern = KernelND<K, D>;
  const Real* x[D];
  const Real* v[3];   // predicted velocity; components >= D are the out-of-plane ones
  const Real* B[3];   // predicted field
  const Real* psi;    // predicted psi / c_h
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* omega;
  const Real* cfast;  // fast magnetosonic speed sqrt(c_s^2 + B^2/rho)
  const Real* divv;   // velocity divergence of this evaluation
  const Real* alpha_in;  // alpha_B of the previous evaluation (switch), or null (constant)
  const Real* rfac;   // per particle 1/(Omega rho^2) and 1/h, computed once per launch (no
  const Real* hinv;   // division per pair)
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  Real ch = 0;        // cleaning speed
  MhdParams p;
  const std::int8_t* type = nullptr;  // two-fluid: gas only (dust carries no field)
  LocalIndex ngas = 0;
  Real* acc[3];       // components < D: added to the hydro accelerations; >= D: written
  Real* dB[3];
  Real* dpsi;
  Real* divB;
  Real* curlB[3];
  Real* alpha_out;    // the switch for the next evaluation
  Real* dudt = nullptr;  // resistive heating added
  // one-fluid dust (any form): eps. The field's energy is the mixture's, u the gas's alone, so the
  // resistive heating per unit mass of gas is the mixture's over the gas fraction; then the
  // total energy is conserved (without, a fraction eps of it was lost).
  const Real* eps = nullptr;
  // full one fluid (null otherwise): the field is frozen into the gas (v_g = v - eps Delta v in the
  // induction equation) and the Lorentz force acts on the gas (Delta v gets -a_L / (1 - eps))
  const Real* deltav[D] = {};
  Real* ddeltav[D] = {};

  // The pair sums of one particle (what the scalar and the SIMD pair loops both produce).
  struct Sums {
    Real fm[3] = {0, 0, 0}, fdiv = 0, ind1[3] = {0, 0, 0}, ind2 = 0, divsum = 0, curl[3] = {0, 0, 0};
    Real grad[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, gpsi[3] = {0, 0, 0}, res[3] = {0, 0, 0}, du_res = 0;
  };

  MOTE_INLINE bool active(std::size_t a) const { return !type || type[a] == 1; }

  // A particle without a field (two-fluid dust): every output zero.
  MOTE_INLINE void zero(std::size_t a) const {
    for (int i = 0; i < 3; ++i) {
      if (i >= D) acc[i][a] = 0;
      dB[i][a] = 0;
      curlB[i][a] = 0;
    }
    dpsi[a] = 0;
    divB[a] = 0;
    alpha_out[a] = 0;
  }

  // Alone, after the hydro loop: the scalar pair loop (the SIMD path rides on the hydro loop,
  // HydroMhdForceFunctor).
  MOTE_INLINE void operator()(std::size_t a) const {
    if (!active(a)) return zero(a);
    Sums s;
    scalar_pairs(a, s);
    finish(a, s);
  }

  MOTE_INLINE void scalar_pairs(std::size_t a, Sums& s) const {
    const Real ha = h[a], hainv = hinv[a];
    const Real rhoa = rho[a], ra = rfac[a];
    Real Ba[3], va[3];
    for (int i = 0; i < 3; ++i) {
      Ba[i] = B[i][a];
      va[i] = v[i][a] - (i < D && deltav[0] ? eps[a] * deltav[i][a] : Real(0));
    }
    const Real B2a = Ba[0] * Ba[0] + Ba[1] * Ba[1] + Ba[2] * Ba[2];
    const Real psia = ch * psi[a];
    const Real alpha_a = alpha_in ? alpha_in[a] : p.alpha_B;
    const bool resist = p.resistivity != Resistivity::None;
    std::uint64_t kbeg, kend;
    phase_range(off, nbr, a, type ? ngas : 0, true, kbeg, kend);
    for (std::uint64_t k = kbeg; k < kend; ++k) {
      const LocalIndex b = nbr[k];
      if (type && type[b] != 1) continue;
      PairGeometry g;
      if (!pair_geometry<D, Kern>(x, box, a, b, ha, hainv, h[b], hinv[b], g)) continue;
      const Real* rh = g.rh;
      const Real Fa = g.Fa, Fb = g.Fb;
      const Real mb = m[b], rb = rfac[b];
      Real Bb[3], vab[3], dBab[3];
      for (int i = 0; i < 3; ++i) {
        Bb[i] = B[i][b];
        vab[i] = va[i] - (v[i][b] - (i < D && deltav[0] ? eps[b] * deltav[i][b] : Real(0)));
        dBab[i] = Ba[i] - Bb[i];
      }
      const Real B2b = Bb[0] * Bb[0] + Bb[1] * Bb[1] + Bb[2] * Bb[2];
      const Real Bar = Ba[0] * rh[0] + Ba[1] * rh[1] + Ba[2] * rh[2];
      const Real Bbr = Bb[0] * rh[0] + Bb[1] * rh[1] + Bb[2] * rh[2];
      const Real vabr = vab[0] * rh[0] + vab[1] * rh[1] + vab[2] * rh[2];
      const Real dBr = dBab[0] * rh[0] + dBab[1] * rh[1] + dBab[2] * rh[2];
      const Real wa = mb * ra * Fa, wb = mb * rb * Fb;
      for (int i = 0; i < 3; ++i) {
        s.fm[i] += (Ba[i] * Bar - Real(0.5) * B2a * rh[i]) * wa + (Bb[i] * Bbr - Real(0.5) * B2b * rh[i]) * wb;
        s.ind1[i] += mb * vab[i] * Bar * Fa;
        for (int j = 0; j < D; ++j) s.grad[i][j] += mb * dBab[i] * rh[j] * Fa;
      }
      s.fdiv += Bar * wa + Bbr * wb;
      s.ind2 += mb * vabr * Fa;
      s.divsum += mb * dBr * Fa;
      s.curl[0] += mb * Fa * (dBab[1] * rh[2] - dBab[2] * rh[1]);
      s.curl[1] += mb * Fa * (dBab[2] * rh[0] - dBab[0] * rh[2]);
      s.curl[2] += mb * Fa * (dBab[0] * rh[1] - dBab[1] * rh[0]);
      if (p.cleaning) {
        const Real gp = psia * wa + ch * psi[b] * wb;
        for (int i = 0; i < 3; ++i) s.gpsi[i] += gp * rh[i];
      }
      if (resist) {
        const Real alpha_b = alpha_in ? alpha_in[b] : p.alpha_B;
        const Real rhobar = Real(0.5) * (rhoa + rho[b]);
        const Real coef = mb * Real(0.5) * (alpha_a + alpha_b) * Real(0.5) * (cfast[a] + cfast[b]) *
                          Real(0.5) * (Fa + Fb) / (rhobar * rhobar);
        for (int i = 0; i < 3; ++i) s.res[i] += coef * dBab[i];
        s.du_res -= Real(0.5) * coef * (dBab[0] * dBab[0] + dBab[1] * dBab[1] + dBab[2] * dBab[2]);
      }
    }
  }

  MOTE_INLINE void finish(std::size_t a, const Sums& s) const {
    const Real ha = h[a], hainv = hinv[a], rhoa = rho[a];
    Real Ba[3];
    for (int i = 0; i < 3; ++i) Ba[i] = B[i][a];
    const Real f = 1 / (omega[a] * rhoa);
    for (int i = 0; i < 3; ++i) {
      const Real ai = s.fm[i] - (p.tensile_correction ? Ba[i] * s.fdiv : Real(0));
      if (i < D) {
        acc[i][a] += ai;
        if (ddeltav[0]) ddeltav[i][a] -= ai / (1 - eps[a]);
      } else {
        acc[i][a] = ai;
      }
      dB[i][a] = -f * (s.ind1[i] - Ba[i] * s.ind2) - rhoa * s.gpsi[i] + rhoa * s.res[i];
      curlB[i][a] = f * s.curl[i];
    }
    if (deltav[0]) {
      // Frozen into the gas, the field moves with v_g while the particle moves with v: along the
      // particle, dB/dt = curl(v_g x B) + (v . grad) B gains (eps Delta v . grad) B over the
      // gas-velocity terms above, with grad B = -f sum_b m_b (B_a - B_b) grad W_a (s.grad)
      for (int i = 0; i < 3; ++i) {
        Real adv = 0;
        for (int j = 0; j < D; ++j) adv += deltav[j][a] * s.grad[i][j];
        dB[i][a] -= eps[a] * f * adv;
      }
    }
    const Real div = -f * s.divsum;
    divB[a] = div;
    dpsi[a] = p.cleaning ? -ch * div - psi[a] * p.sigma * ch * hainv - Real(0.5) * psi[a] * divv[a] : Real(0);
    if (dudt) dudt[a] += eps ? s.du_res / (1 - eps[a]) : s.du_res;
    const bool resist = p.resistivity != Resistivity::None;
    if (p.resistivity == Resistivity::Switch) {
      Real g2 = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < D; ++j) g2 += s.grad[i][j] * s.grad[i][j];
      const Real gB = std::fabs(f) * std::sqrt(g2);
      const Real Bmag = std::sqrt(Ba[0] * Ba[0] + Ba[1] * Ba[1] + Ba[2] * Ba[2]);
      const Real al = Bmag > 0 ? ha * gB / Bmag : (gB > 0 ? p.alpha_B : Real(0));
      alpha_out[a] = al < p.alpha_B ? al : p.alpha_B;
    } else {
      alpha_out[a] = resist ? p.alpha_B : Real(0);
    }
  }

  // Packed neighbour record of the MHD terms (CPU SIMD path), read alongside the hydro record
  // (which holds x, v in the plane, m, 1/h, the fast speed and rho): 8 doubles per particle.
  enum Slot : int { sB = 0, spsi = 3, srf, salpha, svout, nslots = 8 };
  static constexpr int stride = nslots;
  const Real* rec = nullptr;

  MOTE_INLINE void pack(std::size_t a, Real* out) const {
    Real* r = out + a * stride;
    for (int i = 0; i < 3; ++i) r[sB + i] = B[i][a];
    r[spsi] = psi[a];
    r[srf] = rfac[a];
    r[salpha] = alpha_in ? alpha_in[a] : p.alpha_B;
    for (int i = 0; i < 2; ++i) r[svout + i] = D + i < 3 ? v[D + i][a] : Real(0);  // out of plane
  }
};

#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
// The MHD pair terms a SIMD vector of neighbours at a time, riding on the hydro SIMD loop
// (HydroForceFunctor::simd_pairs calls gather, pad, stash and chunk_pairs): the hydro loop supplies
// the separation, 1/r, m_b (zero outside both supports and in padding), F_a, F_b, v_b in the plane,
// the fast speed of the neighbours and 1/rhobar; lanes are summed in a fixed order (the same bits on
// every CPU backend and thread count). The terms run over each chunk of 32 neighbours after the
// hydro terms, in two passes (forces; induction and gradient), so that no pass holds more than
// about 15 vector accumulators: hydro and MHD in one pass held 30, more than the 32 registers of
// AVX-512 leave room for, and spilled. div B and curl B are read off the gradient tensor
// sum_b m_b (B_a - B_b) r_hat F_a (its trace and antisymmetric part).
template <int D, class K>
struct MhdPairLanes {
  using F = MhdForceFunctor<D, K>;
  static constexpr bool active = true;
  static constexpr int chunk = 32;  // the hydro loop's chunk
  const F& f;
  alignas(64) Real buf[F::nslots][chunk];
  alignas(64) Real g_rh[D][chunk], g_mb[chunk], g_mFa[chunk], g_Fa[chunk], g_Fb[chunk], g_rbi[chunk];
  Real Ba[3], va[3], B2a, psia, ra, cfa, alpha_a;
  bool resist;
  RealV fm[3], ind1[3], grad[3][D], gpsi[3], res[3], fdiv, ind2, du_res;

  MOTE_INLINE MhdPairLanes(const F& fn, std::size_t a) : f(fn) {
    const Real* r = f.rec + a * F::stride;
    for (int i = 0; i < 3; ++i) {
      Ba[i] = r[F::sB + i];
      va[i] = f.v[i][a];
    }
    B2a = Ba[0] * Ba[0] + Ba[1] * Ba[1] + Ba[2] * Ba[2];
    psia = f.ch * r[F::spsi];
    ra = r[F::srf];
    cfa = f.cfast[a];
    alpha_a = r[F::salpha];
    resist = f.p.resistivity != Resistivity::None;
    fdiv = ind2 = du_res = RealV(Real(0));
    for (int i = 0; i < 3; ++i) {
      fm[i] = ind1[i] = gpsi[i] = res[i] = RealV(Real(0));
      for (int j = 0; j < D; ++j) grad[i][j] = RealV(Real(0));
    }
  }
  MOTE_INLINE void gather(int k, std::size_t b) {
    const Real* r = f.rec + b * F::stride;
    for (int j = 0; j < F::nslots; ++j) buf[j][k] = r[j];
  }
#if defined(MOTE_HAVE_TRANSPOSE8)
  MOTE_INLINE void gather8(int k, const LocalIndex* b) {  // neighbours b[0..8) into lanes k .. k + 7
    static_assert(F::nslots == 8, "one 8x8 transpose per record");
    const Real* rb[8];
    for (int l = 0; l < 8; ++l) rb[l] = f.rec + static_cast<std::size_t>(b[l]) * F::stride;
    transpose8_rows(rb, F::nslots, &buf[0][k], chunk);
  }
#elif defined(MOTE_HAVE_TRANSPOSE4)
  MOTE_INLINE void gather4(int k, const LocalIndex* b) {  // neighbours b[0..4) into lanes k .. k + 3
    static_assert(F::nslots % 4 == 0 && F::nslots <= F::stride, "whole 4-slot blocks per record");
    const Real* rb[4];
    for (int l = 0; l < 4; ++l) rb[l] = f.rec + static_cast<std::size_t>(b[l]) * F::stride;
    transpose4_rows(rb, F::nslots, &buf[0][k], chunk);
  }
#endif
  MOTE_INLINE void pad(int k) {
    for (int j = 0; j < F::nslots; ++j) buf[j][k] = Real(1);
  }
  // The geometry of lanes k .. k + W of the chunk, from the hydro loop: r_hat, m_b (zero outside
  // both supports and in padding), m_b F_a, F_a, F_b and 1/rhobar.
  MOTE_INLINE void stash(int k, const RealV* dx, const RealV& rinv, const RealV& mb, const RealV& Fa, const RealV& Fb,
                         const RealV& rhobar_inv) {
    for (int d = 0; d < D; ++d) (dx[d] * rinv).copy_to(g_rh[d] + k, stdx::vector_aligned);
    mb.copy_to(g_mb + k, stdx::vector_aligned);
    (mb * Fa).copy_to(g_mFa + k, stdx::vector_aligned);
    Fa.copy_to(g_Fa + k, stdx::vector_aligned);
    Fb.copy_to(g_Fb + k, stdx::vector_aligned);
    rhobar_inv.copy_to(g_rbi + k, stdx::vector_aligned);
  }
  // The MHD terms of the chunk's npad lanes, in two passes that each keep only their own
  // accumulators live: the forces, the resistivity and its heating, then the induction and the
  // gradient tensor. Every accumulator still sums its lanes in neighbour order, with the
  // operations of a single pass. vb: the neighbours' in-plane velocities, cfb their fast speeds
  // (the hydro loop's buffer rows).
  MOTE_INLINE void chunk_pairs(int npad, const Real* const* vb, const Real* cfb) {
    for (int k = 0; k < npad; k += simd_width) forces(k, cfb);
    for (int k = 0; k < npad; k += simd_width) induction(k, vb);
  }
  MOTE_INLINE void forces(int k, const Real* cfbrow) {
    RealV rh[D];
    for (int d = 0; d < D; ++d) rh[d] = load_aligned(g_rh[d] + k);
    const RealV mb = load_aligned(g_mb + k);
    const RealV wa = ra * load_aligned(g_mFa + k), wb = mb * load_aligned(buf[F::srf] + k) * load_aligned(g_Fb + k);
    RealV Bb[3];
    for (int i = 0; i < 3; ++i) Bb[i] = load_aligned(buf[F::sB + i] + k);
    RealV B2b = Bb[0] * Bb[0], Bar = Ba[0] * rh[0], Bbr = Bb[0] * rh[0];
    for (int i = 1; i < 3; ++i) {
      B2b += Bb[i] * Bb[i];
      if (i < D) {
        Bar += Ba[i] * rh[i];
        Bbr += Bb[i] * rh[i];
      }
    }
    const RealV half_B2 = Real(0.5) * (B2a * wa + B2b * wb);
    const RealV Bar_wa = Bar * wa, Bbr_wb = Bbr * wb;
    for (int i = 0; i < 3; ++i) {
      fm[i] += Ba[i] * Bar_wa + Bb[i] * Bbr_wb;
      if (i < D) fm[i] -= half_B2 * rh[i];
    }
    fdiv += Bar_wa + Bbr_wb;
    if (f.p.cleaning) {
      const RealV gp = psia * wa + f.ch * load_aligned(buf[F::spsi] + k) * wb;
      for (int d = 0; d < D; ++d) gpsi[d] += gp * rh[d];
    }
    if (resist) {
      const RealV rhobar_inv = load_aligned(g_rbi + k);
      const RealV coef = mb * (Real(0.125) * (alpha_a + load_aligned(buf[F::salpha] + k))) *
                         (cfa + load_aligned(cfbrow + k)) * (load_aligned(g_Fa + k) + load_aligned(g_Fb + k)) *
                         (rhobar_inv * rhobar_inv);
      RealV dBab[3];
      for (int i = 0; i < 3; ++i) dBab[i] = Ba[i] - Bb[i];
      for (int i = 0; i < 3; ++i) res[i] += coef * dBab[i];
      du_res -= Real(0.5) * coef * (dBab[0] * dBab[0] + dBab[1] * dBab[1] + dBab[2] * dBab[2]);
    }
  }
  MOTE_INLINE void induction(int k, const Real* const* vbrow) {
    RealV rh[D];
    for (int d = 0; d < D; ++d) rh[d] = load_aligned(g_rh[d] + k);
    const RealV mFa = load_aligned(g_mFa + k);
    RealV vab[3], dBab[3];
    for (int i = 0; i < 3; ++i) {
      vab[i] = va[i] - load_aligned((i < D ? vbrow[i] : buf[F::svout + (i - D)]) + k);
      dBab[i] = Ba[i] - load_aligned(buf[F::sB + i] + k);
    }
    RealV Bar = Ba[0] * rh[0], vabr = vab[0] * rh[0];
    for (int i = 1; i < D; ++i) {
      Bar += Ba[i] * rh[i];
      vabr += vab[i] * rh[i];
    }
    const RealV mFa_Bar = mFa * Bar;
    for (int i = 0; i < 3; ++i) {
      ind1[i] += vab[i] * mFa_Bar;
      const RealV dBm = dBab[i] * mFa;
      for (int j = 0; j < D; ++j) grad[i][j] += dBm * rh[j];
    }
    ind2 += mFa * vabr;
  }
  MOTE_INLINE void reduce(typename F::Sums& s) const {
    for (int l = 0; l < simd_width; ++l) {
      for (int i = 0; i < 3; ++i) {
        s.fm[i] += fm[i][l];
        s.ind1[i] += ind1[i][l];
        s.gpsi[i] += gpsi[i][l];
        s.res[i] += res[i][l];
        for (int j = 0; j < D; ++j) s.grad[i][j] += grad[i][j][l];
      }
      s.fdiv += fdiv[l];
      s.ind2 += ind2[l];
      s.du_res += du_res[l];
    }
    // div B = trace, curl B = the antisymmetric part (components beyond D of r_hat are zero)
    auto gr = [&](int i, int j) { return j < D ? s.grad[i][j] : Real(0); };
    for (int i = 0; i < D; ++i) s.divsum += s.grad[i][i];
    s.curl[0] = gr(1, 2) - gr(2, 1);
    s.curl[1] = gr(2, 0) - gr(0, 2);
    s.curl[2] = gr(0, 1) - gr(1, 0);
  }
};

// Hydro and MHD forces in one SIMD pair loop (every dust form but the full one fluid): per
// particle, the hydro evaluation with the MHD lanes riding on it, then the MHD sums added.
template <int D, class K, DustTerms Dust>
struct HydroMhdForceFunctor {
  HydroForceFunctor<D, K, Dust> hydro;
  MhdForceFunctor<D, K> mhd;
  MOTE_INLINE void operator()(std::size_t a) const {
    if (!mhd.active(a)) {
      hydro(a);
      mhd.zero(a);
      return;
    }
    MhdPairLanes<D, K> lanes(mhd, a);
    hydro.run(a, lanes);
    typename MhdForceFunctor<D, K>::Sums s;
    lanes.reduce(s);
    mhd.finish(a, s);
  }
};
#endif

}  // namespace mote
