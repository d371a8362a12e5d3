// Particle fields resident on the device: a mirror of a ParticleSet (every component of every
// registered field, the particle types and ids) in device arrays, uploaded once and downloaded
// only when the host needs them (snapshots, logs); and the Morton reordering of a rebuild done on
// the device: keys from the cell grid (and the particle group, e.g. gas before dust), a stable
// radix sort, and every array gathered through the permutation — the host's
// NeighbourList::morton_order and ParticleSet::permute, with the same result.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mote/backends/device.hpp"
#include "mote/core/fields.hpp"
#include "mote/core/neighbours.hpp"

namespace mote::device {

class ParticleFields {
 public:
  // Copies every field of ps (its layout: field ids and components), into the arrays held where
  // ps has their size and layout, and into new ones otherwise.
  void upload(const ParticleSet& ps);
  // Copies every field back into ps (same layout and size as uploaded).
  void download(ParticleSet& ps) const;
  std::size_t size() const { return n_; }
  Real* data(FieldRef f, int comp = 0) { return comps_.at(f.id).at(comp).data(); }
  const Real* data(FieldRef f, int comp = 0) const { return comps_.at(f.id).at(comp).data(); }
  std::int8_t* itype() { return itype_.data(); }
  std::int64_t* id() { return id_.data(); }
  // New index k holds old index order[k] for k < m (order: a device array of m entries, m at most
  // size(), by default size()); the particles not listed are dropped (accretion).
  void permute(const LocalIndex* order) { permute(order, n_); }
  void permute(const LocalIndex* order, std::size_t m);

 private:
  bool same_layout(const ParticleSet& ps) const;  // ps's fields and components, each array of size n_

  std::size_t n_ = 0;
  std::vector<std::vector<Array<Real>>> comps_;
  Array<std::int8_t> itype_;
  Array<std::int64_t> id_;
};

// The gather of one array through a permutation, out[k] = a[order[k]] for k < m (a replaced by
// out): what each backend supplies (backends/cuda/fields.cu, backends/src/device_host.cpp) for
// ParticleFields::permute, which is shared (backends/src/device_fields.cpp).
void gather_into(Array<Real>& a, const LocalIndex* order, std::size_t m);
void gather_into(Array<std::int8_t>& a, const LocalIndex* order, std::size_t m);
void gather_into(Array<std::int64_t>& a, const LocalIndex* order, std::size_t m);

// The host's morton_order on the device: x[d] device positions, group (device, may be null) with
// values in [0, 15]. Returns the order in a device array.
template <int D>
Array<LocalIndex> morton_order(const Real* const x[D], std::size_t n, const CellGrid<D>& grid,
                               const std::int8_t* group = nullptr);

}  // namespace mote::device
