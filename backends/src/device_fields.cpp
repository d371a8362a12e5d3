// device::ParticleFields upload, download and permute (device_fields.hpp): host code over device::Array,
// shared by the CUDA backend (backends/cuda/fields.cu holds the gather and the Morton keys)
// and the host emulation (backends/src/device_host.cpp).
#include <stdexcept>

#include "mote/backends/device_fields.hpp"

namespace mote::device {

void ParticleFields::upload(const ParticleSet& ps) {
  if (ps.size() == n_ && n_ > 0 && same_layout(ps)) {  // into the arrays held: no allocation
    for (std::size_t f = 0; f < ps.nfields(); ++f) {
      const FieldRef h = ps.handle(static_cast<int>(f));
      for (int c = 0; c < h.ncomp; ++c) comps_[f][c].upload(ps.data(h, c), n_);
    }
    itype_.upload(ps.itype.data(), n_);
    id_.upload(ps.id.data(), n_);
    return;
  }
  n_ = ps.size();
  comps_.clear();
  comps_.resize(ps.nfields());
  for (std::size_t f = 0; f < ps.nfields(); ++f) {
    const FieldRef h = ps.handle(static_cast<int>(f));
    for (int c = 0; c < h.ncomp; ++c) comps_[f].emplace_back(ps.data(h, c), n_);
  }
  itype_ = Array<std::int8_t>(ps.itype);
  id_ = Array<std::int64_t>(ps.id);
}

bool ParticleFields::same_layout(const ParticleSet& ps) const {
  if (ps.nfields() != comps_.size() || itype_.size() != n_ || id_.size() != n_) return false;
  for (std::size_t f = 0; f < comps_.size(); ++f) {
    const FieldRef h = ps.handle(static_cast<int>(f));
    if (comps_[f].size() != static_cast<std::size_t>(h.ncomp)) return false;
    for (const auto& comp : comps_[f])
      if (comp.size() != n_) return false;
  }
  return true;
}

void ParticleFields::download(ParticleSet& ps) const {
  if (ps.size() != n_ || ps.nfields() != comps_.size())
    throw std::runtime_error("device fields: download into a particle set of another size or layout");
  for (std::size_t f = 0; f < comps_.size(); ++f) {
    const FieldRef h = ps.handle(static_cast<int>(f));
    for (int c = 0; c < h.ncomp; ++c) comps_[f][c].download(ps.data(h, c), n_);
  }
  itype_.download(ps.itype.data(), n_);
  id_.download(ps.id.data(), n_);
}

void ParticleFields::permute(const LocalIndex* order, std::size_t m) {
  if (m > n_) throw std::runtime_error("device fields: permute to more particles than there are");
  for (auto& field : comps_)
    for (auto& comp : field) gather_into(comp, order, m);
  gather_into(itype_, order, m);
  gather_into(id_, order, m);
  n_ = m;
}

}  // namespace mote::device
