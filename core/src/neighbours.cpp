// Cell-linked list and cached CSR neighbour list (see neighbours.hpp).
#include "mote/core/neighbours.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__AVX__)
// GCC 12's AVX-512 intrinsics self-initialise dummy operands (GCC bug 105593): silenced for the
// header's text alone, as in mote/core/simd.hpp
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif
#include <sstream>
#include <tuple>
#include <utility>

#include "mote/core/parallel.hpp"

namespace mote {

namespace {

// Bits l of `in` and `far` for the W candidates m0 + l of a gather buffer: r^2 < r2max, and
// r^2 >= the candidate's own squared radius. AVX-512 or AVX compares where the build has them
// (8 doubles, or 4 doubles or 8 floats per instruction), a plain loop otherwise; all give the
// same bits (separate multiplies and adds: this file is compiled without contraction).
template <int D, int W>
inline void block_bits(const Real* xi, const Real* const* bx, const Real* brad2, std::size_t m0, Real r2max,
                       unsigned& in, unsigned& far) {
#if defined(__AVX512F__) && !defined(MOTE_USE_FLOAT)
  if constexpr (W == 8) {  // one 512-bit register per block, the compares straight into masks
    __m512d r2 = _mm512_setzero_pd();
    for (int d = 0; d < D; ++d) {
      const __m512d dx = _mm512_sub_pd(_mm512_set1_pd(xi[d]), _mm512_loadu_pd(bx[d] + m0));
      r2 = _mm512_add_pd(r2, _mm512_mul_pd(dx, dx));
    }
    in = _mm512_cmp_pd_mask(r2, _mm512_set1_pd(r2max), _CMP_LT_OQ);
    far = _mm512_cmp_pd_mask(r2, _mm512_loadu_pd(brad2 + m0), _CMP_GE_OQ);
    return;
  }
#endif
#if defined(__AVX__)
  constexpr int L = static_cast<int>(32 / sizeof(Real));  // lanes per 256-bit register
  static_assert(W % L == 0, "block of whole registers");
  in = far = 0;
  for (int h = 0; h < W / L; ++h) {
    const std::size_t m = m0 + static_cast<std::size_t>(h * L);
#ifndef MOTE_USE_FLOAT
    {
      __m256d r2 = _mm256_setzero_pd();
      for (int d = 0; d < D; ++d) {
        const __m256d dx = _mm256_sub_pd(_mm256_set1_pd(xi[d]), _mm256_loadu_pd(bx[d] + m));
        r2 = _mm256_add_pd(r2, _mm256_mul_pd(dx, dx));
      }
      in |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r2, _mm256_set1_pd(r2max), _CMP_LT_OQ))) << (h * L);
      far |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r2, _mm256_loadu_pd(brad2 + m), _CMP_GE_OQ))) << (h * L);
    }
#else
    {
      __m256 r2 = _mm256_setzero_ps();
      for (int d = 0; d < D; ++d) {
        const __m256 dx = _mm256_sub_ps(_mm256_set1_ps(xi[d]), _mm256_loadu_ps(bx[d] + m));
        r2 = _mm256_add_ps(r2, _mm256_mul_ps(dx, dx));
      }
      in |= static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(r2, _mm256_set1_ps(r2max), _CMP_LT_OQ))) << (h * L);
      far |= static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(r2, _mm256_loadu_ps(brad2 + m), _CMP_GE_OQ))) << (h * L);
    }
#endif
  }
#else
  in = far = 0;
  for (int l = 0; l < W; ++l) {
    Real r2 = 0;
    for (int d = 0; d < D; ++d) {
      const Real dx = xi[d] - bx[d][m0 + l];
      r2 += dx * dx;
    }
    in |= static_cast<unsigned>(r2 < r2max) << l;
    far |= static_cast<unsigned>(r2 >= brad2[m0 + l]) << l;
  }
#endif
}


// Stable LSD radix sort of (key, index) pairs by key, a byte at a time, skipping the bytes in
// which all keys agree (a single phase's group bits, the high bits of a small grid): the cell
// keys of a step take two or three passes where a comparison sort took log2(n). `tmp` has room
// for the range; stability keeps equal keys in index order, as the pairs' own order would.
inline void radix_sort_keys(std::pair<std::uint64_t, LocalIndex>* a, std::pair<std::uint64_t, LocalIndex>* e,
                            std::pair<std::uint64_t, LocalIndex>* tmp) {
  const std::size_t n = static_cast<std::size_t>(e - a);
  if (n < 2) return;
  std::uint64_t differ = 0;
  for (std::size_t k = 1; k < n; ++k) differ |= a[k].first ^ a[0].first;
  auto* src = a;
  auto* dst = tmp;
  for (int shift = 0; shift < 64; shift += 8) {
    if (((differ >> shift) & 0xff) == 0) continue;
    std::size_t count[257] = {0};
    for (std::size_t k = 0; k < n; ++k) ++count[((src[k].first >> shift) & 0xff) + 1];
    for (int b = 0; b < 256; ++b) count[b + 1] += count[b];
    for (std::size_t k = 0; k < n; ++k) dst[count[(src[k].first >> shift) & 0xff]++] = src[k];
    std::swap(src, dst);
  }
  if (src != a) std::copy(src, src + n, a);
}

