// Sedov-Taylor similarity solution: the 1D/2D/3D (nu = 1, 2, 3) Euler equations reduced with
// lambda = r/R(t), R = A t^delta, delta = 2/(nu+2), v = Rdot f, rho = rho0 g, P = rho0 Rdot^2 h,
// integrated from the strong-shock values at lambda = 1 towards the centre; xi0 from
// E = delta^2 sigma_nu I xi0^{nu+2} (Sedov 1959; Kamm & Timmes 2007, standard case).
#include "mote/exact/sedov.hpp"

#include <cmath>
#include <stdexcept>

namespace mote::exact {
namespace detail {

// Similarity ODEs. With a = f - lambda and the chain rule d/dt = -(lambda delta/t) d/dlambda,
//   continuity:  a g' + g (f' + (nu-1) f/lambda) = 0
//   momentum:    (delta-1)/delta f + a f' + h'/g = 0
//   entropy:     a (h'/h - gamma g'/g) + 2 (delta-1)/delta = 0
// Solved for the derivatives; written in s = ln lambda with y = (f, ln g, ln h) so that the
// power-law behaviour at the centre (f ~ lambda/gamma, g ~ lambda^{nu/(gamma-1)}, h -> const)
// is smooth. The denominator a^2 - gamma h/g is the sonic condition; it stays negative here.
struct SedovOde {
  double gamma, nu, delta;
  void operator()(double s, const double y[3], double dy[3]) const {
    const double lam = std::exp(s);
    const double f = y[0];
    const double hg = std::exp(y[2] - y[1]);  // h/g
    const double a = f - lam;
    const double dm = (delta - 1.0) / delta;
    const double fp = (-dm * f * a + hg * (2.0 * dm + gamma * (nu - 1.0) * f / lam)) /
                      (a * a - gamma * hg);
    const double glog = -(fp + (nu - 1.0) * f / lam) / a;  // g'/g
    const double hlog = -2.0 * dm / a + gamma * glog;      // h'/h
    dy[0] = lam * fp;
    dy[1] = lam * glog;
    dy[2] = lam * hlog;
  }
};

constexpr double s_min = -20.0;  // deepest table point, lambda = e^-20 (usually stops earlier)
constexpr int n_steps = 20000;   // RK4 steps in s (ds = 1e-3)

// Area/volume factor sigma_nu: dV = sigma_nu r^{nu-1} dr (1D counts both sides of the origin).
inline double sigma(int nu) {
  constexpr double pi = 3.14159265358979323846;
  return nu == 1 ? 2.0 : (nu == 2 ? 2.0 * pi : 4.0 * pi);
}

inline double hermite(double y0, double y1, double d0, double d1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * h * d0 + (-2 * u3 + 3 * u2) * y1 +
         (u3 - u2) * h * d1;
}

}  // namespace detail

SedovSolution::SedovSolution(double gamma, int ndim, double energy, double rho0,
                             double ambient_pressure)
    : gamma_(gamma), energy_(energy), rho0_(rho0), ambient_pressure_(ambient_pressure),
      ndim_(ndim) {
  if (!(gamma > 1.0)) throw std::domain_error("mote::exact: Sedov solution needs gamma > 1");
  if (ndim < 1 || ndim > 3) throw std::domain_error("mote::exact: Sedov ndim must be 1, 2 or 3");
  if (!(energy > 0.0) || !(rho0 > 0.0) || !(ambient_pressure >= 0.0))
    throw std::domain_error("mote::exact: Sedov needs energy > 0, rho0 > 0, P0 >= 0");

  const double nu = ndim;
  const detail::SedovOde ode{gamma, nu, 2.0 / (nu + 2.0)};
  ds_ = -detail::s_min / detail::n_steps;
  const int nmax = detail::n_steps + 1;
  f_.reserve(nmax); lg_.reserve(nmax); lh_.reserve(nmax);
  df_.reserve(nmax); dlg_.reserve(nmax); dlh_.reserve(nmax);

  // Strong-shock (Rankine-Hugoniot, P0 -> 0) values at lambda = 1.
  double y[3] = {2.0 / (gamma + 1.0), std::log((gamma + 1.0) / (gamma - 1.0)),
                 std::log(2.0 / (gamma + 1.0))};
  double dy[3];
  const double h = -ds_;  // integrate towards the centre
  // Inward, the ODE has a growing spurious mode f ~ lambda^{1-nu} (a central source) on top
  // of the physical f ~ lambda/gamma, seeded by truncation/rounding (~1e-11 relative) and
  // growing relative to f as lambda^{-nu}. Stop once the physical branch has reached its power
  // law (d ln f/ds = 1 to 1e-10), and in any case at lambda = 10^{-4/nu} before the spurious
  // mode reaches ~1e-7; inside, the centre asymptotics f ~ lambda, g ~ lambda^{nu/(gamma-1)},
  // h = const take over (see profile()).
  const double s_stop = -4.0 / nu * std::log(10.0);
  for (int i = 0; i < nmax; ++i) {
    const double s = -i * ds_;
    ode(s, y, dy);
    const double dev = std::fabs(dy[0] / y[0] - 1.0);
    if (i > 0 && (s < s_stop || (s < -1.0 && dev < 1e-10))) break;
    f_.push_back(y[0]); lg_.push_back(y[1]); lh_.push_back(y[2]);
    df_.push_back(dy[0]); dlg_.push_back(dy[1]); dlh_.push_back(dy[2]);
    double k1[3], k2[3], k3[3], k4[3], yt[3];
    for (int c = 0; c < 3; ++c) { k1[c] = dy[c]; yt[c] = y[c] + 0.5 * h * k1[c]; }
    ode(s + 0.5 * h, yt, k2);
    for (int c = 0; c < 3; ++c) yt[c] = y[c] + 0.5 * h * k2[c];
    ode(s + 0.5 * h, yt, k3);
    for (int c = 0; c < 3; ++c) yt[c] = y[c] + h * k3[c];
    ode(s + h, yt, k4);
    for (int c = 0; c < 3; ++c) y[c] += h / 6.0 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
    if (!std::isfinite(y[0]) || !std::isfinite(y[1]) || !std::isfinite(y[2]))
      throw std::runtime_error("mote::exact: Sedov similarity integration failed");
  }
  if (f_.size() % 2 == 0) {  // odd node count for Simpson's rule
    f_.pop_back(); lg_.pop_back(); lh_.pop_back();
    df_.pop_back(); dlg_.pop_back(); dlh_.pop_back();
  }
  const int n = static_cast<int>(f_.size());

  // I = int_0^1 (g f^2/2 + h/(gamma-1)) lambda^{nu-1} dlambda = int (..) lambda^nu ds
  // (Simpson on the s grid) plus the analytic integral of the centre power laws.
  // The swept-up mass, int_0^1 g lambda^{nu-1} dlambda = 1/nu, checks the integration.
  double sum = 0.0, mass = 0.0;
  for (int i = 0; i < n; ++i) {
    const double lam_nu = std::exp(-i * ds_ * nu);
    const double g = std::exp(lg_[i]);
    const double w = (i == 0 || i == n - 1) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * (0.5 * g * f_[i] * f_[i] + std::exp(lh_[i]) / (gamma - 1.0)) * lam_nu;
    mass += w * g * lam_nu;
  }
  const double lam_c = std::exp(-(n - 1) * ds_);
  const double gc = std::exp(lg_[n - 1]), fc = f_[n - 1], hc = std::exp(lh_[n - 1]);
  const double g_exp = nu / (gamma - 1.0);
  energy_integral_ = sum * ds_ / 3.0 + std::pow(lam_c, nu) * (hc / ((gamma - 1.0) * nu) +
                                                              0.5 * gc * fc * fc / (g_exp + 2.0 + nu));
  mass = mass * ds_ / 3.0 + gc * std::pow(lam_c, nu) / (g_exp + nu);
  // Outside the standard case (e.g. a central vacuum for gamma > 7 in 3D, Kamm & Timmes 2007)
  // this integration does not apply.
  if (!(std::fabs(mass * nu - 1.0) < 1e-4) || !(energy_integral_ > 0.0))
    throw std::domain_error("mote::exact: Sedov parameters outside the standard (non-vacuum) case");
  // E = rho0 Rdot^2 R^nu sigma I with Rdot = delta R/t and R^{nu+2} = xi0^{nu+2} E t^2/rho0.
  const double delta = 2.0 / (nu + 2.0);
  xi0_ = std::pow(delta * delta * detail::sigma(ndim) * energy_integral_, -1.0 / (nu + 2.0));
}

double SedovSolution::shock_radius(double t) const {
  return xi0_ * std::pow(energy_ * t * t / rho0_, 1.0 / (ndim_ + 2.0));
}

double SedovSolution::shock_speed(double t) const {
  return 2.0 / (ndim_ + 2.0) * shock_radius(t) / t;
}

SedovProfile SedovSolution::profile(double lambda) const {
  if (lambda > 1.0) return {0.0, 0.0, 0.0};
  const int n = static_cast<int>(f_.size());
  const double s = lambda > 0.0 ? std::log(lambda) : -HUGE_VAL;
  const double pos = -s / ds_;
  if (pos >= n - 1) {  // inside the last node: centre power laws (see the constructor)
    const int i = n - 1;
    const double ratio = lambda / std::exp(-(n - 1) * ds_);
    return {f_[i] * ratio, std::exp(lg_[i]) * std::pow(ratio, ndim_ / (gamma_ - 1.0)),
            std::exp(lh_[i])};
  }
  const int i = static_cast<int>(pos);
  const double u = pos - i;  // fraction from node i (s_i) to node i+1 (s_i - ds)
  const double hs = -ds_;
  return {detail::hermite(f_[i], f_[i + 1], df_[i], df_[i + 1], hs, u),
          std::exp(detail::hermite(lg_[i], lg_[i + 1], dlg_[i], dlg_[i + 1], hs, u)),
          std::exp(detail::hermite(lh_[i], lh_[i + 1], dlh_[i], dlh_[i + 1], hs, u))};
}

State SedovSolution::sample(double r, double t) const {
  if (!(t > 0.0)) throw std::domain_error("mote::exact: Sedov sample needs t > 0");
  const double R = shock_radius(t);
  const double lambda = std::fabs(r) / R;
  if (lambda > 1.0) return {rho0_, 0.0, ambient_pressure_};
  const double rdot = shock_speed(t);
  const SedovProfile p = profile(lambda);
  return {rho0_ * p.g, rdot * p.f, rho0_ * rdot * rdot * p.h};
}

}  // namespace mote::exact
