// Exact Riemann solvers: gamma-law gas (Toro 2009, ch. 4, eqs 4.5-4.9 pressure function,
// 4.46-4.49 initial guesses, 4.50-4.63 star densities, wave speeds and fans) and isothermal gas
// (shock: rho_K w_K = rho_* w_*, w = v - S, with w_K = c sqrt(rho_*/rho_K); fan: v -+ c ln rho const).
// Star state from safeguarded Newton iteration: Newton steps that leave the bracket are bisected.
#include "mote/exact/riemann.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mote::exact {
namespace detail {

constexpr double rel_tol = 1e-12;
constexpr int max_iterations = 2000;

// Toro eqs 4.6-4.7: velocity change across the K wave as a function of the star pressure, and its
// derivative. pK may be zero (cold gas); then only the shock branch is reachable for p > 0.
struct PressureFunction {
  double rho, p, c, gamma;
  void eval(double ps, double& f, double& df) const {
    if (ps > p || p == 0.0) {  // shock (a cold state can only be shocked)
      const double a = 2.0 / ((gamma + 1.0) * rho);
      const double b = (gamma - 1.0) / (gamma + 1.0) * p;
      if (ps + b <= 0.0) {
        f = 0.0;
        df = HUGE_VAL;
        return;
      }
      const double q = std::sqrt(a / (ps + b));
      f = (ps - p) * q;
      df = q * (1.0 - 0.5 * (ps - p) / (b + ps));
    } else {  // rarefaction
      const double e = (gamma - 1.0) / (2.0 * gamma);
      const double ratio = ps / p;
      f = 2.0 * c / (gamma - 1.0) * (std::pow(ratio, e) - 1.0);
      df = ps > 0.0 ? std::pow(ratio, -(gamma + 1.0) / (2.0 * gamma)) / (rho * c) : HUGE_VAL;
    }
  }
};

// Isothermal analogue in y = ln rho_*: f = c z (fan) or 2 c sinh(z/2) (shock), z = y - ln rho_K.
inline void isothermal_function(double y, double y_k, double c, double& f, double& df) {
  const double z = y - y_k;
  if (z > 0.0) {
    f = 2.0 * c * std::sinh(0.5 * z);
    df = c * std::cosh(0.5 * z);
  } else {
    f = c * z;
    df = c;
  }
}

// Safeguarded Newton on a monotonically increasing g with g(lo) < 0 < g(hi).
template <class G>
double safeguarded_newton(G&& g, double x, double lo, double hi, double scale_floor, int& iters) {
  for (iters = 1; iters <= max_iterations; ++iters) {
    double gx, dgx;
    g(x, gx, dgx);
    if (gx == 0.0) return x;
    if (gx < 0.0) lo = x; else hi = x;
    double xn = x - gx / dgx;
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);  // also catches NaN / inf steps
    const double scale = std::max(0.5 * (std::fabs(x) + std::fabs(xn)), scale_floor);
    if (std::fabs(xn - x) <= rel_tol * scale || hi - lo <= rel_tol * scale) return xn;
    x = xn;
  }
  throw std::runtime_error("mote::exact: Riemann star-state iteration did not converge");
}

void check_state(const State& s, const char* side) {
  if (!(s.rho > 0.0) || !(s.P >= 0.0) || !std::isfinite(s.v))
    throw std::domain_error(std::string("mote::exact: unphysical ") + side + " Riemann state");
}

}  // namespace detail