// One particle's pass over a cell's candidate buffer: for block b (candidates b W .. b W + W),
// inb[b] gets the bits inside r2max (the particle itself, at buffer slot `self`, excluded) and
// exb[b] those also at or beyond the candidate's far2 (just below its squared radius: see the
// bin pass). Returns the number inside. A
// function of its own taking everything by value, so the pointers and counters stay in
// registers (byte stores may alias anything reached through a reference).
template <int D, int W>
inline unsigned scan_blocks(const Real* xi_in, const Real* const* bx_in, const Real* brad2, std::size_t nb,
                            std::size_t nbp, Real r2max, std::size_t self, const bool* whole_in, const Box<D>& box,
                            std::uint8_t* inb, std::uint8_t* exb) {
  Real xi[D];
  const Real* bx[D];
  bool whole[D], any_whole = false;
  for (int d = 0; d < D; ++d) {
    xi[d] = xi_in[d];
    bx[d] = bx_in[d];
    whole[d] = whole_in[d];
    any_whole = any_whole || whole[d];
  }
  const std::size_t nblk = nbp / W;
  if (!any_whole) {
    // common case: straight distances (the padding's overflow to inf compares false)
    for (std::size_t b = 0; b < nblk; ++b) {
      unsigned in, far;
      block_bits<D, W>(xi, bx, brad2, b * W, r2max, in, far);
      inb[b] = static_cast<std::uint8_t>(in);
      exb[b] = static_cast<std::uint8_t>(in & far);
    }
  } else {
    for (std::size_t b = 0; b < nblk; ++b) {
      unsigned in = 0, far = 0;
      for (int l = 0; l < W; ++l) {
        const std::size_t m = b * W + static_cast<std::size_t>(l);
        Real r2 = 0;
        for (int d = 0; d < D; ++d) {
          Real dx = xi[d] - bx[d][m];
          if (whole[d]) dx = box.wrap_dx(d, dx);
          r2 += dx * dx;
        }
        in |= static_cast<unsigned>(r2 < r2max && m < nb) << l;
        far |= static_cast<unsigned>(r2 >= brad2[m]) << l;
      }
      inb[b] = static_cast<std::uint8_t>(in);
      exb[b] = static_cast<std::uint8_t>(in & far);
    }
  }
  const std::uint8_t keep = static_cast<std::uint8_t>(~(1u << (self % W)));
  inb[self / W] &= keep;
  exb[self / W] &= keep;
  unsigned cnt = 0;
  std::size_t b = 0;
  for (; b + 8 <= nblk; b += 8) {
    std::uint64_t w;
    std::memcpy(&w, inb + b, 8);
    cnt += static_cast<unsigned>(__builtin_popcountll(w));
  }
  for (; b < nblk; ++b) cnt += static_cast<unsigned>(__builtin_popcount(inb[b]));
  return cnt;
}

// One span of candidate cells [m0, m1) of the cell-ordered arrays, shifted by its periodic image:
// the candidates closer than sqrt(cut2) to the box [blo, bhi] (every one where `own`, no cut in a
// `whole` dimension) are written to bx, brad2 (their far2 thresholds) and bj (particle indices) from slot
// nb, branch-free (every candidate is written, and the slot advances only past the kept ones).
// Returns the new nb. The plain form; compact_span and compact_span4 below do the same
// operations in the same order in SIMD registers.
template <int D>
inline std::size_t compact_span_scalar(const Real* const* xs, const Real* far2, const LocalIndex* cparts, LocalIndex m0,
                                       LocalIndex m1, const Real* shift, const Real* blo, const Real* bhi,
                                       const bool* whole, bool own, Real cut2, Real* const* bx, Real* brad2,
                                       LocalIndex* bj, std::size_t nb) {
  for (LocalIndex m = m0; m < m1; ++m) {
    Real q[D], t2 = 0;
    for (int d = 0; d < D; ++d) {
      q[d] = xs[d][m] + shift[d];
      const Real lo_gap = blo[d] - q[d], hi_gap = q[d] - bhi[d];
      Real t = lo_gap > hi_gap ? lo_gap : hi_gap;
      t = (t > 0 && !whole[d]) ? t : Real(0);
      t2 += t * t;
    }
    for (int d = 0; d < D; ++d) bx[d][nb] = q[d];
    brad2[nb] = far2[m];
    bj[nb] = cparts[m];
    nb += (own || t2 < cut2) ? 1 : 0;
  }
  return nb;
}

