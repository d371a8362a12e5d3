// Device particle fields and the device Morton reordering (device_fields.hpp).
#include <stdexcept>
#include <string>

#include "mote/backends/device_fields.hpp"
#include "mote/backends/device_launch.cuh"

namespace mote::device {

namespace {
constexpr unsigned block = 256;
unsigned blocks(std::size_t n) { return static_cast<unsigned>((n + block - 1) / block); }

template <class T>
__global__ void gather(const T* in, const LocalIndex* order, T* out, std::size_t n) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i < n) out[i] = in[order[i]];
}

template <class T>
void permute_array(Array<T>& a, const LocalIndex* order, std::size_t n) {
  Array<T> out(n);
  if (n == 0) {  // (a launch of no blocks is an error)
    a = std::move(out);
    return;
  }
  gather<<<blocks(n), block>>>(a.data(), order, out.data(), n);
  detail::check_launch("permute");
  a = std::move(out);
}

// (group, Morton key) in one 64-bit key: the group in the top 4 bits, the key below (at most 63
// bits in 3D with 21-bit coordinates; the grid has at most 2^20 cells a side, so 60 suffice);
// the stable sort keeps index order among equal keys, as the host's (group, key, index) sort.
template <int D>
__global__ void keys_of(CellGrid<D> g, const Real* const* x, const std::int8_t* group, std::size_t n, std::uint64_t* key,
                        LocalIndex* val, int* bad) {
  const std::size_t i = blockIdx.x * static_cast<std::size_t>(blockDim.x) + threadIdx.x;
  if (i >= n) return;
  int c[D];
  for (int d = 0; d < D; ++d) c[d] = g.coord(d, x[d][i]);
  std::uint64_t k = morton_key<D>(c);
  if (group) {
    const int gr = group[i];
    if (gr < 0 || gr > 15) *bad = 1;
    k |= static_cast<std::uint64_t>(gr & 15) << 60;
  }
  key[i] = k;
  val[i] = static_cast<LocalIndex>(i);
}
}  // namespace

void gather_into(Array<Real>& a, const LocalIndex* order, std::size_t m) { permute_array(a, order, m); }
void gather_into(Array<std::int8_t>& a, const LocalIndex* order, std::size_t m) { permute_array(a, order, m); }
void gather_into(Array<std::int64_t>& a, const LocalIndex* order, std::size_t m) { permute_array(a, order, m); }

template <int D>
Array<LocalIndex> morton_order(const Real* const x[D], std::size_t n, const CellGrid<D>& grid, const std::int8_t* group) {
  for (int d = 0; d < D; ++d)
    if (grid.ncell[d] > (1 << 20)) throw std::runtime_error("device morton_order: more than 2^20 cells a side");
  Array<LocalIndex> order(n);
  if (n == 0) return order;  // (a launch of no blocks is an error)
  Array<const Real*> xp(x, D);
  Array<std::uint64_t> key(n);
  Array<int> bad(1);
  const int zero = 0;
  bad.upload(&zero, 1);
  keys_of<D><<<blocks(n), block>>>(grid, xp.data(), group, n, key.data(), order.data(), bad.data());
  detail::check_launch("morton keys");
  int b = 0;
  bad.download(&b, 1);
  if (b) throw std::runtime_error("device morton_order: a particle group outside [0, 15]");
  sort_pairs(key.data(), order.data(), n);
  return order;
}

template Array<LocalIndex> morton_order<1>(const Real* const[1], std::size_t, const CellGrid<1>&, const std::int8_t*);
template Array<LocalIndex> morton_order<2>(const Real* const[2], std::size_t, const CellGrid<2>&, const std::int8_t*);
template Array<LocalIndex> morton_order<3>(const Real* const[3], std::size_t, const CellGrid<3>&, const std::int8_t*);

}  // namespace mote::device
