// The simulation domain: per dimension an extent and whether it is periodic. Pair separations are
// taken as the minimum image in periodic dimensions (valid while search radii are below L/2).
#pragma once
#include <cmath>

#include "mote/core/types.hpp"

namespace mote {

template <int D>
struct Box {
  Real lo[D] = {};
  Real hi[D] = {};
  bool periodic[D] = {};

  MOTE_INLINE Real length(int d) const { return hi[d] - lo[d]; }

  // Minimum-image correction of a separation component (exactly antisymmetric in i, j).
  MOTE_INLINE Real wrap_dx(int d, Real dx) const {
    if (!periodic[d]) return dx;
    const Real L = hi[d] - lo[d];
    if (dx > Real(0.5) * L) return dx - L;
    if (dx < Real(-0.5) * L) return dx + L;
    return dx;
  }
  // Maps a coordinate back into [lo, hi) in periodic dimensions.
  MOTE_INLINE Real wrap_x(int d, Real x) const {
    if (!periodic[d]) return x;
    const Real L = hi[d] - lo[d];
    if (x >= hi[d]) x -= L;
    else if (x < lo[d]) x += L;
    if (x >= hi[d] || x < lo[d]) {  // moved more than one box length (never in a sane run)
      const Real k = std::floor((x - lo[d]) / L);
      // An infinite position has no place in the box: it stays as it is, for the step's check of
      // finite values to report (converting it to an integer would be undefined behaviour).
      if (std::isfinite(k)) x -= L * k;
    }
    return x;
  }
};

}  // namespace mote