#if defined(__AVX512F__) && defined(__AVX512VL__) && !defined(MOTE_USE_FLOAT)
// compact_span_scalar eight candidates at a time, compacted in registers and stored whole (the
// rows have W slots of room past the last candidate). A function of its own taking everything by
// value: the intrinsic stores may alias anything, so pointers reached through references or
// thread-locals were reloaded after every store.
template <int D>
inline std::size_t compact_span(const Real* const* xs_in, const Real* far2, const LocalIndex* cparts, LocalIndex m0,
                                LocalIndex m1, const Real* shift, const Real* blo, const Real* bhi,
                                const bool* whole_in, bool own, Real cut2, Real* const* bx_in, Real* brad2,
                                LocalIndex* bj, std::size_t nb) {
  const Real* xs[D];
  Real* bx[D];
  __m512d vshift[D], vlo[D], vhi[D];
  bool whole[D];
  for (int d = 0; d < D; ++d) {
    xs[d] = xs_in[d];
    bx[d] = bx_in[d];
    vshift[d] = _mm512_set1_pd(shift[d]);
    vlo[d] = _mm512_set1_pd(blo[d]);
    vhi[d] = _mm512_set1_pd(bhi[d]);
    whole[d] = whole_in[d];
  }
  const __m512d zero = _mm512_setzero_pd(), vcut = _mm512_set1_pd(cut2);
  for (LocalIndex m = m0; m < m1; m += 8) {
    const unsigned left = m1 - m;
    const __mmask8 live = static_cast<__mmask8>(left >= 8 ? 0xffu : (1u << left) - 1);
    __m512d t2 = zero;
    __m512d q[D];
    for (int d = 0; d < D; ++d) {
      q[d] = _mm512_add_pd(_mm512_maskz_loadu_pd(live, xs[d] + m), vshift[d]);
      const __m512d gap = _mm512_max_pd(_mm512_sub_pd(vlo[d], q[d]), _mm512_sub_pd(q[d], vhi[d]));
      const __m512d t = whole[d] ? zero : _mm512_max_pd(gap, zero);
      t2 = _mm512_add_pd(t2, _mm512_mul_pd(t, t));
    }
    const __mmask8 keep = own ? live : static_cast<__mmask8>(live & _mm512_cmp_pd_mask(t2, vcut, _CMP_LT_OQ));
    for (int d = 0; d < D; ++d) _mm512_storeu_pd(bx[d] + nb, _mm512_maskz_compress_pd(keep, q[d]));
    _mm512_storeu_pd(brad2 + nb, _mm512_maskz_compress_pd(keep, _mm512_maskz_loadu_pd(live, far2 + m)));
    const __m256i j = _mm256_maskz_loadu_epi32(live, cparts + m);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(bj + nb), _mm256_maskz_compress_epi32(keep, j));
    nb += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  return nb;
}
#endif

#if defined(__AVX2__)
// compress8[mask]: the positions of mask's set bits in increasing order, then zeros (the lane
// permutation that packs a block's selected candidates to its front).
struct Compress8 {
  alignas(64) std::uint8_t t[256][8];
  Compress8() {
    for (unsigned mask = 0; mask < 256; ++mask) {
      int k = 0;
      for (int l = 0; l < 8; ++l) t[mask][l] = 0;
      for (int l = 0; l < 8; ++l)
        if (mask & (1u << l)) t[mask][k++] = static_cast<std::uint8_t>(l);
    }
  }
  const std::uint8_t* operator[](unsigned mask) const { return t[mask]; }
};
const Compress8 compress8;

#if !defined(__AVX512F__) && !defined(MOTE_USE_FLOAT)
struct Compress4 {  // for a 4-bit mask: 32-bit lane indices that pack its doubles / its words
  alignas(32) std::int32_t pd[16][8];
  alignas(32) std::int32_t w[16][8];
  Compress4() {
    for (unsigned mask = 0; mask < 16; ++mask) {
      int k = 0;
      for (int l = 0; l < 8; ++l) pd[mask][l] = w[mask][l] = 0;
      for (int l = 0; l < 4; ++l)
        if (mask & (1u << l)) {
          pd[mask][2 * k] = 2 * l;
          pd[mask][2 * k + 1] = 2 * l + 1;
          w[mask][k++] = l;
        }
    }
  }
};
const Compress4 compress4;

// compact_span_scalar four candidates at a time on AVX2 (separate multiplies and adds, max as its
// compare-and-select), the kept lanes packed to the front by one lane permutation per row and
// stored whole (the rows have W >= 4 slots of room past the last candidate), the tail of fewer
// than four by compact_span_scalar itself. Everything by value, as compact_span.
template <int D>
inline std::size_t compact_span4(const Real* const* xs_in, const Real* far2, const LocalIndex* cparts, LocalIndex m0,
                                 LocalIndex m1, const Real* shift, const Real* blo, const Real* bhi,
                                 const bool* whole_in, bool own, Real cut2, Real* const* bx_in, Real* brad2,
                                 LocalIndex* bj, std::size_t nb) {
  static_assert(sizeof(LocalIndex) == 4, "32-bit particle indices");
  const Real* xs[D];
  Real* bx[D];
  __m256d vshift[D], vlo[D], vhi[D];
  bool whole[D];
  for (int d = 0; d < D; ++d) {
    xs[d] = xs_in[d];
    bx[d] = bx_in[d];
    vshift[d] = _mm256_set1_pd(shift[d]);
    vlo[d] = _mm256_set1_pd(blo[d]);
    vhi[d] = _mm256_set1_pd(bhi[d]);
    whole[d] = whole_in[d];
  }
  const __m256d zero = _mm256_setzero_pd(), vcut = _mm256_set1_pd(cut2);
  LocalIndex m = m0;
  for (; m + 4 <= m1; m += 4) {
    __m256d t2 = zero, q[D];
    for (int d = 0; d < D; ++d) {
      q[d] = _mm256_add_pd(_mm256_loadu_pd(xs[d] + m), vshift[d]);
      const __m256d gap = _mm256_max_pd(_mm256_sub_pd(vlo[d], q[d]), _mm256_sub_pd(q[d], vhi[d]));
      const __m256d t = whole[d] ? zero : _mm256_max_pd(gap, zero);
      t2 = _mm256_add_pd(t2, _mm256_mul_pd(t, t));
    }
    const unsigned keep = own ? 0xfu : static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(t2, vcut, _CMP_LT_OQ)));
    const __m256i ppd = _mm256_load_si256(reinterpret_cast<const __m256i*>(compress4.pd[keep]));
    for (int d = 0; d < D; ++d)
      _mm256_storeu_pd(bx[d] + nb, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(q[d]), ppd)));
    const __m256d r2 = _mm256_loadu_pd(far2 + m);
    _mm256_storeu_pd(brad2 + nb, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(r2), ppd)));
    const __m256i j = _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cparts + m)));
    const __m256i pw = _mm256_load_si256(reinterpret_cast<const __m256i*>(compress4.w[keep]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(bj + nb), _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(j, pw)));
    nb += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  return compact_span_scalar<D>(xs, far2, cparts, m, m1, shift, blo, bhi, whole, own, cut2, bx, brad2, bj, nb);
}
#define MOTE_HAVE_COMPACT_SPAN4 1
#endif
#endif

}  // namespace

