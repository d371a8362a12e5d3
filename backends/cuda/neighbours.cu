// The device neighbour list (device_neighbours.hpp).
#include <climits>
#include <stdexcept>
#include <string>

#include "mote/backends/device_launch.cuh"
#include "mote/backends/device_neighbours.hpp"

namespace mote::device {

namespace {

void check(gpuError_t e, const char* what) {
  if (e != gpuSuccess) throw std::runtime_error(std::string("device neighbours: ") + what + ": " + gpuGetErrorString(e));
}

constexpr unsigned block = 256;
unsigned blocks(std::size_t n) { return static_cast<unsigned>((n + block - 1) / block); }

template <int D>
struct Geo {
  CellGrid<D> g;
  Box<D> box;
  int reach[D];  // cells each way a particle's candidates span (from the largest radius)
  bool all[D];   // that span covers the whole dimension
};

template <int D>
__global__ void bin(const Geo<D> geo, const Real* const* x, std::size_t n, std::uint64_t* key, std::uint32_t* val,
                    std::uint32_t* count) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i >= n) return;
  std::uint64_t lin = 0;
  for (int d = D - 1; d >= 0; --d) lin = lin * geo.g.ncell[d] + geo.g.coord(d, x[d][i]);
  key[i] = lin;
  val[i] = static_cast<std::uint32_t>(i);
  atomicAdd(count + lin, 1u);  // integer counts: the order of the additions does not matter
}

// rc of a cell: the largest radius among its particles (what the host's gather of that cell uses).
__global__ void cell_rmax(const std::uint64_t* start, const std::uint32_t* parts, const Real* rad, std::size_t nc,
                          Real* rc) {
  const std::size_t c = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (c >= nc) return;
  Real r = 0;
  for (std::uint64_t k = start[c]; k < start[c + 1]; ++k) r = rad[parts[k]] > r ? rad[parts[k]] : r;
  rc[c] = r;
}

// The host's view of candidate cell cj from cell ci whose largest radius is rc: whether cj is in
// its search range and with which shift of the candidate's coordinates (per dimension), or that
// the dimension uses minimum image (`whole`).
template <int D>
__device__ inline bool host_view(const Geo<D>& geo, const int* ci, const int* cj, Real rc, Real* shift, bool* whole) {
  for (int d = 0; d < D; ++d) {
    const int nc = geo.g.ncell[d];
    const int k = static_cast<int>(ceil(rc / geo.g.cell[d]));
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

// r^2 as the host's gather of a's cell computes it for candidate b: dx = x_a - (x_b + shift), or the
// minimum image of x_a - x_b; summed over d from zero.
template <int D>
__device__ inline Real host_r2(const Geo<D>& geo, const Real* const* x, std::size_t a, std::size_t b, const Real* shift,
                               const bool* whole) {
  Real r2 = 0;
  for (int d = 0; d < D; ++d) {
    Real dx;
    if (whole[d]) dx = geo.box.wrap_dx(d, __dsub_rn(x[d][a], x[d][b]));
    else dx = __dsub_rn(x[d][a], __dadd_rn(x[d][b], shift[d]));
    r2 = __dadd_rn(r2, __dmul_rn(dx, dx));  // no fused multiply-add: the host's rounding
  }
  return r2;
}

template <int D>
__device__ inline void coords_of(const Geo<D>& geo, const Real* const* x, std::size_t i, int* c) {
  for (int d = 0; d < D; ++d) c[d] = geo.g.coord(d, x[d][i]);
}

// Calls take(j) for every j of i's list, in cell order (sorted afterwards).
template <int D, class Take>
__device__ inline void scan_pairs(const Geo<D>& geo, const Real* const* x, const Real* rad, const Real* rc,
                                  const std::uint64_t* start, const std::uint32_t* parts, std::size_t i, Take&& take) {
  int ci[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  coords_of(geo, x, i, ci);
  std::size_t lin_i = 0;
  for (int d = D - 1; d >= 0; --d) lin_i = lin_i * geo.g.ncell[d] + ci[d];
  const Real rci = rc[lin_i], rad_i = rad[i], r2i = __dmul_rn(rad_i, rad_i);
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
  }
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
        Real si[3], sj[3];
        bool wi[3], wj[3];
        const bool from_i = host_view<D>(geo, ci, cj, rci, si, wi);
        const bool from_j = host_view<D>(geo, cj, ci, rc[lin], sj, wj);
        if (!from_i && !from_j) continue;
        for (std::uint64_t k = start[lin]; k < start[lin + 1]; ++k) {
          const std::uint32_t j = parts[k];
          if (j == i) continue;
          // G_i: i's gather finds j inside rad_i
          bool in = from_i && host_r2<D>(geo, x, i, j, si, wi) < r2i;
          if (!in && from_j) {
            // E_i: j's gather finds i inside rad_j but at or beyond rad_i
            const Real r2 = host_r2<D>(geo, x, j, i, sj, wj);
            in = r2 < __dmul_rn(rad[j], rad[j]) && r2 >= r2i;
          }
          if (in) take(j);
        }
      }
}

template <int D>
struct PairArgs {
  Geo<D> geo;
  const Real* x[D];
  const Real* rad;
  const Real* rc;
  const std::uint64_t* start;
  const std::uint32_t* parts;
};

template <int D>
__global__ void count_pass(const PairArgs<D> p, std::size_t n, std::uint32_t* count) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i >= n) return;
  std::uint32_t c = 0;
  scan_pairs<D>(p.geo, p.x, p.rad, p.rc, p.start, p.parts, i, [&](std::uint32_t) { ++c; });
  count[i] = c;
}