RiemannSolution solve_riemann_adiabatic(State left, State right, double gamma, double x0) {
  if (!(gamma > 1.0)) throw std::domain_error("mote::exact: adiabatic Riemann solver needs gamma > 1");
  detail::check_state(left, "left");
  detail::check_state(right, "right");

  const double cl = std::sqrt(gamma * left.P / left.rho);
  const double cr = std::sqrt(gamma * right.P / right.rho);
  const detail::PressureFunction fl{left.rho, left.P, cl, gamma};
  const detail::PressureFunction fr{right.rho, right.P, cr, gamma};
  const double du = right.v - left.v;
  auto g = [&](double p, double& val, double& der) {
    double f1, d1, f2, d2;
    fl.eval(p, f1, d1);
    fr.eval(p, f2, d2);
    val = f1 + f2 + du;
    der = d1 + d2;
  };

  // Vacuum generation (Toro eq. 4.40, written so that cold states with P = 0 are covered):
  // the pressure function at p = 0 must be negative for a star state with p_* > 0 to exist.
  {
    double g0, dg0;
    g(0.0, g0, dg0);
    if (g0 >= 0.0)
      throw std::domain_error("mote::exact: Riemann data generate vacuum (not supported)");
  }

  // Initial guess: Toro's adaptive choice among PVRS, two-rarefaction and two-shock (4.46-4.49).
  const double pmin = std::min(left.P, right.P), pmax = std::max(left.P, right.P);
  double p0 = 0.5 * (left.P + right.P) - 0.125 * du * (left.rho + right.rho) * (cl + cr);
  p0 = std::max(p0, 0.0);
  if (!(pmax <= 2.0 * pmin && p0 >= pmin && p0 <= pmax)) {
    if (p0 < pmin && pmin > 0.0) {
      const double e = (gamma - 1.0) / (2.0 * gamma);
      const double num = cl + cr - 0.5 * (gamma - 1.0) * du;
      const double den = cl / std::pow(left.P, e) + cr / std::pow(right.P, e);
      p0 = std::pow(num / den, 1.0 / e);
    } else {
      const double ql = std::sqrt(2.0 / ((gamma + 1.0) * left.rho) /
                                  (p0 + (gamma - 1.0) / (gamma + 1.0) * left.P));
      const double qr = std::sqrt(2.0 / ((gamma + 1.0) * right.rho) /
                                  (p0 + (gamma - 1.0) / (gamma + 1.0) * right.P));
      p0 = (ql * left.P + qr * right.P - du) / (ql + qr);
    }
  }
  if (!(p0 > 0.0) || !std::isfinite(p0)) p0 = std::max(0.5 * (left.P + right.P), 1e-300);

  // Bracket [0, hi] with g(hi) > 0 (g increases monotonically in p).
  double hi = std::max({p0, pmax, 1e-300});
  for (int k = 0;; ++k) {
    double gh, dgh;
    g(hi, gh, dgh);
    if (gh > 0.0) break;
    if (k > 4000) throw std::runtime_error("mote::exact: cannot bracket the star pressure");
    hi *= 2.0;
  }
  p0 = std::min(p0, hi);

  RiemannSolution s;
  s.left = left;
  s.right = right;
  s.model = GasModel::Adiabatic;
  s.gamma = gamma;
  s.x0 = x0;
  const double ps = detail::safeguarded_newton(g, p0, 0.0, hi, 0.0, s.iterations);

  double f1, f2, d;
  fl.eval(ps, f1, d);
  fr.eval(ps, f2, d);
  s.p_star = ps;
  s.v_star = 0.5 * (left.v + right.v) + 0.5 * (f2 - f1);

  const double gm = (gamma - 1.0), gp = (gamma + 1.0);
  // Left wave.
  s.left_is_shock = ps > left.P;
  if (s.left_is_shock) {
    s.rho_star_left = left.rho * (gp * ps + gm * left.P) / (gm * ps + gp * left.P);
    const double mass_flux = std::sqrt(0.5 * left.rho * (gp * ps + gm * left.P));
    s.left_head_speed = s.left_tail_speed = left.v - mass_flux / left.rho;
  } else {
    s.rho_star_left = left.rho * std::pow(ps / left.P, 1.0 / gamma);
    const double c_star = cl * std::pow(ps / left.P, gm / (2.0 * gamma));
    s.left_head_speed = left.v - cl;
    s.left_tail_speed = s.v_star - c_star;
  }
  // Right wave.
  s.right_is_shock = ps > right.P;
  if (s.right_is_shock) {
    s.rho_star_right = right.rho * (gp * ps + gm * right.P) / (gm * ps + gp * right.P);
    const double mass_flux = std::sqrt(0.5 * right.rho * (gp * ps + gm * right.P));
    s.right_head_speed = s.right_tail_speed = right.v + mass_flux / right.rho;
  } else {
    s.rho_star_right = right.rho * std::pow(ps / right.P, 1.0 / gamma);
    const double c_star = cr * std::pow(ps / right.P, gm / (2.0 * gamma));
    s.right_head_speed = right.v + cr;
    s.right_tail_speed = s.v_star + c_star;
  }
  return s;
}

