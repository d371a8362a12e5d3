// Cell-linked list and cached CSR neighbour list (see neighbours.hpp).
#include "mote/core/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mote/core/parallel.hpp"

namespace mote {

namespace {

// Spreads the low 21 bits of v so that two zero bits separate each (3D Morton interleave).
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
std::uint64_t spread2(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | v << 16) & 0x0000ffff0000ffffULL;
  v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
  v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | v << 2) & 0x3333333333333333ULL;
  v = (v | v << 1) & 0x5555555555555555ULL;
  return v;
}

template <int D>
std::uint64_t morton_key(const int* c) {
  if constexpr (D == 1) return static_cast<std::uint64_t>(c[0]);
  else if constexpr (D == 2) return spread2(c[0]) | (spread2(c[1]) << 1);
  else return spread3(c[0]) | (spread3(c[1]) << 1) | (spread3(c[2]) << 2);
}

}  // namespace

template <int D>
CellGrid<D> NeighbourList<D>::make_grid(const ExecutionSpace& ex, const Real* const x[D],
                                        const Real* rad, std::size_t n, const Box<D>& box) {
  CellGrid<D> g;
  const Real rmax = parallel_reduce<Max<Real>>(
      ex, "neigh::rmax", n, [&](std::size_t i, Real& m) { m = rad[i] > m ? rad[i] : m; });
  for (int d = 0; d < D; ++d) {
    g.periodic[d] = box.periodic[d];
    Real lo, hi;
    if (box.periodic[d]) {
      lo = box.lo[d];
      hi = box.hi[d];
      if (!(rmax < Real(0.5) * (hi - lo))) {
        std::ostringstream os;
        os << "neighbour search: search radius " << rmax << " reaches half the periodic box length "
           << (hi - lo) << " in dimension " << d
           << " (smoothing lengths too large for the box: use more particles or a larger box)";
        throw std::runtime_error(os.str());
      }
    } else {
      const Real* xd = x[d];
      lo = parallel_reduce<Min<Real>>(ex, "neigh::bounds", n,
                                      [&](std::size_t i, Real& m) { m = xd[i] < m ? xd[i] : m; });
      hi = parallel_reduce<Max<Real>>(ex, "neigh::bounds", n,
                                      [&](std::size_t i, Real& m) { m = xd[i] > m ? xd[i] : m; });
    }
    const Real len = std::max(hi - lo, Real(1e-30));
    int nc = rmax > 0 ? static_cast<int>(std::floor(len / rmax)) : 1;
    nc = std::clamp(nc, 1, 1 << 20);
    g.lo[d] = lo;
    g.ncell[d] = nc;
    g.cell[d] = box.periodic[d] ? len / nc : std::max(len / nc, rmax);
  }
  // Keep the number of cells proportional to n (sparse open domains).
  while (g.ncells() > 4 * n + 64) {
    for (int d = 0; d < D; ++d) {
      if (g.ncell[d] > 1) {
        g.ncell[d] = (g.ncell[d] + 1) / 2;
        g.cell[d] = box.periodic[d] ? box.length(d) / g.ncell[d] : g.cell[d] * 2;
      }
    }
  }
  return g;
}

template <int D>
std::vector<LocalIndex> NeighbourList<D>::morton_order(const ExecutionSpace& ex,
                                                       const Real* const x[D], std::size_t n,
                                                       const CellGrid<D>& grid) {
  std::vector<std::pair<std::uint64_t, LocalIndex>> keys(n);
  parallel_for(ex, "neigh::morton_keys", n, [&](std::size_t i) {
    int c[D];
    for (int d = 0; d < D; ++d) c[d] = grid.coord(d, x[d][i]);
    keys[i] = {morton_key<D>(c), static_cast<LocalIndex>(i)};
  });
  {
    ScopedTimer t(ex.profiler(), "neigh::sort");
    std::sort(keys.begin(), keys.end());  // (key, index) pairs are unique: deterministic
  }
  std::vector<LocalIndex> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].second;
  return order;
}

