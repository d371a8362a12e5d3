// DUSTYBOX closed forms (Laibe & Price 2011 §3; PHYSICS.md §7): integrals of
// d|Dv|/dt = -K(|Dv|) |Dv| / rho_* for constant K (exponential), K0 |Dv|^a (separable power law)
// and Epstein-Kwok K0 sqrt(1 + alpha^2 Dv^2) (int du/(u sqrt(1+u^2)) = -asinh(1/u)).
#include "mote/exact/dustybox.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace mote::exact {
namespace detail {

constexpr double pi = 3.14159265358979323846;

void check_dustybox(const DustyBox& b) {
  if (!(b.rho_g > 0.0) || !(b.rho_d > 0.0))
    throw std::domain_error("mote::exact: dustybox needs rho_g > 0 and rho_d > 0");
  switch (b.law) {
    case DragLaw::ConstantStoppingTime:
      if (!(b.t_s > 0.0)) throw std::domain_error("mote::exact: dustybox needs t_s > 0");
      break;
    case DragLaw::PowerLaw:
      if (!(b.exponent >= 0.0)) throw std::domain_error("mote::exact: dustybox power law needs a >= 0");
      [[fallthrough]];
    case DragLaw::ConstantK:
      if (!(b.K0 >= 0.0)) throw std::domain_error("mote::exact: dustybox needs K0 >= 0");
      break;
    case DragLaw::EpsteinKwok:
      if (!(b.K0 >= 0.0)) throw std::domain_error("mote::exact: dustybox needs K0 >= 0");
      if (!(b.cs > 0.0)) throw std::domain_error("mote::exact: dustybox Epstein-Kwok needs cs > 0");
      break;
  }
}

// 1/rho_* = 1/rho_g + 1/rho_d.
double inverse_reduced_density(const DustyBox& b) { return 1.0 / b.rho_g + 1.0 / b.rho_d; }

// alpha = sqrt(9 pi / 128) / cs (Kwok 1975 supersonic correction).
double kwok_alpha(const DustyBox& b) { return std::sqrt(9.0 * pi / 128.0) / b.cs; }

}  // namespace detail

double dustybox_drag_coefficient(const DustyBox& b, double abs_dv) {
  detail::check_dustybox(b);
  switch (b.law) {
    case DragLaw::ConstantK: return b.K0;
    case DragLaw::ConstantStoppingTime: return 1.0 / (b.t_s * detail::inverse_reduced_density(b));
    case DragLaw::PowerLaw: return b.K0 * std::pow(std::fabs(abs_dv), b.exponent);
    case DragLaw::EpsteinKwok: {
      const double u = detail::kwok_alpha(b) * abs_dv;
      return b.K0 * std::sqrt(1.0 + u * u);
    }
  }
  return 0.0;
}

double dustybox_barycentric_velocity(const DustyBox& b) {
  detail::check_dustybox(b);
  return (b.rho_g * b.v_g0 + b.rho_d * b.v_d0) / (b.rho_g + b.rho_d);
}

double dustybox_delta_v(const DustyBox& b, double t) {
  detail::check_dustybox(b);
  if (!(t >= 0.0)) throw std::domain_error("mote::exact: dustybox needs t >= 0");
  const double dv0 = b.v_d0 - b.v_g0;
  if (dv0 == 0.0 || t == 0.0) return dv0;
  const double rate = b.K0 * detail::inverse_reduced_density(b);  // K0/rho_*
  const double sign = dv0 > 0.0 ? 1.0 : -1.0;
  const double a0 = std::fabs(dv0);
  switch (b.law) {
    case DragLaw::ConstantK: return dv0 * std::exp(-rate * t);
    case DragLaw::ConstantStoppingTime: return dv0 * std::exp(-t / b.t_s);
    case DragLaw::PowerLaw: {
      const double a = b.exponent;
      const double x = rate * std::pow(a0, a) * t;  // rate of the linearised law times t
      // (1 + a x)^(-1/a) = exp(-log1p(a x)/a), which tends to exp(-x) as a -> 0.
      if (a == 0.0) return dv0 * std::exp(-x);
      return dv0 * std::exp(-std::log1p(a * x) / a);
    }
    case DragLaw::EpsteinKwok: {
      const double alpha = detail::kwok_alpha(b);
      const double arg = std::asinh(1.0 / (alpha * a0)) + rate * t;
      return sign / (alpha * std::sinh(arg));  // sinh overflow gives the correct limit 0
    }
  }
  return dv0;
}

DustyBoxState dustybox_state(const DustyBox& b, double t) {
  const double vbar = dustybox_barycentric_velocity(b);
  const double dv = dustybox_delta_v(b, t);
  const double rho = b.rho_g + b.rho_d;
  return {vbar - (b.rho_d / rho) * dv, vbar + (b.rho_g / rho) * dv, dv};
}

double dustybox_kinetic_energy(const DustyBox& b, double t) {
  const double vbar = dustybox_barycentric_velocity(b);
  const double dv = dustybox_delta_v(b, t);
  const double rho = b.rho_g + b.rho_d;
  const double rho_star = b.rho_g * b.rho_d / rho;
  return 0.5 * rho * vbar * vbar + 0.5 * rho_star * dv * dv;
}

