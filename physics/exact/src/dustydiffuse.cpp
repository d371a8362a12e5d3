// Barenblatt solution for d eps/dt = div(eta eps grad eps) (porous medium, m = 2; Barenblatt 1952,
// with the time shift that matches the parabolic initial profile of Price & Laibe 2015 DUSTYDIFFUSE):
// eps = A T^(-alpha) - r^2/T, alpha = d/(d+2), T = B + 2(d+2) eta t.
#include "mote/exact/dustydiffuse.hpp"

#include <cmath>
#include <stdexcept>

namespace mote::exact {
namespace detail {

constexpr double pi_dd = 3.14159265358979323846;

struct Barenblatt {
  double A, T, alpha;
  int d;
};

Barenblatt barenblatt(const DustyDiffuse& p, double t) {
  if (!(p.eps0 > 0.0) || !(p.r_c > 0.0) || !(p.t_s >= 0.0) || !(p.cs > 0.0))
    throw std::domain_error("mote::exact: dustydiffuse needs eps0 > 0, r_c > 0, t_s >= 0, cs > 0");
  if (p.dim < 1 || p.dim > 3) throw std::domain_error("mote::exact: dustydiffuse needs dim 1, 2 or 3");
  if (!(t >= 0.0)) throw std::domain_error("mote::exact: dustydiffuse needs t >= 0");
  const int d = p.dim;
  const double alpha = double(d) / (d + 2);
  const double eta = p.t_s * p.cs * p.cs;
  const double B = p.r_c * p.r_c / p.eps0;
  return {p.eps0 * std::pow(B, alpha), B + 2.0 * (d + 2) * eta * t, alpha, d};
}

}  // namespace detail

double dustydiffuse_epsilon(const DustyDiffuse& p, double r, double t) {
  const detail::Barenblatt b = detail::barenblatt(p, t);
  const double e = b.A * std::pow(b.T, -b.alpha) - r * r / b.T;
  return e > 0.0 ? e : 0.0;
}

double dustydiffuse_support_radius(const DustyDiffuse& p, double t) {
  const detail::Barenblatt b = detail::barenblatt(p, t);
  return std::sqrt(b.A * std::pow(b.T, 1.0 - b.alpha));
}

double dustydiffuse_total(const DustyDiffuse& p, double t) {
  const detail::Barenblatt b = detail::barenblatt(p, t);
  const double R = std::sqrt(b.A * std::pow(b.T, 1.0 - b.alpha));
  const double omega = b.d == 1 ? 2.0 : (b.d == 2 ? 2.0 * detail::pi_dd : 4.0 * detail::pi_dd);
  return omega * b.A * std::pow(b.T, -b.alpha) * std::pow(R, b.d) * 2.0 / (b.d * (b.d + 2));
}

}  // namespace mote::exact
