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
  const Real rmin = parallel_reduce<Min<Real>>(
      ex, "neigh::rmax", n, [&](std::size_t i, Real& m) { m = rad[i] < m ? rad[i] : m; });
  // Cells sized by the smallest radius, but no smaller than a quarter of the largest: each
  // particle then searches ceil(rad/cell) cells each way, so dense regions are not swamped by
  // candidates from cells sized for the sparse ones.
  const Real target = std::max(rmin, Real(0.25) * rmax);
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
    int nc = target > 0 ? static_cast<int>(std::floor(len / target)) : 1;
    nc = std::clamp(nc, 1, 1 << 20);
    g.lo[d] = lo;
    g.ncell[d] = nc;
    g.cell[d] = box.periodic[d] ? len / nc : std::max(len / nc, target);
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
  // Gather candidates: calls visit(j) for every j != i with r_ij < rad_i, searching
  // ceil(rad_i / cell) cells each way (the whole dimension, once, when that wraps a periodic box).
  auto for_gather = [=](std::size_t i, auto&& visit) {
    const Real ri = rad[i];
    int range_lo[3] = {0, 0, 0}, range_hi[3] = {0, 0, 0};
    bool whole[3] = {false, false, false};
    for (int d = 0; d < D; ++d) {
      const int ci = g.coord(d, x[d][i]);
      const int k = static_cast<int>(std::ceil(ri / g.cell[d]));
      if (g.periodic[d] && 2 * k + 1 >= g.ncell[d]) {
        whole[d] = true;
        range_lo[d] = 0;
        range_hi[d] = g.ncell[d] - 1;
      } else {
        range_lo[d] = ci - k;
        range_hi[d] = ci + k;
        if (!g.periodic[d]) {
          range_lo[d] = std::max(range_lo[d], 0);
          range_hi[d] = std::min(range_hi[d], g.ncell[d] - 1);
        }
      }
    }
    const Real r2max = ri * ri;
    int c[3] = {0, 0, 0};
    for (c[2] = range_lo[2]; c[2] <= range_hi[2]; ++c[2])
      for (c[1] = range_lo[1]; c[1] <= range_hi[1]; ++c[1])
        for (c[0] = range_lo[0]; c[0] <= range_hi[0]; ++c[0]) {
          std::size_t lin = 0;
          for (int d = D - 1; d >= 0; --d) {
            int cd = c[d];
            if (g.periodic[d] && !whole[d]) cd = ((cd % g.ncell[d]) + g.ncell[d]) % g.ncell[d];
            lin = lin * g.ncell[d] + cd;
          }
          for (LocalIndex kk = cstart[lin]; kk < cstart[lin + 1]; ++kk) {
            const LocalIndex j = cparts[kk];
            if (j == i) continue;
            Real r2 = 0;
            for (int d = 0; d < D; ++d) {
              const Real dx = box.wrap_dx(d, x[d][i] - x[d][j]);
              r2 += dx * dx;
            }
            if (r2 < r2max) visit(j);
          }
        }
  };

  // 1. Gather lists G_i = {j : r_ij < rad_i}, each sorted by index.
  counts_.resize(n);
  LocalIndex* counts = counts_.data();
  parallel_for(ex, "neigh::count", n, [&](std::size_t i) {
    LocalIndex c = 0;
    for_gather(i, [&](LocalIndex) { ++c; });
    counts[i] = c;
  });
  std::vector<std::uint64_t> goff(n + 1);
  std::uint64_t* go = goff.data();
  const std::uint64_t gtotal = parallel_scan<std::uint64_t>(
      ex, "neigh::scan", n, [&](std::size_t i, std::uint64_t& partial, bool final) {
        if (final) go[i] = partial;
        partial += counts[i];
      });
  go[n] = gtotal;
  std::vector<LocalIndex> gidx(gtotal);
  LocalIndex* gi = gidx.data();
  parallel_for(ex, "neigh::fill", n, [&](std::size_t i) {
    std::uint64_t p = go[i];
    for_gather(i, [&](LocalIndex j) { gi[p++] = j; });
    std::sort(gi + go[i], gi + go[i + 1]);
  });

  // 2. Transpose T_j = {i : j in G_i} (sorted by i, built in index order).
  std::vector<std::uint64_t> toff(n + 1, 0);
  std::vector<LocalIndex> tidx(gtotal);
  {
    ScopedTimer t(ex.profiler(), "neigh::transpose");
    for (std::uint64_t k = 0; k < gtotal; ++k) ++toff[gi[k] + 1];
    for (std::size_t i = 0; i < n; ++i) toff[i + 1] += toff[i];
    std::vector<std::uint64_t> fill(toff.begin(), toff.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint64_t k = go[i]; k < go[i + 1]; ++k) tidx[fill[gi[k]]++] = static_cast<LocalIndex>(i);
  }
  const std::uint64_t* to = toff.data();
  const LocalIndex* ti = tidx.data();

  // 3. Symmetric list L_i = G_i U T_i: every j with r_ij < max(rad_i, rad_j), sorted by index.
  auto merge = [=](std::size_t i, auto&& out) {
    std::uint64_t a = go[i], ae = go[i + 1], b = to[i], be = to[i + 1];
    while (a < ae || b < be) {
      if (b == be || (a < ae && gi[a] < ti[b])) out(gi[a++]);
      else if (a == ae || ti[b] < gi[a]) out(ti[b++]);
      else {
        out(gi[a]);
        ++a;
        ++b;
      }
    }
  };
  parallel_for(ex, "neigh::merge", n, [&](std::size_t i) {
    LocalIndex c = 0;
    merge(i, [&](LocalIndex) { ++c; });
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
  parallel_for(ex, "neigh::merge", n, [&](std::size_t i) {
    std::uint64_t p = off[i];
    merge(i, [&](LocalIndex j) { idx[p++] = j; });
  });
}

template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace mote
