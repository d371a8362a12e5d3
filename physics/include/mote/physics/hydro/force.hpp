// The SPH hydrodynamic force and energy equation with grad-h terms (Price 2012, eqs. 30-37),
// artificial viscosity in the signal-velocity form (Monaghan 1997) applied to approaching pairs,
// artificial conductivity with v_sig = sqrt(|P_a - P_b|/rho_ab) (Price 2008), and the maximum
// signal speed for the Courant condition. Gather form: particle a writes only its own sums.
// Dust as one fluid (template parameter Dust): rho is the mixture density, P the gas pressure,
// the pdV work is divided by the gas fraction, and with the terminal-velocity approximation the
// pair also diffuses dust, eps or s = sqrt(eps rho) (Price & Laibe 2015; PHYSICS.md section 4).
#pragma once
#include <cmath>
#include <cstdint>

#include "mote/backends/build_config.hpp"
#include "mote/core/box.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {

namespace hydro {
// Signal speed of an approaching pair, v_sig = 1/2 (c_a + c_b - beta v_ab.r_ab) (PHYSICS.md 1.3).
template <class T, class U>
MOTE_INLINE T signal_speed(Real ca, const T& cb, Real beta, const U& vdotr) {
  return Real(0.5) * (ca + cb - beta * vdotr);
}
}  // namespace hydro

// A pair loop riding on the hydro SIMD loop (the MHD terms): gathers its own record slots of each
// neighbour alongside the hydro record, is handed the pair geometry the hydro loop has computed
// (stash, per SIMD vector) and evaluates its terms over each chunk of neighbours after the hydro
// terms (chunk_pairs), so the two sets of accumulators are not live in registers at once.
// NoPairExtra: nothing rides.
struct NoPairExtra {
  static constexpr bool active = false;
};

// What the force loop does for dust: nothing, the heavy-fluid (zeroth-order) one-fluid mixture,
// or the terminal-velocity approximation evolving eps or s = sqrt(eps rho).
// Full: the one-fluid formulation with the differential velocity Delta v (Laibe & Price 2014b).
enum class DustTerms { None, HeavyFluid, DiffuseEps, DiffuseSqrt, Full };

template <int D, class K, DustTerms Dust = DustTerms::None>
struct HydroForceFunctor {
  using Kern = KernelND<K, D>;
  static constexpr bool one_fluid = Dust != DustTerms::None;
  static constexpr bool diffuse = Dust == DustTerms::DiffuseEps || Dust == DustTerms::DiffuseSqrt;
  static constexpr bool full = Dust == DustTerms::Full;
  const Real* x[D];
  const Real* v[D];
  const Real* m;
  const Real* h;
  const Real* rho;
  const Real* omega;
  const Real* P;
  const Real* cs;
  const Real* u;       // null when u is not evolved (no conductivity then)
  const Real* alpha;   // per-particle viscosity parameter, null: constant alpha_const
  Real alpha_const;
  Real beta, alpha_u;
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  Real* acc[D];
  Real* dudt;          // null when u is not evolved
  Real* vsigmax;
  // div v_a = -1/(Omega_a rho_a) sum_b m_b v_ab . grad W(h_a), the pdV sum: written here when no
  // viscosity switch needs it before the force loop (null otherwise)
  Real* divv_out = nullptr;
  // two-fluid: the hydro force acts between gas particles only (dust is pressureless)
  const std::int8_t* type = nullptr;
  LocalIndex ngas = 0;  // two-fluid: gas ordered first, so a gas particle's gas neighbours are [off, split)
  // one-fluid dust (unused when Dust == None)
  const Real* eps = nullptr;     // dust fraction
  const Real* tstop = nullptr;   // stopping time
  const Real* sdust = nullptr;   // s = sqrt(eps rho) (DiffuseSqrt)
  const Real* divv = nullptr;    // velocity divergence (DiffuseSqrt: ds/dt has -s div v / 2)
  Real* ddust = nullptr;         // d eps/dt or ds/dt
  const Real* dv[D] = {};        // Full: Delta v = v_d - v_g
  Real* ddv[D] = {};             // Full: d Delta v/dt without the -Delta v/t_s decay

