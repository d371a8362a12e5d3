// DUSTYBOX closed forms (Laibe & Price 2011 §3; PHYSICS.md §7): integrals of
// d|Dv|/dt = -K(|Dv|) |Dv| / rho_* for constant K (exponential), K0 |Dv|^a (separable power law)
// and Epstein-Kwok K0 sqrt(1 + alpha^2 Dv^2) (int du/(u sqrt(1+u^2)) = -asinh(1/u)).
#include "mote/exact/dustybox.hpp"

#include <cmath>
#include <stdexcept>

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

}  // namespace mote::exact
