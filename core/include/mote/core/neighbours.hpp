// Neighbour search: a cell-linked list (cells no smaller than max(rmin/2, rmax/8); each particle
// searches the cells its own radius reaches, periodic images as pre-shifted copies) used to build a
// cached compressed-sparse-row neighbour list. A pair (i, j) is listed when r_ij < max(rad_i, rad_j),
// so the list serves both gather loops over h_i (density) and symmetric loops over max(h_i, h_j)
// (forces). Lists are built in parallel in two passes (count, scan, fill) straight into the final
// array; the pairs that only the larger radius reaches are found in the same passes and merged in
// place. Each particle's neighbours are sorted by index, so every backend sees the same list.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "mote/core/box.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/types.hpp"

namespace mote {

// floor(s) as an int in [lo, hi], clamped in floating point before the conversion, which is
// undefined where the value is outside int's range (a particle thrown far from the others, a
// reach of many box lengths): a NaN gives lo. Host and device.
MOTE_INLINE int floor_to_range(Real s, int lo, int hi) {
  const Real f = std::floor(s);
  if (!(f > Real(lo))) return lo;
  return f < Real(hi) ? static_cast<int>(f) : hi;
}

template <int D>
struct CellGrid {
  Real lo[D] = {};
  Real cell[D] = {};   // cell edge per dimension
  int ncell[D] = {};
  bool periodic[D] = {};
  std::size_t ncells() const {
    std::size_t c = 1;
    for (int d = 0; d < D; ++d) c *= static_cast<std::size_t>(ncell[d]);
    return c;
  }
  // Clamped to the grid before the conversion to int, which is undefined outside int's range: a
  // position far outside the grid takes its edge cell, and a NaN cell 0 (the step's check of
  // finite values reports it).
  MOTE_INLINE int coord(int d, Real x) const { return floor_to_range((x - lo[d]) / cell[d], 0, ncell[d] - 1); }
};

// Morton (Z-order) key of a cell's integer coordinates (at most 21 bits each in 3D, 32 in 2D):
// the low bits of each coordinate interleaved. Host and device (the device reordering uses it).
MOTE_INLINE std::uint64_t morton_spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
MOTE_INLINE std::uint64_t morton_spread2(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | v << 16) & 0x0000ffff0000ffffULL;
  v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
  v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | v << 2) & 0x3333333333333333ULL;
  v = (v | v << 1) & 0x5555555555555555ULL;
  return v;
}
template <int D>
MOTE_INLINE std::uint64_t morton_key(const int* c) {
  if constexpr (D == 1) return static_cast<std::uint64_t>(c[0]);
  else if constexpr (D == 2) return morton_spread2(c[0]) | (morton_spread2(c[1]) << 1);
  else return morton_spread3(c[0]) | (morton_spread3(c[1]) << 1) | (morton_spread3(c[2]) << 2);
}

// Lists sorted by index over particles ordered gas first (indices < ngas): the entries of a's list
// [off[a], off[a + 1]) that are gas ([kb, split)) or dust ([split, ke)). ngas == 0: no such
// ordering, the whole list either way.
MOTE_INLINE void phase_range(const std::uint64_t* off, const LocalIndex* nbr, std::size_t a, LocalIndex ngas,
                             bool gas, std::uint64_t& kb, std::uint64_t& ke) {
  kb = off[a];
  ke = off[a + 1];
  if (ngas == 0) return;
  std::uint64_t lo = kb, hi = ke;  // first entry >= ngas
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (nbr[mid] < ngas) lo = mid + 1;
    else hi = mid;
  }
  if (gas) ke = lo;
  else kb = lo;
}

template <int D>
class NeighbourList {
 public:
  // Builds the grid from positions and search radii: cells >= max radius. Throws
  // std::runtime_error when a radius reaches half a periodic box length, or when n exceeds
  // max_particles.
  static CellGrid<D> make_grid(const ExecutionSpace& ex, const Real* const x[D], const Real* rad,
                               std::size_t n, const Box<D>& box);
  // The same from the reductions make_grid does: the largest and smallest radius and, per
  // dimension, the box edges (periodic) or the particles' extent (open). The device list
  // (device_neighbours.hpp) reduces on the device and shares this rule.
  static CellGrid<D> grid_for(Real rmax, Real rmin, const Real* lo, const Real* hi, std::size_t n,
                              const Box<D>& box);
  // The most particles one list holds: particle indices are 32-bit (LocalIndex), and so are cell
  // indices, of which the grid keeps at most 4 n + 64. A larger set is split into domains.
  static constexpr std::size_t max_particles = (std::size_t(std::numeric_limits<LocalIndex>::max()) - 64) / 4;
  // Order of particles along a Morton (Z-order) curve through the cells: new index k holds old
  // index order[k]. Ties keep their current order.
  // With group (may be null), particles are ordered by group first, then along the curve: the
  // two-fluid solver puts gas (type 1) before dust (type 7), so every sorted neighbour list holds
  // its gas neighbours first (see phase_range).
  static std::vector<LocalIndex> morton_order(const ExecutionSpace& ex, const Real* const x[D],
                                              std::size_t n, const CellGrid<D>& grid,
                                              const std::int8_t* group = nullptr);

  // Builds the CSR list of every j != i with r_ij < max(rad_i, rad_j).
  void build(const ExecutionSpace& ex, const Real* const x[D], const Real* rad, std::size_t n,
             const Box<D>& box);

  std::size_t size() const { return offset_.empty() ? 0 : offset_.size() - 1; }
  std::size_t total() const { return offset_.empty() ? 0 : static_cast<std::size_t>(offset_.back()); }
  const std::uint64_t* offsets() const { return offset_.data(); }
  const LocalIndex* indices() const { return index_.data(); }
  std::size_t count(std::size_t i) const { return static_cast<std::size_t>(offset_[i + 1] - offset_[i]); }
  const CellGrid<D>& grid() const { return grid_; }
  // The build's binning: cell c of grid() held the particles
  // cell_particles()[cell_starts()[c] .. cell_starts()[c + 1]) (the relative list check reads it).
  const LocalIndex* cell_starts() const { return cell_start_.data(); }
  const LocalIndex* cell_particles() const { return cell_parts_.data(); }
  std::size_t bytes() const {
    return offset_.capacity() * sizeof(std::uint64_t) + index_.capacity() * sizeof(LocalIndex) +
           (cell_start_.capacity() + cell_parts_.capacity()) * sizeof(LocalIndex);
  }

 private:
  CellGrid<D> grid_;
  std::vector<LocalIndex> cell_start_;   // ncells + 1
  std::vector<LocalIndex> cell_parts_;   // particles binned by cell
  std::vector<std::uint64_t> offset_;    // n + 1
  std::vector<LocalIndex> index_;
  std::vector<LocalIndex> counts_;
};

extern template class NeighbourList<1>;
extern template class NeighbourList<2>;
extern template class NeighbourList<3>;

}  // namespace mote
