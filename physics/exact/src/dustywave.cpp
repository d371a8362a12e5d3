// Linear DUSTYWAVE (Laibe & Price 2011 §4; PHYSICS.md §7). For f = Re[f_hat exp(ikx)] the
// linearised two-fluid equations are d/dt (v_g, v_d, rho_g) = M (v_g, v_d, rho_g) plus
// d rho_d_hat/dt = -i k rho_d0 v_d_hat; the eigenvalues of M are the cubic's roots, and rho_d is
// integrated exactly: rho_d_hat(t) = rho_d_hat(0) - i k rho_d0 sum_j a_j v_d,j t phi1(s_j t),
// phi1(z) = (e^z - 1)/z, which holds the s = 0 mode (K > 0) and the secular growth (K = 0) alike.
#include "mote/exact/dustywave.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mote::exact {
namespace detail {

using cplx = std::complex<double>;
constexpr double two_pi = 6.283185307179586476925287;

struct Cubic {  // s^3 + a s^2 + b s + c
  double a, b, c;
  cplx eval(cplx s) const { return ((s + a) * s + b) * s + c; }
  cplx deriv(cplx s) const { return (3.0 * s + 2.0 * a) * s + b; }
  double eval(double s) const { return ((s + a) * s + b) * s + c; }
  double deriv(double s) const { return (3.0 * s + 2.0 * a) * s + b; }
};

Cubic dispersion_cubic(double rho_g0, double rho_d0, double cs, double K, double k) {
  const double b = k * k * cs * cs;
  return {K * (1.0 / rho_g0 + 1.0 / rho_d0), b, b * K / rho_d0};
}

void check_wave(double rho_g0, double rho_d0, double cs, double K, double k) {
  if (!(rho_g0 > 0.0) || !(rho_d0 > 0.0))
    throw std::domain_error("mote::exact: dustywave needs rho_g0 > 0 and rho_d0 > 0");
  if (!(cs > 0.0)) throw std::domain_error("mote::exact: dustywave needs cs > 0");
  if (!(K >= 0.0) || !std::isfinite(K)) throw std::domain_error("mote::exact: dustywave needs finite K >= 0");
  if (!(k > 0.0)) throw std::domain_error("mote::exact: dustywave needs wavenumber k > 0");
}

// Real root in [-a, 0] (p(-a) = -k^2 cs^2 K/rho_g0 < 0 < p(0) = c for K > 0): Newton steps kept
// inside a shrinking bracket, bisection when a step leaves it.
double real_root(const Cubic& p) {
  double lo = -p.a, hi = 0.0;  // p(lo) < 0 < p(hi)
  double s = 0.5 * (lo + hi);
  for (int it = 0; it < 400; ++it) {
    const double f = p.eval(s);
    if (f == 0.0) return s;
    if (f < 0.0) lo = s; else hi = s;
    const double df = p.deriv(s);
    double next = (df != 0.0) ? s - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - s) <= 2.0 * std::numeric_limits<double>::epsilon() * std::fabs(s)) return next;
    s = next;
    if (hi - lo <= 2.0 * std::numeric_limits<double>::epsilon() * std::fabs(s)) return s;
  }
  return s;
}

// Complex Newton polish on the full cubic; keeps the iterate with the smallest residual.
cplx polish(const Cubic& p, cplx s) {
  double best = std::abs(p.eval(s));
  for (int it = 0; it < 10 && best > 0.0; ++it) {
    const cplx d = p.deriv(s);
    if (d == cplx(0.0)) break;
    const cplx next = s - p.eval(s) / d;
    const double r = std::abs(p.eval(next));
    if (!(r < best)) break;
    best = r;
    s = next;
  }
  return s;
}

