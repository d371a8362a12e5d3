// External forces: uniform gravity, a softened point mass at a fixed position, and the vertical
// gravity -Omega^2 z of a thin disc (local approximation, on the last coordinate axis).
#pragma once
#include <cmath>

#include "mote/core/types.hpp"

namespace mote {

struct ExternalForces {
  bool uniform = false;
  Real g[3] = {0, 0, 0};          // uniform acceleration
  bool point_mass = false;
  Real gm = 1;                    // G M of the point mass
  Real softening = 0;             // Plummer softening length
  Real centre[3] = {0, 0, 0};
  Real vertical_omega = 0;        // vertical gravity of a thin disc, -Omega^2 z on the last axis
  Real accretion_radius = 0;      // point mass: particles closer than this are removed (accreted)
  bool any() const { return uniform || point_mass || vertical_omega > 0; }
};

// Adds the external acceleration at position x (D components) to acc and returns the potential.
template <int D>
MOTE_INLINE Real external_accel(const ExternalForces& ext, const Real* x, Real* acc) {
  Real phi = 0;
  if (ext.uniform) {
    for (int d = 0; d < D; ++d) {
      acc[d] += ext.g[d];
      phi -= ext.g[d] * x[d];
    }
  }
  if (ext.point_mass) {
    Real r2 = ext.softening * ext.softening;
    Real dx[D];
    for (int d = 0; d < D; ++d) {
      dx[d] = x[d] - ext.centre[d];
      r2 += dx[d] * dx[d];
    }
    const Real rinv = 1 / std::sqrt(r2);
    const Real f = -ext.gm * rinv * rinv * rinv;
    for (int d = 0; d < D; ++d) acc[d] += f * dx[d];
    phi -= ext.gm * rinv;
  }
  if (ext.vertical_omega > 0) {
    const Real w2 = ext.vertical_omega * ext.vertical_omega;
    acc[D - 1] -= w2 * x[D - 1];
    phi += Real(0.5) * w2 * x[D - 1] * x[D - 1];
  }
  return phi;
}

}  // namespace mote