template <int D>
void NeighbourList<D>::build(const ExecutionSpace& ex, const Real* const x[D], const Real* rad,
                             std::size_t n, const Box<D>& box) {
  grid_ = make_grid(ex, x, rad, n, box);
  const CellGrid<D> g = grid_;
  const std::size_t nc = g.ncells();

  // Bin particles by cell (counting sort; within a cell particles keep index order).
  {
    ScopedTimer t(ex.profiler(), "neigh::bin");
    std::vector<LocalIndex> cell_of(n);
    cell_start_.assign(nc + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t lin = 0;
      for (int d = D - 1; d >= 0; --d) lin = lin * g.ncell[d] + g.coord(d, x[d][i]);
      cell_of[i] = static_cast<LocalIndex>(lin);
      ++cell_start_[lin + 1];
    }
    for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_parts_.resize(n);
    std::vector<LocalIndex> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_parts_[fill[cell_of[i]]++] = static_cast<LocalIndex>(i);
  }

  const LocalIndex* cstart = cell_start_.data();
  const LocalIndex* cparts = cell_parts_.data();
  // Visits every candidate j of particle i once (neighbour cells deduplicated when a periodic
  // dimension has fewer than three cells) and calls visit(j, r2) for those within max radius.
  auto for_candidates = [=](std::size_t i, auto&& visit) {
    int ci[D];
    for (int d = 0; d < D; ++d) ci[d] = g.coord(d, x[d][i]);
    int range_lo[D], range_hi[D];
    for (int d = 0; d < D; ++d) {
      if (g.periodic[d] && g.ncell[d] < 3) {
        range_lo[d] = 0;
        range_hi[d] = g.ncell[d] - 1;
      } else {
        range_lo[d] = ci[d] - 1;
        range_hi[d] = ci[d] + 1;
      }
    }
    int off[3] = {0, 0, 0};
    for (off[2] = (D > 2 ? range_lo[2] : 0); off[2] <= (D > 2 ? range_hi[2] : 0); ++off[2])
      for (off[1] = (D > 1 ? range_lo[1] : 0); off[1] <= (D > 1 ? range_hi[1] : 0); ++off[1])
        for (off[0] = range_lo[0]; off[0] <= range_hi[0]; ++off[0]) {
          std::size_t lin = 0;
          bool inside = true;
          for (int d = D - 1; d >= 0; --d) {
            int c = off[d];
            if (g.periodic[d] && g.ncell[d] >= 3) {
              if (c < 0) c += g.ncell[d];
              else if (c >= g.ncell[d]) c -= g.ncell[d];
            } else if (c < 0 || c >= g.ncell[d]) {
              inside = false;
              break;
            }
            lin = lin * g.ncell[d] + c;
          }
          if (!inside) continue;
          const Real ri = rad[i];
          for (LocalIndex k = cstart[lin]; k < cstart[lin + 1]; ++k) {
            const LocalIndex j = cparts[k];
            if (j == i) continue;
            Real r2 = 0;
            for (int d = 0; d < D; ++d) {
              const Real dx = box.wrap_dx(d, x[d][i] - x[d][j]);
              r2 += dx * dx;
            }
            const Real rr = ri > rad[j] ? ri : rad[j];
            if (r2 < rr * rr) visit(j);
          }
        }
  };

  counts_.resize(n);
  LocalIndex* counts = counts_.data();
  parallel_for(ex, "neigh::count", n, [&](std::size_t i) {
    LocalIndex c = 0;
    for_candidates(i, [&](LocalIndex) { ++c; });
    counts[i] = c;
  });
  offset_.resize(n + 1);
  std::uint64_t* off = offset_.data();
  const std::uint64_t total = parallel_scan<std::uint64_t>(
      ex, "neigh::scan", n, [&](std::size_t i, std::uint64_t& partial, bool final) {
        if (final) off[i] = partial;
        partial += counts[i];
      });
  off[n] = total;
  index_.resize(total);
  LocalIndex* idx = index_.data();
  parallel_for(ex, "neigh::fill", n, [&](std::size_t i) {
    std::uint64_t p = off[i];
    for_candidates(i, [&](LocalIndex j) { idx[p++] = j; });
  });
}

template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace mote