template <int D>
CellGrid<D> NeighbourList<D>::make_grid(const ExecutionSpace& ex, const Real* const x[D],
                                        const Real* rad, std::size_t n, const Box<D>& box) {
  const Real rmax = parallel_reduce<Max<Real>>(
      ex, "neigh::rmax", n, [&](std::size_t i, Real& m) { m = rad[i] > m ? rad[i] : m; });
  const Real rmin = parallel_reduce<Min<Real>>(
      ex, "neigh::rmax", n, [&](std::size_t i, Real& m) { m = rad[i] < m ? rad[i] : m; });
  Real lo[D], hi[D];
  for (int d = 0; d < D; ++d) {
    lo[d] = box.lo[d];
    hi[d] = box.hi[d];
    if (box.periodic[d]) continue;
    const Real* xd = x[d];
    lo[d] = parallel_reduce<Min<Real>>(ex, "neigh::bounds", n,
                                       [&](std::size_t i, Real& m) { m = xd[i] < m ? xd[i] : m; });
    hi[d] = parallel_reduce<Max<Real>>(ex, "neigh::bounds", n,
                                       [&](std::size_t i, Real& m) { m = xd[i] > m ? xd[i] : m; });
  }
  return grid_for(rmax, rmin, lo, hi, n, box);
}

template <int D>
CellGrid<D> NeighbourList<D>::grid_for(Real rmax, Real rmin, const Real* xlo, const Real* xhi, std::size_t n,
                                       const Box<D>& box) {
  if (n > max_particles) {
    std::ostringstream os;
    os << "neighbour search: " << n << " particles in one list, more than its 32-bit particle and cell "
       << "indices hold (at most " << max_particles << "): split the particles into domains";
    throw std::runtime_error(os.str());
  }
  CellGrid<D> g;
  // Where the radii differ by less than a factor of 2 (a box after the first steps, the MHD
  // slab), cells of the largest radius: every particle searches one cell each way (27 in 3D);
  // cells of the smallest radius made it search two each way (125 cells of nearly the same size),
  // which tripled the build of a disordered box (mote-bench --set setup.vrandom=1: list builds
  // 1.9e5 -> 4.2e5 particles/s). Where they differ more (discs), cells of the smallest radius,
  // but no smaller than an eighth of the largest, so dense regions are not swamped by candidates
  // from cells sized for the sparse ones. Each particle searches ceil(rad/cell) cells each way.
  const Real target = rmin >= Real(0.5) * rmax ? rmax : std::max(rmin, Real(0.125) * rmax);
  for (int d = 0; d < D; ++d) {
    g.periodic[d] = box.periodic[d];
    const Real lo = xlo[d], hi = xhi[d];
    if (box.periodic[d] && !(rmax < Real(0.5) * (hi - lo))) {
      std::ostringstream os;
      os << "neighbour search: search radius " << rmax << " reaches half the periodic box length "
         << (hi - lo) << " in dimension " << d
         << " (smoothing lengths too large for the box: use more particles or a larger box)";
      throw std::runtime_error(os.str());
    }
    const Real len = std::max(hi - lo, Real(1e-30));
    const int nc = target > 0 ? floor_to_range(len / target, 1, 1 << 20) : 1;
    g.lo[d] = lo;
    g.ncell[d] = nc;
    g.cell[d] = box.periodic[d] ? len / nc : std::max(len / nc, target);
  }
  // Keep the number of cells proportional to n (sparse open domains), halving the dimension with
  // the most cells each time: a particle far out along one axis stretches only that one, and
  // halving every dimension at once coarsened the cluster's too (20000 particles in a unit cube
  // and one 1e4 away along x: 14138 x 2 x 2 cells, the serial build 0.117 s; now 442 x 11 x 11,
  // 0.042 s; one 1e13 away: 65536 x 1 x 1 cells, 0.361 s, against 512 x 11 x 11, 0.042 s).
  while (g.ncells() > 4 * n + 64) {
    int dm = 0;
    for (int d = 1; d < D; ++d)
      if (g.ncell[d] > g.ncell[dm]) dm = d;
    g.ncell[dm] = (g.ncell[dm] + 1) / 2;
    g.cell[dm] = box.periodic[dm] ? box.length(dm) / g.ncell[dm] : g.cell[dm] * 2;
  }
  return g;
}

