// The device API in a build without the device backend (no nvcc, MOTE_ENABLE_CUDA=OFF, or a float
// build, which the double-precision device backend does not serve): no device is usable, and
// anything that would touch one says so.
#include <stdexcept>

#include "mote/backends/device.hpp"
#include "mote/backends/device_fields.hpp"
#include "mote/backends/device_neighbours.hpp"

namespace mote::device {

namespace {
#ifdef MOTE_USE_FLOAT
constexpr const char* kWhy = "built without the device backend (a float build, MOTE_USE_FLOAT=ON: the device backend is double precision)";
#else
constexpr const char* kWhy = "built without the device backend (MOTE_ENABLE_CUDA=OFF)";
#endif
[[noreturn]] void none(const char* what) { throw std::runtime_error(std::string("device: ") + what + ": Mote was " + kWhy); }
}  // namespace

bool built() { return false; }
int count() { return 0; }
std::string why() { return kWhy; }
void* allocate(std::size_t) { none("allocate"); }
void release(void*, std::size_t) noexcept {}
bool pooled() { return false; }
bool sync_each_launch() { return false; }
MemoryUse memory_use() { return {}; }
void reset_memory_peak() {}
Transfers transfers() { return {}; }
Launches launches() { return {}; }
void to_device(void*, const void*, std::size_t) { none("copy to device"); }
void to_host(void*, const void*, std::size_t) { none("copy to host"); }
void synchronize() { none("synchronize"); }
void sort_pairs(std::uint64_t*, std::uint32_t*, std::size_t) { none("sort"); }
void exclusive_scan(const std::uint32_t*, std::uint64_t*, std::size_t) { none("scan"); }
double reduce_sum(const double*, std::size_t) { none("reduce"); }
double reduce_max(const double*, std::size_t) { none("reduce"); }
double reduce_min(const double*, std::size_t) { none("reduce"); }
std::uint32_t reduce_max(const std::uint32_t*, std::size_t) { none("reduce"); }

template <int D>
CellGrid<D> NeighbourList<D>::make_grid(const Real* const*, const Real*, std::size_t, const Box<D>&, Real*) {
  none("neighbour grid");
}
template <int D>
void NeighbourList<D>::build(const Real* const*, const Real*, std::size_t, const Box<D>&, Profiler*, const Grid*) {
  none("neighbour list");
}
template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;

void ParticleFields::upload(const ParticleSet&) { none("upload fields"); }
void ParticleFields::download(ParticleSet&) const { none("download fields"); }
void ParticleFields::permute(const LocalIndex*, std::size_t) { none("permute fields"); }
template <int D>
Array<LocalIndex> morton_order(const Real* const*, std::size_t, const CellGrid<D>&, const std::int8_t*) {
  none("morton order");
}
template Array<LocalIndex> morton_order<1>(const Real* const*, std::size_t, const CellGrid<1>&, const std::int8_t*);
template Array<LocalIndex> morton_order<2>(const Real* const*, std::size_t, const CellGrid<2>&, const std::int8_t*);
template Array<LocalIndex> morton_order<3>(const Real* const*, std::size_t, const CellGrid<3>&, const std::int8_t*);

}  // namespace mote::device
