// The loop bodies of the device neighbour list (device_neighbours.hpp): binning, the largest
// radius per cell, and the count and fill passes, one index per particle (or cell). They are run by
// device::parallel_for — on a GPU instantiated in backends/cuda/neighbours.cu, in the host
// emulation a serial loop — so the emulated build runs the device list's own logic, not the host's.
//
// Every pair is tested as the host build tests it (core/src/neighbours.cpp): from i's side
// against rad_i, with the periodic shift (or minimum image) that i's cell uses, and from j's
// side against rad_j, each distance summed over d from zero with separate roundings. On the device
// the round-to-nearest intrinsics keep nvcc from fusing them into multiply-adds (HIP maps them to
// the plain operators, so hipcc compiles neighbours.cu with -ffp-contract=off); on the host the
// translation unit that runs these bodies is compiled with -ffp-contract=off, as the host build is.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "mote/core/box.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/core/types.hpp"

namespace mote::device::list_passes {

#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__)
MOTE_INLINE Real add_rn(Real a, Real b) { return __dadd_rn(a, b); }
MOTE_INLINE Real sub_rn(Real a, Real b) { return __dsub_rn(a, b); }
MOTE_INLINE Real mul_rn(Real a, Real b) { return __dmul_rn(a, b); }
#else
MOTE_INLINE Real add_rn(Real a, Real b) { return a + b; }
MOTE_INLINE Real sub_rn(Real a, Real b) { return a - b; }
MOTE_INLINE Real mul_rn(Real a, Real b) { return a * b; }
#endif

// One more particle in a cell: an atomic increment (integer counts, so their order does not matter).
MOTE_INLINE void count_one(std::uint32_t* c) {
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__)
  atomicAdd(c, 1u);
#else
  __atomic_fetch_add(c, 1u, __ATOMIC_RELAXED);
#endif
}

// The grid and the search span of a build.
template <int D>
struct Geometry {
  CellGrid<D> g;
  Box<D> box;
  int reach[D];  // cells each way a particle's candidates span (from the largest radius)
  bool all[D];   // that span covers the whole dimension
  bool cells32;  // every cell's index fits in 32 bits (the ordered fill packs them so)
};

struct Zero {
  std::uint32_t* out;
  MOTE_INLINE void operator()(std::size_t i) const { out[i] = 0; }
};

// Particle i's cell: its linear index as key (x fastest), i as value, and the cell's count.
template <int D>
struct Bin {
  CellGrid<D> g;
  const Real* x[D];
  std::uint64_t* key;
  std::uint32_t* val;
  std::uint32_t* count;
  MOTE_INLINE void operator()(std::size_t i) const {
    std::uint64_t lin = 0;
    for (int d = D - 1; d >= 0; --d) lin = lin * g.ncell[d] + g.coord(d, x[d][i]);
    key[i] = lin;
    val[i] = static_cast<std::uint32_t>(i);
    count_one(count + lin);
  }
};

// rc of cell c: the largest radius among its particles (what the host's gather of that cell uses).
struct CellRadius {
  const std::uint64_t* start;
  const std::uint32_t* parts;
  const Real* rad;
  Real* rc;
  MOTE_INLINE void operator()(std::size_t c) const {
    Real r = 0;
    for (std::uint64_t k = start[c]; k < start[c + 1]; ++k) r = rad[parts[k]] > r ? rad[parts[k]] : r;
    rc[c] = r;
  }
};

// The host's view of candidate cell cj from cell ci whose largest radius is rc: whether cj is in its
// search range, and with which shift of the candidate's coordinates (per dimension), or that the
// dimension uses minimum image (`whole`).
template <int D>
MOTE_INLINE bool host_view(const Geometry<D>& geo, const int* ci, const int* cj, Real rc, Real* shift, bool* whole) {
  for (int d = 0; d < D; ++d) {
    const int nc = geo.g.ncell[d];
    const int k = static_cast<int>(std::ceil(rc / geo.g.cell[d]));
    whole[d] = geo.g.periodic[d] && 2 * k + 1 >= nc;
    shift[d] = 0;
    if (whole[d]) continue;
    int o = cj[d] - ci[d];
    if (geo.g.periodic[d]) {
      if (o > k) o -= nc;
      else if (o < -k) o += nc;
    }
    if (o > k || o < -k) return false;
    const int cd = ci[d] + o;
    if (geo.g.periodic[d]) shift[d] = cd < 0 ? -geo.box.length(d) : (cd >= nc ? geo.box.length(d) : Real(0));
  }
  return true;
}