template <int D>
std::vector<LocalIndex> NeighbourList<D>::morton_order(const ExecutionSpace& ex,
                                                       const Real* const x[D], std::size_t n,
                                                       const CellGrid<D>& grid, const std::int8_t* group) {
  // (group, key, index) packed into (group << 60 | key, index): the grid has at most 2^20 cells a
  // side, so a key takes at most 60 bits, and groups in [0, 15] (gas 1, dust 7) fit above it.
  bool packable = true;
  if (group)
    for (std::size_t i = 0; i < n && packable; ++i) packable = group[i] >= 0 && group[i] <= 15;
  std::vector<LocalIndex> order(n);
  if (!packable) {
    std::vector<std::tuple<std::int8_t, std::uint64_t, LocalIndex>> keys(n);
    parallel_for(ex, "neigh::morton_keys", n, [&](std::size_t i) {
      int c[D];
      for (int d = 0; d < D; ++d) c[d] = grid.coord(d, x[d][i]);
      keys[i] = {group ? group[i] : std::int8_t(0), morton_key<D>(c), static_cast<LocalIndex>(i)};
    });
    ScopedTimer t(ex.profiler(), "neigh::sort");
    std::sort(keys.begin(), keys.end());  // (group, key, index) are unique: deterministic
    for (std::size_t k = 0; k < n; ++k) order[k] = std::get<2>(keys[k]);
    return order;
  }
  using Key = std::pair<std::uint64_t, LocalIndex>;
  std::vector<Key> keys(n);
  parallel_for(ex, "neigh::morton_keys", n, [&](std::size_t i) {
    int c[D];
    for (int d = 0; d < D; ++d) c[d] = grid.coord(d, x[d][i]);
    const std::uint64_t gr = group ? static_cast<std::uint64_t>(group[i]) : 0;
    keys[i] = {gr << 60 | morton_key<D>(c), static_cast<LocalIndex>(i)};
  });
  {
    // one slice per thread sorted in parallel, then merged: the keys are unique, so the result is
    // the one sorted order whatever the number of slices
    ScopedTimer t(ex.profiler(), "neigh::sort");
    const std::size_t ns = static_cast<std::size_t>(std::max(1, std::min(ex.concurrency(), 64)));
    // where slice s begins, as a pointer: the last slice ends one past the keys, a pointer that
    // may be formed but not dereferenced (&*keys.end() would be undefined)
    auto edge = [&](std::size_t s) { return keys.data() + n * s / ns; };
    std::vector<Key> tmp(n);
    detail::run_chunks(ex, ns, [&](std::size_t s) {
      radix_sort_keys(edge(s), edge(s + 1), tmp.data() + (edge(s) - keys.data()));
    });
    for (std::size_t w = 1; w < ns; w *= 2)
      for (std::size_t s = 0; s + w < ns; s += 2 * w)
        std::inplace_merge(edge(s), edge(s + w), edge(std::min(s + 2 * w, ns)));
  }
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
  // Particles whose cells hold contiguous, ascending index ranges (after Morton reordering) get
  // their gather lists in index order by visiting neighbour cells in order of their first index;
  // otherwise each list is sorted after the fill.
  bool contiguous = true;
  for (std::size_t c = 0; c < nc && contiguous; ++c)
    for (LocalIndex k = cstart[c]; k + 1 < cstart[c + 1]; ++k)
      if (cparts[k + 1] != cparts[k] + 1) {
        contiguous = false;
        break;
      }

  // Cell-ordered copies of positions and radii, so candidate cells are contiguous in memory.
  //
  // far2[k] is the threshold of the extras' test (below): i hands itself to candidate j when
  // r_ij^2, as i's side computes it, is at least far2[j]. Across a periodic boundary the two sides
  // compute r_ij^2 differently (x_i - (x_j + L) and x_j - (x_i - L) round differently, and a cell
  // whose search spans the whole box takes the minimum image instead), so a threshold of exactly
  // rad_j^2 would miss the pair seen inside rad_j from i and outside it from j: listed by i, not
  // by j. far2 lies below rad_j^2 by more than the two sides can differ: per dimension the images'
  // |dx| differ by at most 2u(X + r) (u the unit roundoff, X >= |x| + |x + shift| for every image),
  // so the squares by 4u r (X + r), and the roundings of the squares and the sum add 2 D u r^2;
  // 8 D eps (X + r) r is more than twice the sum of those (eps = 2u). A pair so handed over that j
  // lists from its own side as well is kept once by the fill, so the list is exactly
  // {j : r_ij < rad_i seen from i, or r_ij < rad_j seen from j}, the device list's rule. Without
  // a periodic dimension both sides round alike and far2 is rad_j^2.
  Real X = 0;
  for (int d = 0; d < D; ++d)
    if (box.periodic[d]) X = std::max(X, 2 * std::max(std::fabs(box.lo[d]), std::fabs(box.hi[d])) + box.length(d));
  const Real tol = X > 0 ? 8 * D * std::numeric_limits<Real>::epsilon() : Real(0);
  std::vector<Real> xs[D];
  std::vector<Real> rs(n), far2(n);
  for (int d = 0; d < D; ++d) xs[d].resize(n);
  parallel_for(ex, "neigh::bin", n, [&](std::size_t k) {
    for (int d = 0; d < D; ++d) xs[d][k] = x[d][cparts[k]];
    const Real r = rad[cparts[k]];
    rs[k] = r;
    far2[k] = r * r - tol * (X + r) * r;
  });

  // Gather pass over one cell: for each particle i of cell c, calls emit(i, k, cand, nbp, scan),
  // where scan(inb, exb) writes a byte per block of W candidates of the cell's buffer (particle
  // indices cand[b W .. b W + W)) and returns the number inside: bit l of inb[b] says r_ij < rad_i
  // (j != i) for candidate b W + l, bit l of exb[b] that it is also at or beyond the candidate's
  // far2 (so i is handed to E_cand). Candidates of all cells within ceil(max rad in c / cell),
  // less those out of reach of the cell's particles (below), are copied with their periodic image
  // shift into a contiguous buffer (their indices also into `kept`), padded to a whole block
  // with far-away points, so the distance loop needs no wrapping (minimum image is used only in a
  // dimension whose search range spans the whole periodic box) and compiles to SIMD compares; the
  // bits are kept a byte per block, so the fill pays for a list entry only where there is one.
  constexpr int W = 8;
  struct Span {
    LocalIndex begin, end;
    Real shift[D];
  };
  auto gather_cell = [&](std::size_t c, std::vector<LocalIndex>& kept, auto&& emit) {
    const LocalIndex cb = cstart[c], ce = cstart[c + 1];
    if (cb == ce) return;
    thread_local std::vector<Span> spans;
    thread_local std::vector<Real> bx[3];
    thread_local std::vector<Real> brad2;  // candidates' far2 (their squared radii, less the rounding margin)
    Real rc = 0;
    for (LocalIndex k = cb; k < ce; ++k) rc = rs[k] > rc ? rs[k] : rc;
    int cc[3] = {0, 0, 0};
    {
      std::size_t rem = c;
      for (int d = 0; d < D; ++d) {
        cc[d] = static_cast<int>(rem % g.ncell[d]);
        rem /= g.ncell[d];
      }
    }
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    bool whole[D];
    for (int d = 0; d < D; ++d) {
      const int k = static_cast<int>(std::ceil(rc / g.cell[d]));
      whole[d] = g.periodic[d] && 2 * k + 1 >= g.ncell[d];
      if (whole[d]) {
        lo[d] = 0;
        hi[d] = g.ncell[d] - 1;
      } else {
        lo[d] = cc[d] - k;
        hi[d] = cc[d] + k;
        if (!g.periodic[d]) {
          lo[d] = std::max(lo[d], 0);
          hi[d] = std::min(hi[d], g.ncell[d] - 1);
        }
      }
    }
    spans.clear();
    int o[3] = {0, 0, 0};
    for (o[2] = lo[2]; o[2] <= hi[2]; ++o[2])
      for (o[1] = lo[1]; o[1] <= hi[1]; ++o[1])
        for (o[0] = lo[0]; o[0] <= hi[0]; ++o[0]) {
          std::size_t lin = 0;
          Span sp;
          for (int d = D - 1; d >= 0; --d) {
            int cd = o[d];
            sp.shift[d] = 0;
            if (g.periodic[d] && !whole[d]) {
              if (cd < 0) {
                cd += g.ncell[d];
                sp.shift[d] = -box.length(d);
              } else if (cd >= g.ncell[d]) {
                cd -= g.ncell[d];
                sp.shift[d] = box.length(d);
              }
            }
            lin = lin * g.ncell[d] + cd;
          }
          sp.begin = cstart[lin];
          sp.end = cstart[lin + 1];
          if (sp.begin < sp.end) spans.push_back(sp);
        }
    if (contiguous)
      std::sort(spans.begin(), spans.end(),
                [&](const Span& a, const Span& b) { return cparts[a.begin] < cparts[b.begin]; });
    // The buffer holds only the candidates that can be inside some rad_i of the cell: those
    // closer than rc to the bounding box of the cell's own particles (in a dimension whose range
    // spans the whole periodic box, the minimum image is used later: no cut there). Where rc is
    // below the cell size, this drops the corners of the 3^D cells. The cut keeps a margin of
    // 1e-9 in r^2 over the rounding of the distance tests; the cell's own particles are always kept.
    Real blo[D], bhi[D];
    for (int d = 0; d < D; ++d) {
      blo[d] = bhi[d] = xs[d][cb];
      for (LocalIndex k = cb + 1; k < ce; ++k) {
        blo[d] = xs[d][k] < blo[d] ? xs[d][k] : blo[d];
        bhi[d] = xs[d][k] > bhi[d] ? xs[d][k] : bhi[d];
      }
    }
    const Real cut2 = rc * rc * (1 + Real(1e-9));
    std::size_t nmax = 0, self_base = 0;  // self_base: where cell c itself (shift 0, listed once) starts
    for (const Span& sp : spans) nmax += sp.end - sp.begin;
    kept.resize(nmax + W);  // the candidates' indices, written straight into the fill's copy
    LocalIndex* bj = kept.data();
    if (brad2.size() < nmax + W) {
      for (int d = 0; d < D; ++d) bx[d].resize(nmax + W);
      brad2.resize(nmax + W);
    }
    std::size_t nb = 0;
    for (const Span& sp : spans) {
      const bool own = sp.begin == cb;
      if (own) self_base = nb;
      const Real* xsp[D];
      Real* bxp[D];
      for (int d = 0; d < D; ++d) {
        xsp[d] = xs[d].data();
        bxp[d] = bx[d].data();
      }
#if defined(__AVX512F__) && defined(__AVX512VL__) && !defined(MOTE_USE_FLOAT)
      nb = compact_span<D>(xsp, far2.data(), cparts, sp.begin, sp.end, sp.shift, blo, bhi, whole, own, cut2, bxp,
                           brad2.data(), bj, nb);
#elif defined(MOTE_HAVE_COMPACT_SPAN4)
      nb = compact_span4<D>(xsp, far2.data(), cparts, sp.begin, sp.end, sp.shift, blo, bhi, whole, own, cut2, bxp,
                            brad2.data(), bj, nb);
#else
      nb = compact_span_scalar<D>(xsp, far2.data(), cparts, sp.begin, sp.end, sp.shift, blo, bhi, whole, own, cut2,
                                  bxp, brad2.data(), bj, nb);
#endif
    }
    const std::size_t nbp = (nb + W - 1) / W * W;
    for (std::size_t m = nb; m < nbp; ++m) {  // padding: never inside anyone's radius
      for (int d = 0; d < D; ++d) bx[d][m] = std::numeric_limits<Real>::max();
      brad2[m] = 0;
      bj[m] = 0;
    }
    kept.resize(nbp);  // shrinks in place: bj stays valid
    const Real* bxp[D];
    for (int d = 0; d < D; ++d) bxp[d] = bx[d].data();
    const Real* brp = brad2.data();
    for (LocalIndex k = cb; k < ce; ++k) {
      const LocalIndex i = cparts[k];
      const Real r2max = rs[k] * rs[k];
      const std::size_t self = self_base + (k - cb);
      Real xi[D];
      for (int d = 0; d < D; ++d) xi[d] = xs[d][k];
      emit(i, k - cb, bj, nbp, [&](std::uint8_t* inb, std::uint8_t* exb) {
        return scan_blocks<D, W>(xi, bxp, brp, nb, nbp, r2max, self, whole, box, inb, exb);
      });
    }
  };

  // The symmetric list L_i = {j : r_ij < max(rad_i, rad_j)} is the gather list
  // G_i = {j : r_ij < rad_i} plus the extras E_i = {j : i in G_j, r_ij >= rad_i}, the pairs that
  // only the larger radius reaches (each side's r_ij as that side rounds it: j hands itself to i
  // when r_ij^2 >= far2_i, and a j that is in G_i as well is kept once, so E_i is never short of
  // a pair that rounding puts in G_j and out of G_i). Extras are found while gathering (j's
  // radius is known there), so no transposed copy of the whole list is needed: the gather
  // lists are written straight into the final array and the (usually few) extras are merged in
  // place afterwards.

  // 1. Count |G_i| per particle and the extras each cell's particles hand to others.
  counts_.assign(n, 0);
  LocalIndex* counts = counts_.data();
  std::vector<std::uint64_t> cell_extra(nc + 1, 0);
  std::uint64_t* cex = cell_extra.data();
  // emit(i, k, cand, nbp, scan) is called once per particle (the k-th of its cell); scan writes
  // the inside bits straight into the cell's row and the extra bits (inside G_i but beyond the
  // candidate's own radius, so i belongs to E_cand) into a scratch row read 8 blocks at a time.
  // The bits of every block are kept per cell (a byte per 8 candidates per particle) with the
  // cell's candidate indices, so the fill pass does no search and no distance again; the (rare)
  // extras are kept per cell as they are found.
  std::vector<std::vector<std::uint8_t>> cell_bits(nc);
  std::vector<std::vector<LocalIndex>> cell_cand(nc);
  std::vector<std::vector<std::pair<LocalIndex, LocalIndex>>> cell_ext(nc);
  parallel_for(ex, "neigh::count", nc, [&](std::size_t c) {
    std::vector<std::uint8_t>& bits = cell_bits[c];
    std::vector<std::pair<LocalIndex, LocalIndex>>& ext = cell_ext[c];
    gather_cell(c, cell_cand[c], [&](LocalIndex i, std::size_t kl, const LocalIndex* cand, std::size_t nbp, auto&& scan) {
      const std::size_t per = nbp / W;
      if (kl == 0) bits.resize(per * (cstart[c + 1] - cstart[c]));
      thread_local std::vector<std::uint8_t> exb;
      if (exb.size() < per + 8) exb.resize(per + 64);
      counts[i] = static_cast<LocalIndex>(scan(bits.data() + kl * per, exb.data()));
      const std::uint8_t* e = exb.data();
      for (std::size_t b = 0; b < per; b += 8) {  // the extras are few: skip 8 empty blocks at once
        std::uint64_t w = 0;
        std::memcpy(&w, e + b, std::min<std::size_t>(8, per - b));
        for (; w; w &= w - 1) {
          const unsigned bit = static_cast<unsigned>(__builtin_ctzll(w));
          ext.push_back({cand[b * W + bit / 8 * W + bit % 8], i});
        }
      }
    });
    cex[c + 1] = ext.size();
  });
  std::vector<std::uint64_t> goff(n + 1);
  std::uint64_t* go = goff.data();
  const std::uint64_t gtotal = parallel_scan<std::uint64_t>(
      ex, "neigh::scan", n, [&](std::size_t i, std::uint64_t& partial, bool final) {
        if (final) go[i] = partial;
        partial += counts[i];
      });
  go[n] = gtotal;
  for (std::size_t c = 0; c < nc; ++c) cex[c + 1] += cex[c];
  const std::uint64_t etotal = cex[nc];

  // 2. The extras as (owner, member) pairs, grouped by owner and each group sorted by member
  // ((owner, member) pairs are unique), so every list's final place is known before the fill:
  // L_i = G_i merged with E_i at [go[i] + eoff[i], go[i + 1] + eoff[i + 1]).
  index_.resize(gtotal + etotal);
  LocalIndex* idx = index_.data();
  std::vector<std::pair<LocalIndex, LocalIndex>> extras(etotal);
  auto* ep = extras.data();
  std::vector<std::uint64_t> eoff(n + 1, 0);
  {
    ScopedTimer t(ex.profiler(), "neigh::extras");
    for (std::size_t c = 0; c < nc; ++c) {
      std::copy(cell_ext[c].begin(), cell_ext[c].end(), ep + cex[c]);
      std::vector<std::pair<LocalIndex, LocalIndex>>().swap(cell_ext[c]);
    }
    std::sort(extras.begin(), extras.end());
    for (const auto& pr : extras) ++eoff[pr.first + 1];
    for (std::size_t i = 0; i < n; ++i) eoff[i + 1] += eoff[i];
  }
  offset_.resize(n + 1);
  std::uint64_t* off = offset_.data();
  for (std::size_t i = 0; i <= n; ++i) off[i] = go[i] + eoff[i];

  // 3. Fill: G_i compacted from the count pass's bits into a scratch row, sorted if the cells are
  // not contiguous index ranges, and merged with E_i into its place. A pair seen from both sides
  // through different rounding of r_ij is kept once; the slots so freed are closed up by a
  // forward pass afterwards (rare).
  std::atomic<bool> holes{false};
  parallel_for(ex, "neigh::fill", nc, [&](std::size_t c) {
    thread_local std::vector<LocalIndex> row;
    const std::uint8_t* bits = cell_bits[c].data();
    const LocalIndex* cand = cell_cand[c].data();
    const std::size_t nbp = cell_cand[c].size();
    for (LocalIndex kc = cstart[c]; kc < cstart[c + 1]; ++kc) {
      const LocalIndex i = cparts[kc];
      const std::size_t kl = kc - cstart[c];
      const std::uint8_t* pb = bits + kl * (nbp / W);  // this particle's bits, block by block
      const std::size_t cnt = go[i + 1] - go[i];
      if (row.size() < cnt + W) row.resize(cnt + W + 256);
      LocalIndex* t = row.data();
#if defined(__AVX2__)
      // branch-free compaction: the block's 8 indices permuted so the selected come first and
      // stored whole (the 8-lane store may run past G_i: the row has room)
      for (std::size_t m0 = 0; m0 < nbp; m0 += W, ++pb) {
        const unsigned in = *pb;
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(cand + m0));
        const __m256i perm = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(compress8[in])));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(t), _mm256_permutevar8x32_epi32(v, perm));
        t += __builtin_popcount(in);
      }