std::array<cplx, 3> roots(const Cubic& p, double K, double k, double cs) {
  if (K == 0.0) return {cplx(0.0), cplx(0.0, k * cs), cplx(0.0, -k * cs)};
  const double r = real_root(p);
  // Deflate s^3 + a s^2 + b s + c = (s - r)(s^2 + q1 s + q0). Backward deflation (from c) is the
  // stable one when r is the largest root (the stiff large-K case), forward otherwise.
  double q1, q0;
  if (r * r * std::fabs(r) >= std::fabs(p.c)) {  // r^2 >= |q0| = |c/r|
    q0 = -p.c / r;
    q1 = (q0 - p.b) / r;
  } else {
    q1 = p.a + r;
    q0 = p.b + r * q1;
  }
  const double disc = q1 * q1 - 4.0 * q0;
  cplx s1, s2;
  if (disc < 0.0) {
    const double im = 0.5 * std::sqrt(-disc);
    s1 = cplx(-0.5 * q1, im);
    s2 = cplx(-0.5 * q1, -im);
  } else {
    const double qq = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));
    const double x1 = qq, x2 = (qq != 0.0) ? q0 / qq : 0.0;
    s1 = cplx(std::max(x1, x2));
    s2 = cplx(std::min(x1, x2));
  }
  s1 = polish(p, s1);
  s2 = polish(p, s2);
  // Keep the conjugate symmetry exact for a complex pair.
  if (disc < 0.0) s2 = std::conj(s1);
  if (s1.imag() < s2.imag()) std::swap(s1, s2);
  return {cplx(r), s1, s2};
}

using Vec3 = std::array<cplx, 3>;

Vec3 cross(const Vec3& u, const Vec3& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

double norm(const Vec3& v) { return std::sqrt(std::norm(v[0]) + std::norm(v[1]) + std::norm(v[2])); }

// Null vector of M - s I for the (v_g, v_d, rho_g) system (the largest cross product of two rows):
//   d v_g/dt   = -K (v_g - v_d)/rho_g0 - i k cs^2 rho_g/rho_g0
//   d v_d/dt   =  K (v_g - v_d)/rho_d0
//   d rho_g/dt = -i k rho_g0 v_g
Vec3 eigenvector(const DustyWave& w, cplx s) {
  const double k = w.wavenumber, K = w.K;
  const cplx I(0.0, 1.0);
  const Vec3 r1{-K / w.rho_g0 - s, cplx(K / w.rho_g0), -I * k * w.cs * w.cs / w.rho_g0};
  const Vec3 r2{cplx(K / w.rho_d0), -K / w.rho_d0 - s, cplx(0.0)};
  const Vec3 r3{-I * k * w.rho_g0, cplx(0.0), -s};
  Vec3 best = cross(r2, r3);
  for (const Vec3& c : {cross(r1, r3), cross(r1, r2)})
    if (norm(c) > norm(best)) best = c;
  const double n = norm(best);
  for (cplx& x : best) x /= n;
  return best;
}

// Solve E a = q for the 3x3 matrix with columns e[j] (Gaussian elimination, partial pivoting).
// Returns false if E is numerically singular (a repeated root).
bool solve3(const std::array<Vec3, 3>& e, const Vec3& q, Vec3& a) {
  cplx m[3][4];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = e[j][i];
    m[i][3] = q[i];
  }
  cplx det(1.0);
  for (int c = 0; c < 3; ++c) {
    int piv = c;
    for (int i = c + 1; i < 3; ++i)
      if (std::abs(m[i][c]) > std::abs(m[piv][c])) piv = i;
    if (piv != c) {
      for (int j = 0; j < 4; ++j) std::swap(m[c][j], m[piv][j]);
      det = -det;
    }
    det *= m[c][c];
    if (m[c][c] == cplx(0.0)) return false;
    for (int i = c + 1; i < 3; ++i) {
      const cplx f = m[i][c] / m[c][c];
      for (int j = c; j < 4; ++j) m[i][j] -= f * m[c][j];
    }
  }
  // Unit columns: |det| <= 1, and |det| -> 0 as two eigenvectors merge.
  if (std::abs(det) < 1e-12) return false;
  for (int i = 2; i >= 0; --i) {
    cplx s = m[i][3];
    for (int j = i + 1; j < 3; ++j) s -= m[i][j] * a[j];
    a[i] = s / m[i][i];
  }
  return true;
}

// exp(z) - 1 without cancellation near z = 0.
cplx expm1(cplx z) {
  const double x = z.real(), y = z.imag();
  const double sh = std::sin(0.5 * y);
  return {std::expm1(x) * std::cos(y) - 2.0 * sh * sh, std::exp(x) * std::sin(y)};
}

// phi1(z) = (e^z - 1)/z, phi1(0) = 1.
cplx phi1(cplx z) {
  if (std::abs(z) < 1e-4) return 1.0 + z * (0.5 + z * (1.0 / 6.0 + z * (1.0 / 24.0)));
  return expm1(z) / z;
}