  MOTE_INLINE void operator()(std::size_t a) const {
    NoPairExtra none;
    run(a, none);
  }

  // The whole evaluation of particle a; xt's terms are summed in the same SIMD pair loop.
  // FromRecords: the pairs from the records one at a time (record_pairs; ForceFromRecords), a
  // kernel of its own on the device, so the array path's kernel keeps its registers.
  template <class X, bool FromRecords = false>
  MOTE_INLINE void run(std::size_t a, [[maybe_unused]] X& xt) const {
    const Real ha = h[a], hainv = 1 / ha;
    const Real pa = P[a] / (omega[a] * rho[a] * rho[a]);
    const Real ca = cs[a];
    const Real alpha_a = alpha ? alpha[a] : alpha_const;
    Real fa[D];
    for (int d = 0; d < D; ++d) fa[d] = 0;
    Real du_p = 0, du_diss = 0, vsig_a = ca;
    Real dd = 0, du_dust = 0;  // dust diffusion sums
    // diffusion coefficients: eps t_s (eps equation, energy) and t_s/rho (s equation)
    [[maybe_unused]] Real Da = 0, Dsa = 0;
    if constexpr (diffuse) {
      Da = eps[a] * tstop[a];
      Dsa = tstop[a] / rho[a];
    }
    // Full one fluid (LP2014b, PHYSICS.md section 3): sums of the eps, anisotropic-stress and
    // Delta v equations, and the pdV work on the gas velocity v_g = v - eps Delta v
    [[maybe_unused]] Real eps_a = 0, ca_f = 0, dva2 = 0, fstress[D] = {}, fdv[D] = {}, du_g = 0, du_e = 0;
    if constexpr (full) {
      eps_a = eps[a];
      ca_f = eps_a * (1 - eps_a) / (omega[a] * rho[a]);
      for (int d = 0; d < D; ++d) dva2 += dv[d][a] * dv[d][a];
    }
    const bool active = !type || type[a] == 1;
    std::uint64_t kbeg, kend;  // two-fluid: only the gas part of the list
    phase_range(off, nbr, a, type ? ngas : 0, true, kbeg, kend);
    if constexpr (FromRecords) {
      static_assert(!full, "the full one fluid has no record path");
      if (active) record_pairs(a, fa, du_p, du_diss, vsig_a, dd, du_dust);
    } else
#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
    if (!full && rec) {
      if (active) simd_pairs(a, fa, du_p, du_diss, vsig_a, dd, du_dust, xt);
    } else
#endif
    for (std::uint64_t k = kbeg; k < kend && active; ++k) {
      const LocalIndex b = nbr[k];
      if (type && type[b] != 1) continue;
      const Real hb = h[b];
      Real dx[D], r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = box.wrap_dx(d, x[d][a] - x[d][b]);
        r2 += dx[d] * dx[d];
      }
      const Real hmax = ha > hb ? ha : hb;
      if (r2 >= Kern::radius * Kern::radius * hmax * hmax || r2 <= 0) continue;
      const Real r = std::sqrt(r2);
      const Real rinv = 1 / r;
      const Real hbinv = 1 / hb;
      const Real Fa = r < Kern::radius * ha ? Kern::grad(r, hainv) : Real(0);
      const Real Fb = r < Kern::radius * hb ? Kern::grad(r, hbinv) : Real(0);
      Real vdotr = 0;
      for (int d = 0; d < D; ++d) vdotr += (v[d][a] - v[d][b]) * dx[d];
      vdotr *= rinv;
      const Real pb = P[b] / (omega[b] * rho[b] * rho[b]);
      const Real mb = m[b];
      // pressure: -m_b [P_a/(Omega_a rho_a^2) F_a + P_b/(Omega_b rho_b^2) F_b] r_hat
      Real fr = -mb * (pa * Fa + pb * Fb);
      du_p += mb * vdotr * Fa;
      const Real cb = cs[b];
      Real vs_dt = Real(0.5) * (ca + cb + beta * std::fabs(vdotr));
      Real vvisc = vdotr;  // the approach speed the viscosity sees: the gas's in the full one fluid
      if constexpr (full) {
        const Real eps_b = eps[b];
        const Real cb_f = eps_b * (1 - eps_b) / (omega[b] * rho[b]);
        Real dva_r = 0, dvb_r = 0, dvb2 = 0, vg_r = 0;
        for (int d = 0; d < D; ++d) {
          dva_r += dv[d][a] * dx[d];
          dvb_r += dv[d][b] * dx[d];
          dvb2 += dv[d][b] * dv[d][b];
          vg_r += (v[d][a] - v[d][b] - (eps_a * dv[d][a] - eps_b * dv[d][b])) * dx[d];
        }
        dva_r *= rinv;
        dvb_r *= rinv;
        vg_r *= rinv;
        // d eps_a/dt = -sum_b m_b [c_a Dv_a . grad W_a + c_b Dv_b . grad W_b], c = eps(1-eps)/(Omega rho)
        dd -= mb * (ca_f * dva_r * Fa + cb_f * dvb_r * Fb);
        // anisotropic stress: dv_a/dt -= sum_b m_b [c_a Dv_a (Dv_a . grad W_a) + c_b Dv_b (Dv_b . grad W_b)]
        for (int d = 0; d < D; ++d) fstress[d] -= mb * (ca_f * dv[d][a] * dva_r * Fa + cb_f * dv[d][b] * dvb_r * Fb);
        // Delta v: (1/rho_a) sum_b m_b [v_ab (Dv_a . grad W_a) + 1/2 ((1-2eps_a)Dv_a^2 - (1-2eps_b)Dv_b^2) grad W_a]
        const Real half_diff = Real(0.5) * ((1 - 2 * eps_a) * dva2 - (1 - 2 * eps_b) * dvb2);
        for (int d = 0; d < D; ++d)
          fdv[d] += mb * ((v[d][a] - v[d][b]) * dva_r * Fa + half_diff * Fa * dx[d] * rinv);
        du_g += mb * vg_r * Fa;
        if (u) du_e += mb * (u[a] - u[b]) * dva_r * Fa;
        // The viscosity is the gas's (Delta v feels it, so the dust does not): it acts on the gas's
        // approach speed, and its heating -1/2 visc v_g,ab . r_hat is then the work it takes from
        // the gas, never negative, and the total energy with the dust's is conserved.
        vvisc = vg_r;
        vs_dt += std::sqrt(dva2 + dvb2);
      }
      vsig_a = vs_dt > vsig_a ? vs_dt : vsig_a;
      const Real Fbar = Real(0.5) * (Fa + Fb);
      const Real rhobar = Real(0.5) * (rho[a] + rho[b]);
      if (vvisc < 0) {
        const Real alpha_ab = Real(0.5) * (alpha_a + (alpha ? alpha[b] : alpha_const));
        const Real vsig = hydro::signal_speed(ca, cb, beta, vvisc);
        const Real visc = mb * alpha_ab * vsig * vvisc * Fbar / rhobar;
        fr += visc;
        du_diss -= Real(0.5) * visc * vvisc;
      }
      if (u && alpha_u > 0) {
        const Real vsigu = std::sqrt(std::fabs(P[a] - P[b]) / rhobar);
        du_diss += mb * alpha_u * vsigu * (u[a] - u[b]) * Fbar / rhobar;
      }
      fr *= rinv;
      for (int d = 0; d < D; ++d) fa[d] += fr * dx[d];
      if constexpr (diffuse) {
        // Brookshaw-type second derivative: sum_b (m_b/rho_b) (A_a - A_b) (-2 F/r) ~ -2 lap A
        const Real Db = eps[b] * tstop[b];
        const Real grad2 = (P[a] - P[b]) * (-2 * Fbar * rinv) * mb / rho[b];
        // the eps pair term, also the energy's: d eps_a/dt = sum_b m_b/(rho_a rho_b) D_ab (P_a - P_b)(-2F/r)
        const Real deps_ab = Real(0.5) * (Da + Db) * grad2 / rho[a];
        if (u) du_dust += (u[a] - u[b]) * deps_ab;
        if constexpr (Dust == DustTerms::DiffuseEps) {
          dd += deps_ab;
        } else {
          // ds_a/dt += 1/2 sum_b (m_b s_b/rho_b) D'_ab (P_a - P_b)(-2F/r), D' = t_s/rho
          dd += Real(0.25) * sdust[b] * (Dsa + tstop[b] / rho[b]) * grad2;
        }
      }
    }
    finish(a, fa, du_p, du_diss, vsig_a, dd, du_dust, fstress, fdv, du_g, du_e, eps_a, dva2);
  }

  MOTE_INLINE void finish(std::size_t a, const Real* fa, Real du_p, Real du_diss, Real vsig_a, Real dd, Real du_dust,
                          [[maybe_unused]] const Real* fstress, [[maybe_unused]] const Real* fdv,
                          [[maybe_unused]] Real du_g, [[maybe_unused]] Real du_e, [[maybe_unused]] Real eps_a,
                          [[maybe_unused]] Real dva2) const {
    const Real pa = P[a] / (omega[a] * rho[a] * rho[a]);
    if constexpr (full) {
      // Delta v feels the gas-only force: -(rho/rho_g) times the pressure + viscous acceleration.
      // The Delta v sums and u's advection carry 1/(Omega_a rho_a), as the eps equation's and the
      // stress's do (c_a): with the same grad-h factor on both sides of each exchange the pair
      // terms conserve the total energy exactly, not only as Omega -> 1.
      const Real gas = 1 - eps_a, omrho = omega[a] * rho[a];
      for (int d = 0; d < D; ++d) ddv[d][a] = fdv[d] / omrho - fa[d] / gas;
      ddust[a] = dd;
      for (int d = 0; d < D; ++d) acc[d][a] = fa[d] + fstress[d];
      if (dudt) {
        // pdV on v_g, advection of u by eps Delta v, the drag heating eps Delta v^2 / t_s, and the
        // viscous and conductive sums over the gas fraction (see finish_rest)
        dudt[a] = P[a] / (omega[a] * rho[a] * rho[a] * gas) * du_g - eps_a / omrho * du_e + du_diss / gas +
                  eps_a * dva2 / tstop[a];
      }
      if (divv_out) divv_out[a] = -du_p / (omega[a] * rho[a]);
      vsigmax[a] = vsig_a;
    } else {
      finish_rest(a, fa, du_p, du_diss, vsig_a, dd, du_dust, pa);
    }
  }

  MOTE_INLINE void finish_rest(std::size_t a, const Real* fa, Real du_p, Real du_diss, Real vsig_a, Real dd,
                               Real du_dust, Real pa) const {
    for (int d = 0; d < D; ++d) acc[d][a] = fa[d];
    if (divv_out) divv_out[a] = -du_p / (omega[a] * rho[a]);
    if constexpr (one_fluid) {
      // pdV work on the gas: P_a/(Omega_a rho_a rho_g,a) sum_b m_b v_ab . grad W (rho_g = (1-eps) rho).
      // The viscosity takes kinetic energy from the mixture and u is the gas's alone, so its heating
      // (and the conductivity's exchange) is divided by the gas fraction too: then the mixture's
      // total energy sum m [v^2/2 + (1 - eps) u] is conserved (without, a fraction eps of the
      // viscous heating was lost).
      const Real gas = 1 - eps[a];
      if (dudt) dudt[a] = (pa * du_p + du_diss + (diffuse ? Real(0.5) * du_dust : Real(0))) / gas;
      if constexpr (Dust == DustTerms::DiffuseEps) ddust[a] = dd;
      if constexpr (Dust == DustTerms::DiffuseSqrt)
        ddust[a] = dd - Real(0.5) * sdust[a] * (divv_out ? divv_out[a] : divv[a]);
    } else {
      if (dudt) dudt[a] = pa * du_p + du_diss;
    }
    vsigmax[a] = vsig_a;
  }

  // Packed neighbour record (CPU SIMD path): what the pair loop reads of particle b, in one
  // contiguous record per particle, built once per force evaluation by pack(). Gathering from one
  // record instead of a dozen arrays keeps the neighbour data in a few cache lines per neighbour.
  enum Slot : int { sx = 0, sv = 3, sm = 6, shinv, spr, scs, srho, sP, su, salpha, sD, ss, sDs, nslots };
  static constexpr int stride = diffuse ? 20 : 16;  // doubles per record (a multiple of 4)
  static constexpr int smraw = diffuse ? 17 : 14;    // the mass itself (two-fluid drag reads it)
  static_assert(nslots - (diffuse ? 0 : 3) <= smraw && smraw < stride, "record layout");
  const Real* rec = nullptr;  // n * stride, or null: the array path

  // Particle a's own factors in the record paths' pair terms (record_pairs, simd_pairs): from
  // its record, and the diffusion coefficients eps t_s and t_s/rho.
  struct SelfFactors {
    Real hainv, pa, ca, Pa, rhoa, ua, alpha_a;
    Real Da = 0, Dsa = 0;
  };
  MOTE_INLINE SelfFactors self_factors(std::size_t a) const {
    const Real* ra = rec + a * stride;
    SelfFactors f{ra[shinv], ra[spr], ra[scs], ra[sP], ra[srho], ra[su], ra[salpha]};
    if constexpr (diffuse) {
      f.Da = eps[a] * tstop[a];
      f.Dsa = tstop[a] / rho[a];
    }
    return f;
  }

  // The record path one pair at a time (ForceFromRecords; the device's form of it, one thread
  // per particle, and no riding terms: the device runs the MHD terms in their own loop): the SIMD
  // path's arithmetic (the support tests on 1/h, the records' P/(Omega rho^2), 2/(rho_a + rho_b))
  // on one neighbour record after another, so a neighbour costs one contiguous record (16
  // doubles, 20 with diffusion) instead of a dozen scattered array reads, and no per-pair
  // divisions for 1/h_b or P_b/(Omega_b rho_b^2).
  MOTE_INLINE void record_pairs(std::size_t a, Real* fa, Real& du_p, Real& du_diss, Real& vsig_a, Real& dd,
                                Real& du_dust) const {
    const Real* ra = rec + a * stride;
    const auto [hainv, pa, ca, Pa, rhoa, ua, alpha_a, Da, Dsa] = self_factors(a);
    const Real rad2 = Kern::radius * Kern::radius;
    const bool cond = u && alpha_u > 0;
    Real xa[D], va[D];
    for (int d = 0; d < D; ++d) {
      xa[d] = ra[sx + d];
      va[d] = ra[sv + d];
    }
    std::uint64_t kbeg, kend;
    phase_range(off, nbr, a, type ? ngas : 0, true, kbeg, kend);
    for (std::uint64_t k = kbeg; k < kend; ++k) {
      const Real* rb = rec + static_cast<std::size_t>(nbr[k]) * stride;
      Real dx[D], r2 = 0, vdotr = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = box.wrap_dx(d, xa[d] - rb[sx + d]);
        r2 += dx[d] * dx[d];
        vdotr += (va[d] - rb[sv + d]) * dx[d];
      }
      const Real hbinv = rb[shinv];
      // in either support (the list is built with a skin), not the particle itself, and gas (the
      // records of dust particles carry m = 0)
      const Real mb = rb[sm];
      if (!(r2 > 0) || !(r2 * (hainv * hainv) < rad2 || r2 * (hbinv * hbinv) < rad2) || !(mb > 0)) continue;
      const Real r = std::sqrt(r2);
      const Real rinv = 1 / r;
      const Real rhob = rb[srho], Pb = rb[sP];
      const Real Fa = Kern::gradv(r, hainv);
      const Real Fb = Kern::gradvh(r, hbinv);
      vdotr *= rinv;
      Real fr = -mb * (pa * Fa + rb[spr] * Fb);
      du_p += mb * vdotr * Fa;
      const Real cb = rb[scs];
      const Real vs_dt = Real(0.5) * (ca + cb + beta * std::fabs(vdotr));
      vsig_a = vs_dt > vsig_a ? vs_dt : vsig_a;
      const Real Fbar = Real(0.5) * (Fa + Fb);
      const Real rhobar_inv = Real(2) / (rhoa + rhob);
      if (vdotr < 0) {
        const Real alpha_ab = Real(0.5) * (alpha_a + rb[salpha]);
        const Real visc = mb * alpha_ab * hydro::signal_speed(ca, cb, beta, vdotr) * vdotr * Fbar * rhobar_inv;
        fr += visc;
        du_diss -= Real(0.5) * visc * vdotr;
      }
      if (cond) {
        const Real vsigu = std::sqrt(std::fabs(Pa - Pb) * rhobar_inv);
        du_diss += mb * alpha_u * vsigu * (ua - rb[su]) * Fbar * rhobar_inv;
      }
      fr *= rinv;
      for (int d = 0; d < D; ++d) fa[d] += fr * dx[d];
      if constexpr (diffuse) {
        const Real grad2 = (Pa - Pb) * (Real(-2) * Fbar * rinv) * mb / rhob;
        const Real deps_ab = Real(0.5) * (Da + rb[sD]) * grad2 / rhoa;
        if (u) du_dust += (ua - rb[su]) * deps_ab;
        if constexpr (Dust == DustTerms::DiffuseEps) {
          dd += deps_ab;
        } else {
          dd += Real(0.25) * (rb[ss] * Dsa + rb[sDs]) * grad2;
        }
      }
    }
  }

  // Fills the record of particle a (x, v and the per-particle factors of the pair terms).
  MOTE_INLINE void pack(std::size_t a, Real* out) const {
    Real* r = out + a * stride;
    for (int d = 0; d < 3; ++d) {
      r[sx + d] = d < D ? x[d][a] : Real(0);
      r[sv + d] = d < D ? v[d][a] : Real(0);
    }
    // two-fluid: only gas particles exert the hydro force (dust records carry m = 0)
    r[sm] = (!type || type[a] == 1) ? m[a] : Real(0);
    r[smraw] = m[a];
    r[shinv] = 1 / h[a];
    r[spr] = P[a] / (omega[a] * rho[a] * rho[a]);
    r[scs] = cs[a];
    r[srho] = rho[a];
    r[sP] = P[a];
    r[su] = u ? u[a] : Real(0);
    r[salpha] = alpha ? alpha[a] : alpha_const;
    if constexpr (diffuse) {
      r[sD] = eps[a] * tstop[a];
      r[ss] = Dust == DustTerms::DiffuseSqrt ? sdust[a] : Real(0);
      r[sDs] = r[ss] * tstop[a] / rho[a];
    }
  }