// The pairs of particle i, as the count and fill passes see them.
template <int D>
struct Pairs {
  Geometry<D> geo;
  const Real* x[D];
  const Real* rad;
  const Real* rc;
  const std::uint64_t* start;
  const std::uint32_t* parts;

  // r^2 as the host's gather of a's cell computes it for candidate b: dx = x_a - (x_b + shift), or
  // the minimum image of x_a - x_b; summed over d from zero.
  MOTE_INLINE Real host_r2(std::size_t a, std::size_t b, const Real* shift, const bool* whole) const {
    Real r2 = 0;
    for (int d = 0; d < D; ++d) {
      Real dx;
      if (whole[d]) dx = geo.box.wrap_dx(d, sub_rn(x[d][a], x[d][b]));
      else dx = sub_rn(x[d][a], add_rn(x[d][b], shift[d]));
      r2 = add_rn(r2, mul_rn(dx, dx));
    }
    return r2;
  }

  // Candidate cell cj (linear index lin) of particle i: take(j) for every j of i's list in it, in
  // the cell's order (index order: the binning is stable).
  template <class Take>
  MOTE_INLINE void cell(std::size_t i, const int* ci, Real rci, Real r2i, const int* cj, std::size_t lin,
                        Take& take) const {
    Real si[3] = {0, 0, 0}, sj[3] = {0, 0, 0};
    bool wi[3] = {false, false, false}, wj[3] = {false, false, false};  // host_view may stop early
    const bool from_i = host_view<D>(geo, ci, cj, rci, si, wi);
    // E_i below needs rad_j^2 > rad_i^2 (it asks r^2 < rad_j^2 and r^2 >= rad_i^2 of one r^2), so
    // a cell whose largest radius squared is at most rad_i^2 gives no E_i pair: skipping its test
    // leaves the list as it was
    const bool from_j = mul_rn(rc[lin], rc[lin]) > r2i && host_view<D>(geo, cj, ci, rc[lin], sj, wj);
    if (!from_i && !from_j) return;
    for (std::uint64_t k = start[lin]; k < start[lin + 1]; ++k) {
      const std::uint32_t j = parts[k];
      if (j == i) continue;
      // G_i: i's gather finds j inside rad_i
      bool in = from_i && host_r2(i, j, si, wi) < r2i;
      if (!in && from_j) {
        // E_i: j's gather finds i inside rad_j but at or beyond rad_i (none where rad_j^2 <= rad_i^2)
        const Real r2j = mul_rn(rad[j], rad[j]);
        if (r2j > r2i) {
          const Real r2 = host_r2(j, i, sj, wj);
          in = r2 < r2j && r2 >= r2i;
        }
      }
      if (in) take(j);
    }
  }

  // The most candidate cells visited in the order of their first particles (Ordered below).
  static constexpr int max_ordered = 27;