double real_part_wave(cplx f_hat, double kx) { return f_hat.real() * std::cos(kx) - f_hat.imag() * std::sin(kx); }

}  // namespace detail

std::array<std::complex<double>, 3> dustywave_dispersion_roots(double rho_g0, double rho_d0, double cs,
                                                                double K, double k) {
  detail::check_wave(rho_g0, rho_d0, cs, K, k);
  return detail::roots(detail::dispersion_cubic(rho_g0, rho_d0, cs, K, k), K, k, cs);
}

DustyWaveSolution solve_dustywave(const DustyWave& w) {
  const std::complex<double> f = std::complex<double>(0.0, -1.0) * std::polar(1.0, w.phase);
  return solve_dustywave(w, {f * w.amp_vg, f * w.amp_vd, f * w.amp_rhog, f * w.amp_rhod});
}

DustyWaveSolution solve_dustywave(const DustyWave& w, const DustyWaveAmplitudes& initial) {
  using detail::cplx;
  const auto s = dustywave_dispersion_roots(w.rho_g0, w.rho_d0, w.cs, w.K, w.wavenumber);
  const double k = w.wavenumber;
  const cplx I(0.0, 1.0);
  DustyWaveSolution sol;
  sol.wave = w;
  sol.initial = initial;
  std::array<detail::Vec3, 3> e;
  for (int j = 0; j < 3; ++j) e[j] = detail::eigenvector(w, s[j]);
  detail::Vec3 a{};
  if (!detail::solve3(e, {initial.v_g, initial.v_d, initial.rho_g}, a))
    throw std::domain_error("mote::exact: dustywave eigenvectors are degenerate (repeated root)");
  for (int j = 0; j < 3; ++j) {
    const cplx rho_d = (s[j] == cplx(0.0)) ? cplx(0.0) : -I * k * w.rho_d0 * e[j][1] / s[j];
    sol.modes[j] = {s[j], {e[j][0], e[j][1], e[j][2], rho_d}, a[j]};
  }
  sol.stationary_dust_amplitude =
      (w.K > 0.0) ? initial.rho_d - (w.rho_d0 / w.rho_g0) * initial.rho_g - I * k * w.rho_d0 * w.rho_d0 * initial.v_d / w.K
                  : cplx(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
  return sol;
}

DustyWaveAmplitudes DustyWaveSolution::amplitudes(double t) const {
  using detail::cplx;
  const cplx I(0.0, 1.0);
  DustyWaveAmplitudes q{cplx(0.0), cplx(0.0), cplx(0.0), initial.rho_d};
  cplx vd_integral(0.0);  // int_0^t v_d_hat dt'
  for (const DustyWaveMode& m : modes) {
    const cplx c = m.amplitude * std::exp(m.s * t);
    q.v_g += c * m.eigenvector.v_g;
    q.v_d += c * m.eigenvector.v_d;
    q.rho_g += c * m.eigenvector.rho_g;
    vd_integral += m.amplitude * m.eigenvector.v_d * t * detail::phi1(m.s * t);
  }
  q.rho_d -= I * wave.wavenumber * wave.rho_d0 * vd_integral;
  return q;
}

DustyWaveState DustyWaveSolution::sample(double x, double t) const {
  const DustyWaveAmplitudes q = amplitudes(t);
  const double kx = wave.wavenumber * x;
  const double drg = detail::real_part_wave(q.rho_g, kx), drd = detail::real_part_wave(q.rho_d, kx);
  return {detail::real_part_wave(q.v_g, kx), detail::real_part_wave(q.v_d, kx), wave.rho_g0 + drg,
          wave.rho_d0 + drd, drg, drd};
}

DustyWaveEnergy DustyWaveSolution::kinetic_energy(double t) const {
  const DustyWaveAmplitudes q = amplitudes(t);
  const double lambda = detail::two_pi / wave.wavenumber;
  // int_0^lambda Re[f exp(ikx)]^2 dx = lambda |f|^2 / 2.
  const double gas = 0.25 * lambda * wave.rho_g0 * std::norm(q.v_g);
  const double dust = 0.25 * lambda * wave.rho_d0 * std::norm(q.v_d);
  return {gas, dust, gas + dust};
}

}  // namespace mote::exact