RiemannSolution solve_riemann_isothermal(State left, State right, double cs, double x0) {
  if (!(cs > 0.0)) throw std::domain_error("mote::exact: isothermal Riemann solver needs cs > 0");
  left.P = cs * cs * left.rho;
  right.P = cs * cs * right.rho;
  detail::check_state(left, "left");
  detail::check_state(right, "right");

  const double yl = std::log(left.rho), yr = std::log(right.rho);
  const double du = right.v - left.v;
  auto g = [&](double y, double& val, double& der) {
    double f1, d1, f2, d2;
    detail::isothermal_function(y, yl, cs, f1, d1);
    detail::isothermal_function(y, yr, cs, f2, d2);
    val = f1 + f2 + du;
    der = d1 + d2;
  };

  // Two-rarefaction value (exact when both waves are fans), then a bracket around it.
  const double y0 = 0.5 * (yl + yr) - 0.5 * du / cs;
  double lo = y0, hi = y0, step = 1.0;
  double gv, dg;
  g(y0, gv, dg);
  if (gv > 0.0) {
    for (;;) { lo -= step; step *= 2.0; g(lo, gv, dg); if (gv < 0.0) break; }
  } else if (gv < 0.0) {
    for (;;) { hi += step; step *= 2.0; g(hi, gv, dg); if (gv > 0.0) break; }
  }

  RiemannSolution s;
  s.left = left;
  s.right = right;
  s.model = GasModel::Isothermal;
  s.cs = cs;
  s.x0 = x0;
  double ys = y0;
  if (lo < hi) {
    ys = detail::safeguarded_newton(g, y0, lo, hi, 1.0, s.iterations);
  }
  const double rs = std::exp(ys);

  double f1, f2, d;
  detail::isothermal_function(ys, yl, cs, f1, d);
  detail::isothermal_function(ys, yr, cs, f2, d);
  s.rho_star_left = s.rho_star_right = rs;
  s.p_star = cs * cs * rs;
  s.v_star = 0.5 * (left.v + right.v) + 0.5 * (f2 - f1);

  s.left_is_shock = rs > left.rho;
  if (s.left_is_shock) {
    s.left_head_speed = s.left_tail_speed = left.v - cs * std::sqrt(rs / left.rho);
  } else {
    s.left_head_speed = left.v - cs;
    s.left_tail_speed = s.v_star - cs;
  }
  s.right_is_shock = rs > right.rho;
  if (s.right_is_shock) {
    s.right_head_speed = s.right_tail_speed = right.v + cs * std::sqrt(rs / right.rho);
  } else {
    s.right_head_speed = right.v + cs;
    s.right_tail_speed = s.v_star + cs;
  }
  return s;
}

State RiemannSolution::sample(double x, double t) const {
  if (!(t > 0.0)) return x < x0 ? left : right;
  return sample_speed((x - x0) / t);
}

// Toro sec. 4.5 sampling on S = x/t.
State RiemannSolution::sample_speed(double S) const {
  const bool iso = model == GasModel::Isothermal;
  if (S <= v_star) {  // left of the contact
    const State star{rho_star_left, v_star, p_star};
    if (left_is_shock) return S <= left_head_speed ? left : star;
    if (S <= left_head_speed) return left;
    if (S >= left_tail_speed) return star;
    if (iso) {  // left fan: v - c = S, v + c ln rho = const
      const double v = S + cs;
      const double rho = left.rho * std::exp((left.v - v) / cs);
      return {rho, v, cs * cs * rho};
    }
    const double cl = std::sqrt(gamma * left.P / left.rho);
    const double base = 2.0 / (gamma + 1.0) + (gamma - 1.0) / ((gamma + 1.0) * cl) * (left.v - S);
    return {left.rho * std::pow(base, 2.0 / (gamma - 1.0)),
            2.0 / (gamma + 1.0) * (cl + 0.5 * (gamma - 1.0) * left.v + S),
            left.P * std::pow(base, 2.0 * gamma / (gamma - 1.0))};
  }
  const State star{rho_star_right, v_star, p_star};
  if (right_is_shock) return S >= right_head_speed ? right : star;
  if (S >= right_head_speed) return right;
  if (S <= right_tail_speed) return star;
  if (iso) {  // right fan: v + c = S, v - c ln rho = const
    const double v = S - cs;
    const double rho = right.rho * std::exp((v - right.v) / cs);
    return {rho, v, cs * cs * rho};
  }
  const double cr = std::sqrt(gamma * right.P / right.rho);
  const double base = 2.0 / (gamma + 1.0) - (gamma - 1.0) / ((gamma + 1.0) * cr) * (right.v - S);
  return {right.rho * std::pow(base, 2.0 / (gamma - 1.0)),
          2.0 / (gamma + 1.0) * (-cr + 0.5 * (gamma - 1.0) * right.v + S),
          right.P * std::pow(base, 2.0 * gamma / (gamma - 1.0))};
}

}  // namespace mote::exact