#else
      for (std::size_t m0 = 0; m0 < nbp; m0 += W, ++pb)
        for (unsigned in = *pb; in; in &= in - 1) *t++ = cand[m0 + static_cast<unsigned>(__builtin_ctz(in))];
#endif
      const LocalIndex* g = row.data();
      if (!contiguous) std::sort(row.data(), row.data() + cnt);
      const auto* e = extras.data() + eoff[i];
      const auto* ee = extras.data() + eoff[i + 1];
      LocalIndex* w = idx + off[i];
      if (e == ee) {
        std::copy(g, g + cnt, w);
        counts[i] = static_cast<LocalIndex>(cnt);
        continue;
      }
      const LocalIndex* ge = g + cnt;
      LocalIndex* w0 = w;
      while (g < ge || e < ee) {
        if (e == ee || (g < ge && *g < e->second)) *w++ = *g++;
        else if (g == ge || e->second < *g) *w++ = (e++)->second;
        else {  // in both
          *w++ = *g++;
          ++e;
        }
      }
      counts[i] = static_cast<LocalIndex>(w - w0);
      if (w - w0 != static_cast<std::ptrdiff_t>(off[i + 1] - off[i])) holes.store(true, std::memory_order_relaxed);
    }
    std::vector<std::uint8_t>().swap(cell_bits[c]);
    std::vector<LocalIndex>().swap(cell_cand[c]);
  });
  if (holes.load()) {
    ScopedTimer t(ex.profiler(), "neigh::merge");
    std::uint64_t p = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t begin = off[i], len = counts[i];
      std::copy(idx + begin, idx + begin + len, idx + p);  // p <= begin: forward copy is safe
      off[i] = p;
      p += len;
    }
    off[n] = p;
    index_.resize(p);
  }
}

template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace mote