template <int D>
__global__ void fill_pass(const PairArgs<D> p, std::size_t n, const std::uint64_t* off, LocalIndex* idx) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i >= n) return;
  std::uint64_t w = off[i];
  scan_pairs<D>(p.geo, p.x, p.rad, p.rc, p.start, p.parts, i, [&](std::uint32_t j) { idx[w++] = j; });
}

__global__ void negate(const Real* v, Real* out, std::size_t n) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i < n) out[i] = -v[i];
}

}  // namespace

template <int D>
CellGrid<D> NeighbourList<D>::make_grid(const Real* const x[D], const Real* rad, std::size_t n, const Box<D>& box) {
  // the reductions here, the rule shared with the host build
  Array<Real> tmp(n);
  const Real rmax = reduce_max(rad, n);
  negate<<<blocks(n), block>>>(rad, tmp.data(), n);
  const Real rmin = -reduce_max(tmp.data(), n);
  Real lo[D], hi[D];
  for (int d = 0; d < D; ++d) {
    lo[d] = box.lo[d];
    hi[d] = box.hi[d];
    if (box.periodic[d]) continue;
    hi[d] = reduce_max(x[d], n);
    negate<<<blocks(n), block>>>(x[d], tmp.data(), n);
    lo[d] = -reduce_max(tmp.data(), n);
  }
  return mote::NeighbourList<D>::grid_for(rmax, rmin, lo, hi, n, box);
}

template <int D>
void NeighbourList<D>::build(const Real* const x[D], const Real* rad, std::size_t n, const Box<D>& box) {
  static_assert(sizeof(Real) == sizeof(double), "the device list is written for double precision");
  n_ = n;
  // 1. the grid (make_grid)
  grid_ = make_grid(x, rad, n, box);
  const Real rmax = reduce_max(rad, n);
  Geo<D> geo;
  geo.g = grid_;
  geo.box = box;
  for (int d = 0; d < D; ++d) {
    geo.reach[d] = static_cast<int>(std::ceil(rmax / grid_.cell[d]));
    geo.all[d] = 2 * geo.reach[d] + 1 >= grid_.ncell[d];
  }
  const std::size_t nc = grid_.ncells();

  // 2. binning: a stable sort by cell keeps each cell's particles in index order, as on the host
  Array<const Real*> xp(x, D);
  Array<std::uint64_t> key(n), start(nc + 1);
  Array<std::uint32_t> parts(n), count(nc > n ? nc : n);
  check(gpuMemset(count.data(), 0, nc * sizeof(std::uint32_t)), "clear counts");
  bin<D><<<blocks(n), block>>>(geo, xp.data(), n, key.data(), parts.data(), count.data());
  detail::check_launch("bin");
  sort_pairs(key.data(), parts.data(), n);
  exclusive_scan(count.data(), start.data(), nc);
  Array<Real> rc(nc);
  cell_rmax<<<blocks(nc), block>>>(start.data(), parts.data(), rad, nc, rc.data());

  // 3. count, scan, fill
  PairArgs<D> pa;
  pa.geo = geo;
  for (int d = 0; d < D; ++d) pa.x[d] = x[d];
  pa.rad = rad;
  pa.rc = rc.data();
  pa.start = start.data();
  pa.parts = parts.data();
  Array<std::uint32_t> per(n);
  count_pass<D><<<blocks(n), block>>>(pa, n, per.data());
  detail::check_launch("count");
  off_ = Array<std::uint64_t>(n + 1);
  exclusive_scan(per.data(), off_.data(), n);
  std::uint64_t total = 0;
  to_host(&total, off_.data() + n, sizeof(total));
  total_ = static_cast<std::size_t>(total);
  if (total_ > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("device neighbours: " + std::to_string(total_) + " list entries exceed the segmented sort's int range");
  Array<LocalIndex> raw(total_);
  fill_pass<D><<<blocks(n), block>>>(pa, n, off_.data(), raw.data());
  detail::check_launch("fill");

  // 4. each list sorted by index
  idx_ = Array<LocalIndex>(total_);
  if (total_ > 0) {
    std::size_t bytes = 0;
    check(gpulib::segmented_sort_keys(nullptr, bytes, raw.data(), idx_.data(), static_cast<int>(total_), static_cast<int>(n),
                                      off_.data(), off_.data() + 1),
          "segmented sort (size)");
    Array<unsigned char> scratch(bytes);
    check(gpulib::segmented_sort_keys(scratch.data(), bytes, raw.data(), idx_.data(), static_cast<int>(total_),
                                      static_cast<int>(n), off_.data(), off_.data() + 1),
          "segmented sort");
    detail::check_launch("segmented sort");
  }
  start_ = std::move(start);  // kept for the relative list check
  parts_ = std::move(parts);
}

template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace mote::device