#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
  // The pair sums of every form but the full one fluid, across neighbours: the neighbour records
  // are gathered into short aligned buffers, the pair terms are evaluated a SIMD vector at a time
  // (pairs outside both supports, and padding, get m_b = 0), and the lanes are summed in a fixed
  // order, so every CPU backend and thread count gets the same bits.
  template <class X>
  MOTE_INLINE void simd_pairs(std::size_t a, Real* fa, Real& du_p, Real& du_diss, Real& vsig_a, Real& dd,
                              Real& du_dust, [[maybe_unused]] X& xt) const {
    constexpr int chunk = 32;
    constexpr int nbuf = diffuse ? nslots : nslots - 3;
    alignas(64) Real buf[nbuf][chunk];
    const Real* ra = rec + a * stride;
    const auto [hainv, pa, ca, Pa, rhoa, ua, alpha_a, Da, Dsa] = self_factors(a);
    const Real rad2 = Kern::radius * Kern::radius;
    const bool cond = u && alpha_u > 0;
    RealV vfa[D], vdup(Real(0)), vdiss(Real(0)), vvsig(ca), vdd(Real(0)), vdudust(Real(0));
    for (int d = 0; d < D; ++d) vfa[d] = RealV(Real(0));
    RealV xa[D], va[D], Lv[D], halfL[D];
    for (int d = 0; d < D; ++d) {
      xa[d] = RealV(ra[sx + d]);
      va[d] = RealV(ra[sv + d]);
      Lv[d] = RealV(box.hi[d] - box.lo[d]);
      halfL[d] = Real(0.5) * Lv[d];
    }
    std::uint64_t kbeg, kend;
    phase_range(off, nbr, a, type ? ngas : 0, true, kbeg, kend);
    for (std::uint64_t k0 = kbeg; k0 < kend; k0 += chunk) {
      const int nk = static_cast<int>(kend - k0 < chunk ? kend - k0 : chunk);
      int k1 = 0;
#if defined(MOTE_HAVE_TRANSPOSE8)
      for (; k1 + 8 <= nk; k1 += 8) {  // eight records at a time, transposed in registers
        const Real* rb[8];
        for (int l = 0; l < 8; ++l) rb[l] = rec + static_cast<std::size_t>(nbr[k0 + k1 + l]) * stride;
        for (int j0 = 0; j0 < nbuf; j0 += 8) {
          const Real* rj[8];
          for (int l = 0; l < 8; ++l) rj[l] = rb[l] + j0;
          transpose8_rows(rj, nbuf - j0 < 8 ? nbuf - j0 : 8, &buf[j0][k1], chunk);
        }
        if constexpr (X::active) xt.gather8(k1, nbr + k0 + k1);
      }
#elif defined(MOTE_HAVE_TRANSPOSE4)
      static_assert((nbuf + 3) / 4 * 4 <= stride, "the 4-slot blocks stay within a record");
      for (; k1 + 4 <= nk; k1 += 4) {  // four records at a time, transposed in registers
        const Real* rb[4];
        for (int l = 0; l < 4; ++l) rb[l] = rec + static_cast<std::size_t>(nbr[k0 + k1 + l]) * stride;
        transpose4_rows(rb, nbuf, &buf[0][k1], chunk);
        if constexpr (X::active) xt.gather4(k1, nbr + k0 + k1);
      }
#endif
      for (int k = k1; k < nk; ++k) {
        const Real* rb = rec + static_cast<std::size_t>(nbr[k0 + k]) * stride;
        for (int j = 0; j < nbuf; ++j) buf[j][k] = rb[j];
        if constexpr (X::active) xt.gather(k, nbr[k0 + k]);
      }
      const int npad = (nk + simd_width - 1) / simd_width * simd_width;
      for (int k = nk; k < npad; ++k) {
        for (int j = 0; j < nbuf; ++j) buf[j][k] = Real(1);
        buf[sm][k] = 0;
        if constexpr (X::active) xt.pad(k);
      }
      for (int k = 0; k < npad; k += simd_width) {
        RealV dxv[D], r2(Real(0)), vdotr(Real(0));
        for (int d = 0; d < D; ++d) {
          dxv[d] = xa[d] - load_aligned(buf[sx + d] + k);
          if (box.periodic[d]) {
            stdx::where(dxv[d] > halfL[d], dxv[d]) -= Lv[d];
            stdx::where(dxv[d] < -halfL[d], dxv[d]) += Lv[d];
          }
          r2 += dxv[d] * dxv[d];
          vdotr += (va[d] - load_aligned(buf[sv + d] + k)) * dxv[d];
        }
        const RealV hbinv = load_aligned(buf[shinv] + k);
        // in either support (the list is built with a skin), and not the particle itself
        const auto in = (r2 > Real(0)) && ((r2 * (hainv * hainv) < rad2) || (r2 * (hbinv * hbinv) < rad2));
        RealV mb = load_aligned(buf[sm] + k);
        stdx::where(!in, mb) = Real(0);
        stdx::where(!in, r2) = Real(1);
        const RealV r = stdx::sqrt(r2);
        const RealV rinv = Real(1) / r;
        const RealV rhob = load_aligned(buf[srho] + k);
        const RealV Pb = load_aligned(buf[sP] + k);
        const RealV Fa = Kern::gradv(r, hainv);
        const RealV Fb = Kern::gradvh(r, hbinv);
        vdotr *= rinv;
        RealV fr = -mb * (pa * Fa + load_aligned(buf[spr] + k) * Fb);
        vdup += mb * vdotr * Fa;
        const RealV cb = load_aligned(buf[scs] + k);
        const RealV vs_dt = Real(0.5) * (ca + cb + beta * stdx::abs(vdotr));
        stdx::where(mb > Real(0), vvsig) = stdx::max(vvsig, vs_dt);
        const RealV Fbar = Real(0.5) * (Fa + Fb);
        const RealV rhobar_inv = Real(2) / (rhoa + rhob);
        // viscosity on approaching pairs only: with vneg = min(v.r, 0) the term vanishes otherwise
        const RealV vneg = stdx::min(vdotr, RealV(Real(0)));
        const RealV alpha_ab = Real(0.5) * (alpha_a + load_aligned(buf[salpha] + k));
        const RealV visc = mb * alpha_ab * hydro::signal_speed(ca, cb, beta, vneg) * vneg * Fbar * rhobar_inv;
        fr += visc;
        vdiss -= Real(0.5) * visc * vneg;
        if (cond) {
          const RealV vsigu = stdx::sqrt(stdx::abs(Pa - Pb) * rhobar_inv);
          vdiss += mb * alpha_u * vsigu * (ua - load_aligned(buf[su] + k)) * Fbar * rhobar_inv;
        }
        fr *= rinv;
        for (int d = 0; d < D; ++d) vfa[d] += fr * dxv[d];
        if constexpr (X::active) xt.stash(k, dxv, rinv, mb, Fa, Fb, rhobar_inv);
        if constexpr (diffuse) {
          const RealV grad2 = (Pa - Pb) * (Real(-2) * Fbar * rinv) * mb / rhob;
          const RealV deps_ab = Real(0.5) * (Da + load_aligned(buf[sD] + k)) * grad2 / rhoa;
          if (u) vdudust += (ua - load_aligned(buf[su] + k)) * deps_ab;
          if constexpr (Dust == DustTerms::DiffuseEps) {
            vdd += deps_ab;
          } else {
            // 1/4 s_b (D'_a + D'_b) grad2 with D' = t_s/rho: the record holds s_b and s_b D'_b
            vdd += Real(0.25) * (load_aligned(buf[ss] + k) * Dsa + load_aligned(buf[sDs] + k)) * grad2;
          }
        }
      }
      if constexpr (X::active) {  // the riding terms over the chunk, from the stashed geometry
        const Real* vb[D];
        for (int d = 0; d < D; ++d) vb[d] = buf[sv + d];
        xt.chunk_pairs(npad, vb, buf[scs]);
      }
    }
    for (int l = 0; l < simd_width; ++l) {
      for (int d = 0; d < D; ++d) fa[d] += vfa[d][l];
      du_p += vdup[l];
      du_diss += vdiss[l];
      vsig_a = vvsig[l] > vsig_a ? vvsig[l] : vsig_a;
      dd += vdd[l];
      du_dust += vdudust[l];
    }
  }
#endif
};

// The force loop's neighbour records as a loop of their own, one particle per call: the device
// packs them so (the CPU packs them in the host solver's own loop).
template <class F>
struct PackRecords {
  F fn;
  Real* out;
  MOTE_INLINE void operator()(std::size_t a) const { fn.pack(a, out); }
};

// The hydro force of every form but the full one fluid from fn.rec, the records PackRecords
// filled, one pair at a time (HydroForceFunctor::record_pairs): the device's record path
// (MOTE_DEVICE_FORCE_RECORDS=1); on the CPU the tests compare it with the array path.
template <class F>
struct ForceFromRecords {
  F fn;
  MOTE_INLINE void operator()(std::size_t a) const {
    NoPairExtra none;
    fn.template run<NoPairExtra, true>(a, none);
  }
};

}  // namespace mote
