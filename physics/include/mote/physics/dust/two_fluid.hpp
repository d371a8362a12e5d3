// Two-fluid drag (Laibe & Price 2012a, eqs. 38-40; PHYSICS.md section 2): dust as its own
// particles (type 7) coupled to gas particles (type 1) by a drag projected on the pair axis, with
// the double-hump kernel D = sigma_D q^2 f(q) at the gas particle's smoothing length and nu = d:
//   dv_a/dt = -nu sum_j m_j (v_aj . r_aj) r_aj D_aj / ((rho_a + rho_j) t_s,aj)
// so momentum and energy are conserved pairwise; the gas also gains the drag heating
// nu sum_j m_j (v_aj . r_aj)^2 D_aj / ((rho_a + rho_j) t_s,aj). Gather form.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "mote/core/box.hpp"
#include "mote/core/types.hpp"
#include "mote/physics/dust/drag.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {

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
  const std::uint64_t* off;
  const LocalIndex* nbr;
  Box<D> box;
  DustParams dust;
  Real sigma_d;                // double-hump normalisation for D dimensions
  Real* acc[D];                // added to
  Real* dudt;                  // added to (gas only), may be null
  Real* tsmin;                 // smallest pair stopping time of a (drag time step)

  MOTE_INLINE void operator()(std::size_t a) const {
    const bool gas_a = type[a] == 1;
    Real fa[D];
    for (int d = 0; d < D; ++d) fa[d] = 0;
    Real heat = 0, tmin = std::numeric_limits<Real>::max();
    for (std::uint64_t k = off[a]; k < off[a + 1]; ++k) {
      const LocalIndex b = nbr[k];
      if ((type[b] == 1) == gas_a) continue;  // drag couples the two phases only
      const LocalIndex g = gas_a ? static_cast<LocalIndex>(a) : b;  // the pair's gas particle
      const Real hg = h[g];
      Real dx[D], r2 = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = box.wrap_dx(d, x[d][a] - x[d][b]);
        r2 += dx[d] * dx[d];
      }
      const Real rmax = K::radius * hg;
      if (r2 >= rmax * rmax || r2 <= 0) continue;
      const Real r = std::sqrt(r2), rinv = 1 / r;
      const Real q = r / hg;
      Real hd = 1 / hg;
      Real hinvd = hd;
      for (int d = 1; d < D; ++d) hinvd *= hd;
      const Real Dk = sigma_d * hinvd * q * q * K::f(q);
      const Real rhog = rho[g], rhod = gas_a ? rho[b] : rho[a];
      const Real rhomix = rhog + rhod;
      Real vdotr = 0, dv2 = 0;
      for (int d = 0; d < D; ++d) {
        const Real dvd = v[d][a] - v[d][b];
        vdotr += dvd * dx[d];
        dv2 += dvd * dvd;
      }
      const Real ts = dust::stopping_time(dust, rhomix, rhod / rhomix, cs[g], std::sqrt(dv2));
      tmin = ts < tmin ? ts : tmin;
      vdotr *= rinv;
      const Real coef = Real(D) * m[b] * Dk / (rhomix * ts);
      for (int d = 0; d < D; ++d) fa[d] -= coef * vdotr * dx[d] * rinv;
      if (gas_a) heat += coef * vdotr * vdotr;
    }
    for (int d = 0; d < D; ++d) acc[d][a] += fa[d];
    if (dudt && gas_a) dudt[a] += heat;
    tsmin[a] = tmin;
  }
};

}  // namespace mote
