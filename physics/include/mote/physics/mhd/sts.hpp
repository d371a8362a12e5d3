// The super-time-stepping schedule of the parabolic non-ideal terms (Alexiades, Amiez & Gremaud
// 1996; PHYSICS.md section 6), shared by the host and the device step: N substeps
// tau_j = dt_par / ((nu - 1) cos((2j - 1) pi / (2N)) + nu + 1), whose sum,
// dt_par N / (2 sqrt nu) [(1 + sqrt nu)^2N - (1 - sqrt nu)^2N] / [(1 + sqrt nu)^2N + (1 - sqrt nu)^2N],
// is the first that reaches dt; dt_par is then scaled so that the sum is dt exactly.
#pragma once
#include <cmath>

namespace mote {

struct StsSchedule {
  int N = 1;
  double dt = 0, dtp = 0, nu = 0, scale = 1;
  // the length of substep j = 1 .. N
  double tau(int j) const {
    const double pi = 3.141592653589793;
    return N == 1 ? dt : dtp * scale / ((nu - 1) * std::cos((2 * j - 1) * pi / (2 * N)) + nu + 1);
  }
};

// The schedule over dt from the explicit parabolic step dtp and the damping parameter nu (at most
// 1000 substeps).
inline StsSchedule sts_schedule(double dt, double dtp, double nu) {
  const double snu = std::sqrt(nu);
  auto total = [&](int N) {
    const double a = std::pow(1 + snu, 2 * N), b = std::pow(1 - snu, 2 * N);
    return dtp * N / (2 * snu) * (a - b) / (a + b);
  };
  StsSchedule s;
  s.dt = dt;
  s.dtp = dtp;
  s.nu = nu;
  while (total(s.N) < dt && s.N < 1000) ++s.N;
  s.scale = dt / total(s.N);
  return s;
}

}  // namespace mote