  // take(j) for every j of i's list. The candidate cells are visited in the grid's order or, with
  // Ordered and at most max_ordered of them, in the order of their first particles' indices: where
  // the particles are ordered by cell (the solver's Morton order on this grid: each cell a run of
  // consecutive indices), that writes the list already sorted.
  template <bool Ordered, class Take>
  MOTE_INLINE void scan(std::size_t i, Take&& take) const {
    int ci[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) ci[d] = geo.g.coord(d, x[d][i]);
    std::size_t lin_i = 0;
    for (int d = D - 1; d >= 0; --d) lin_i = lin_i * geo.g.ncell[d] + ci[d];
    const Real rci = rc[lin_i], r2i = mul_rn(rad[i], rad[i]);
    int span = 1;
    for (int d = 0; d < D; ++d) {
      if (geo.all[d]) {
        lo[d] = 0;
        hi[d] = geo.g.ncell[d] - 1;
      } else {
        lo[d] = ci[d] - geo.reach[d];
        hi[d] = ci[d] + geo.reach[d];
        if (!geo.g.periodic[d]) {
          lo[d] = lo[d] < 0 ? 0 : lo[d];
          hi[d] = hi[d] > geo.g.ncell[d] - 1 ? geo.g.ncell[d] - 1 : hi[d];
        }
      }
      span *= hi[d] - lo[d] + 1;
    }
    // the candidate cells in the grid's order (each once: a span that would wrap onto itself is
    // the whole dimension, `all`): visit(cj, lin)
    auto each_cell = [&](auto&& visit) {
      int o[3] = {0, 0, 0};
      for (o[2] = lo[2]; o[2] <= hi[2]; ++o[2])
        for (o[1] = lo[1]; o[1] <= hi[1]; ++o[1])
          for (o[0] = lo[0]; o[0] <= hi[0]; ++o[0]) {
            int cj[3] = {0, 0, 0};
            std::size_t lin = 0;
            for (int d = D - 1; d >= 0; --d) {
              int c = o[d];
              if (c < 0) c += geo.g.ncell[d];
              else if (c >= geo.g.ncell[d]) c -= geo.g.ncell[d];
              cj[d] = c;
              lin = lin * geo.g.ncell[d] + c;
            }
            visit(cj, lin);
          }
    };
    if constexpr (Ordered) {
      if (span <= max_ordered && geo.cells32) {
        // the non-empty cells by their first particle's index (insertion as they come), then
        // visited: one 64-bit word a cell, the first particle's index above the cell's below (first
        // particles differ, so the words sort as those indices do)
        std::uint64_t order[max_ordered] = {};  // set before read; nvcc's front end cannot tell
        int m = 0;
        each_cell([&](const int*, std::size_t lin) {
          if (start[lin] == start[lin + 1]) return;
          const std::uint64_t w = static_cast<std::uint64_t>(parts[start[lin]]) << 32 | lin;
          int k = m++;
          for (; k > 0 && order[k - 1] > w; --k) order[k] = order[k - 1];
          order[k] = w;
        });
        for (int k = 0; k < m; ++k) {
          int cj[3] = {0, 0, 0};
          const std::size_t lin = order[k] & 0xffffffffu;
          std::size_t rest = lin;
          for (int d = 0; d < D; ++d) {
            cj[d] = static_cast<int>(rest % geo.g.ncell[d]);
            rest /= geo.g.ncell[d];
          }
          cell(i, ci, rci, r2i, cj, lin, take);
        }
        return;
      }
    }
    each_cell([&](const int* cj, std::size_t lin) { cell(i, ci, rci, r2i, cj, lin, take); });
  }
};

template <int D>
struct Count {
  Pairs<D> p;
  std::uint32_t* count;
  MOTE_INLINE void operator()(std::size_t i) const {
    std::uint32_t c = 0;
    p.template scan<false>(i, [&](std::uint32_t) { ++c; });
    count[i] = c;
  }
};

// i's list into row, its first cap entries (all of them where cap is at least its length), and
// the list's whole length returned; unsorted set where the entries written came out of index order.
template <int D>
MOTE_INLINE std::uint32_t write_list(const Pairs<D>& p, std::size_t i, LocalIndex* row, std::uint32_t cap,
                                     Real& unsorted) {
  std::uint32_t w = 0, prev = 0;
  bool down = false;
  p.template scan<true>(i, [&](std::uint32_t j) {
    if (w < cap) {
      down = down || (w > 0 && j < prev);
      prev = j;
      row[w] = j;
    }
    ++w;
  });
  unsorted = down ? Real(1) : Real(0);
  return w;
}

// Writes i's list at off[i] (the count pass sized it) and flags it (unsorted[i] = 1) where it came
// out of index order.
template <int D>
struct Fill {
  Pairs<D> p;
  const std::uint64_t* off;
  LocalIndex* idx;
  Real* unsorted;
  MOTE_INLINE void operator()(std::size_t i) const { write_list(p, i, idx + off[i], 0xffffffffu, unsorted[i]); }
};

// The count and the fill in one pass, for a build that knows a bound on the lists' lengths (the
// last build's longest, with a margin): i's list into row i of a padded array of cap entries a
// row, its whole length into count[i] even beyond cap (the build then falls back to Fill), and
// unsorted[i] as Fill's where it fitted.
template <int D>
struct FillPadded {
  Pairs<D> p;
  std::uint32_t cap;
  LocalIndex* pad;
  std::uint32_t* count;
  Real* unsorted;
  MOTE_INLINE void operator()(std::size_t i) const { count[i] = write_list(p, i, pad + i * cap, cap, unsorted[i]); }
};

// Entry t of the padded array (row t / cap, place t % cap) to its place in the CSR list, where the
// row's list reaches it: one index per padded entry, so neighbouring threads read and write
// neighbouring words (a GPU's loads and stores of a warp coalesce).
struct Compact {
  const LocalIndex* pad;
  std::uint32_t cap;
  const std::uint64_t* off;
  LocalIndex* idx;
  MOTE_INLINE void operator()(std::size_t t) const {
    const std::size_t i = t / cap, k = t - i * cap;
    if (k < off[i + 1] - off[i]) idx[off[i] + k] = pad[t];
  }
};

}  // namespace mote::device::list_passes