namespace {

// dlnK/dln rho_g, dlnK/dln rho_d and dlnK/dln|Dv| of the box's drag law (dustybox.hpp).
struct DragExponents {
  double n_g = 0, n_d = 0, n_v = 0;
};
DragExponents drag_exponents(const DustyBox& b, double abs_dv) {
  const double rho = b.rho_g + b.rho_d;
  switch (b.law) {
    case DragLaw::ConstantK: return {};
    case DragLaw::ConstantStoppingTime: return {b.rho_d / rho, b.rho_g / rho, 0.0};
    case DragLaw::PowerLaw: return {0.0, 0.0, b.exponent};
    case DragLaw::EpsteinKwok: {
      const double u2 = std::pow(detail::kwok_alpha(b) * abs_dv, 2);
      return {1.0, 1.0, u2 / (1.0 + u2)};
    }
  }
  return {};
}

using ModeState = std::array<std::complex<double>, 4>;  // rho_g, v_g, rho_d, v_d

// d/dt of the mode's amplitudes on the background at time t, in the frame of the barycentre
// (moving at vbar: the mode's translation exp(-i k vbar t) is taken out and put back exactly).
ModeState mode_rates(const DustyBox& b, double vbar, double cs, double k, double t, const ModeState& y) {
  const std::complex<double> ik(0.0, k);
  DustyBoxState s = dustybox_state(b, t);
  s.v_g -= vbar;
  s.v_d -= vbar;
  const double K = dustybox_drag_coefficient(b, std::fabs(s.delta_v));
  const DragExponents n = drag_exponents(b, std::fabs(s.delta_v));
  const double F = K * s.delta_v;  // force density on the gas, minus that on the dust
  const std::complex<double> dF =
      K * (1.0 + n.n_v) * (y[3] - y[1]) + F * (n.n_g * y[0] / b.rho_g + n.n_d * y[2] / b.rho_d);
  return {-ik * (s.v_g * y[0] + b.rho_g * y[1]),
          -ik * (s.v_g * y[1] + cs * cs * y[0] / b.rho_g) + dF / b.rho_g - F * y[0] / (b.rho_g * b.rho_g),
          -ik * (s.v_d * y[2] + b.rho_d * y[3]),
          -ik * s.v_d * y[3] - dF / b.rho_d + F * y[2] / (b.rho_d * b.rho_d)};
}

}  // namespace

std::vector<DustyBoxMode> dustybox_mode(const DustyBox& b, double cs, double k, const DustyBoxMode& at0,
                                        const std::vector<double>& times) {
  detail::check_dustybox(b);
  if (!(cs > 0.0)) throw std::domain_error("mote::exact: dustybox mode needs cs > 0");
  if (!std::isfinite(k)) throw std::domain_error("mote::exact: dustybox mode needs a finite k");
  for (std::size_t i = 0; i < times.size(); ++i)
    if (!(times[i] >= (i ? times[i - 1] : 0.0)))
      throw std::domain_error("mote::exact: dustybox mode needs ascending times t >= 0");
  // the fastest rate of the system: advection and sound, and the drag on the lighter phase (its
  // largest value is at t = 0, where |Dv| is largest), and the density terms F / rho
  const DustyBoxState s0 = dustybox_state(b, 0.0);
  const double vbar = dustybox_barycentric_velocity(b);
  const double adv = std::fabs(k) * (std::max(std::fabs(s0.v_g - vbar), std::fabs(s0.v_d - vbar)) + cs);
  const double K0 = dustybox_drag_coefficient(b, std::fabs(s0.delta_v));
  const DragExponents n0 = drag_exponents(b, std::fabs(s0.delta_v));
  const double rho_min = std::min(b.rho_g, b.rho_d);
  const double drag = (K0 * (1.0 + n0.n_v) * 2.0 + K0 * std::fabs(s0.delta_v) * (2.0 + n0.n_g + n0.n_d)) / rho_min;
  const double rate = adv + drag;
  auto axpy = [](const ModeState& a, double c, const ModeState& d) {
    ModeState r;
    for (int i = 0; i < 4; ++i) r[i] = a[i] + c * d[i];
    return r;
  };
  // one integration through the times, each interval in its own equal steps
  ModeState y{at0.rho_g, at0.v_g, at0.rho_d, at0.v_d};
  std::vector<DustyBoxMode> out;
  out.reserve(times.size());
  double t_from = 0.0;
  for (const double t_to : times) {
    const double steps_needed = std::ceil(100.0 * rate * (t_to - t_from));
    if (!(steps_needed < 1e8)) throw std::domain_error("mote::exact: dustybox mode needs more than 1e8 steps");
    const long steps = std::max(1L, static_cast<long>(steps_needed));
    const double dt = (t_to - t_from) / static_cast<double>(steps);
    for (long i = 0; i < steps; ++i) {
      const double t0 = t_from + static_cast<double>(i) * dt;
      const ModeState k1 = mode_rates(b, vbar, cs, k, t0, y);
      const ModeState k2 = mode_rates(b, vbar, cs, k, t0 + 0.5 * dt, axpy(y, 0.5 * dt, k1));
      const ModeState k3 = mode_rates(b, vbar, cs, k, t0 + 0.5 * dt, axpy(y, 0.5 * dt, k2));
      const ModeState k4 = mode_rates(b, vbar, cs, k, t0 + dt, axpy(y, dt, k3));
      for (int j = 0; j < 4; ++j) y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    t_from = t_to;
    const std::complex<double> shift = std::polar(1.0, -k * vbar * t_to);
    out.push_back({y[0] * shift, y[1] * shift, y[2] * shift, y[3] * shift});
  }
  return out;
}

DustyBoxMode dustybox_mode(const DustyBox& b, double cs, double k, const DustyBoxMode& at0, double t) {
  if (!(t >= 0.0)) throw std::domain_error("mote::exact: dustybox mode needs t >= 0");
  return dustybox_mode(b, cs, k, at0, std::vector<double>{t}).front();
}

}  // namespace mote::exact
