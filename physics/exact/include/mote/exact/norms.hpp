// Error norms of sampled values against an exact function, and the observed convergence order.
// L1 = sum w |q - q_exact| / sum w, L2 = sqrt(sum w (q - q_exact)^2 / sum w), Linf = max |.|,
// over the points with xmin <= x <= xmax (w = 1 unless weights are given, e.g. particle volumes).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mote::exact {

struct ErrorNorms {
  double l1 = 0.0, l2 = 0.0, linf = 0.0;
  std::size_t count = 0;  // points inside the mask
};

namespace detail {
inline constexpr double no_limit = std::numeric_limits<double>::infinity();
}

// All three norms at once. weights may be empty (unit weights). With no point inside the mask
// every norm is NaN, so that a test bound on it fails rather than passes silently.
template <class F>
ErrorNorms error_norms(const std::vector<double>& x, const std::vector<double>& value,
                       const std::vector<double>& weights, F&& exact,
                       double xmin = -detail::no_limit, double xmax = detail::no_limit) {
  if (x.size() != value.size() || (!weights.empty() && weights.size() != x.size()))
    throw std::invalid_argument("mote::exact::error_norms: array sizes differ");
  ErrorNorms e;
  double wsum = 0.0, s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= xmin && x[i] <= xmax)) continue;
    const double w = weights.empty() ? 1.0 : weights[i];
    const double d = std::fabs(value[i] - static_cast<double>(exact(x[i])));
    wsum += w;
    s1 += w * d;
    s2 += w * d * d;
    e.linf = std::max(e.linf, d);
    ++e.count;
  }
  if (e.count == 0 || !(wsum > 0.0)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    e.l1 = e.l2 = e.linf = nan;
    return e;
  }
  e.l1 = s1 / wsum;
  e.l2 = std::sqrt(s2 / wsum);
  return e;
}

template <class F>
double l1_error(const std::vector<double>& x, const std::vector<double>& value, F&& exact,
                double xmin = -detail::no_limit, double xmax = detail::no_limit) {
  return error_norms(x, value, {}, exact, xmin, xmax).l1;
}

template <class F>
double l2_error(const std::vector<double>& x, const std::vector<double>& value, F&& exact,
                double xmin = -detail::no_limit, double xmax = detail::no_limit) {
  return error_norms(x, value, {}, exact, xmin, xmax).l2;
}

template <class F>
double linf_error(const std::vector<double>& x, const std::vector<double>& value, F&& exact,
                  double xmin = -detail::no_limit, double xmax = detail::no_limit) {
  return error_norms(x, value, {}, exact, xmin, xmax).linf;
}

template <class F>
double l1_error_weighted(const std::vector<double>& x, const std::vector<double>& value,
                         const std::vector<double>& weights, F&& exact,
                         double xmin = -detail::no_limit, double xmax = detail::no_limit) {
  return error_norms(x, value, weights, exact, xmin, xmax).l1;
}

template <class F>
double l2_error_weighted(const std::vector<double>& x, const std::vector<double>& value,
                         const std::vector<double>& weights, F&& exact,
                         double xmin = -detail::no_limit, double xmax = detail::no_limit) {
  return error_norms(x, value, weights, exact, xmin, xmax).l2;
}

// Observed order p from errors e1 at resolution n1 and e2 at n2 (n = particles or 1/h per
// dimension, e ~ n^-p): p = ln(e1/e2) / ln(n2/n1).
inline double convergence_order(double n1, double e1, double n2, double e2) {
  return std::log(e1 / e2) / std::log(n2 / n1);
}

}  // namespace mote::exact
