// Particle field registry and reordering (see fields.hpp).
#include "mote/core/fields.hpp"

#include <algorithm>

#include "mote/core/parallel.hpp"

namespace mote {

FieldRef ParticleSet::add_field(const FieldInfo& info) {
  FieldRef existing = find(info.name);
  if (existing.valid()) {
    if (existing.ncomp != info.ncomp)
      throw std::logic_error("field '" + info.name + "' registered twice with different sizes");
    return existing;
  }
  infos_.push_back(info);
  comps_.emplace_back(static_cast<std::size_t>(info.ncomp), aligned_vector<Real>(n_, Real(0)));
  return FieldRef{static_cast<int>(infos_.size()) - 1, info.ncomp};
}

FieldRef ParticleSet::find(const std::string& name) const {
  for (std::size_t k = 0; k < infos_.size(); ++k)
    if (infos_[k].name == name) return FieldRef{static_cast<int>(k), infos_[k].ncomp};
  return FieldRef{};
}

FieldRef ParticleSet::require(const std::string& name) const {
  FieldRef f = find(name);
  if (!f.valid()) throw std::logic_error("particle field '" + name + "' is not registered");
  return f;
}

void ParticleSet::resize(std::size_t n) {
  n_ = n;
  itype.resize(n, 1);
  id.resize(n, 0);
  for (auto& f : comps_)
    for (auto& c : f) c.resize(n, Real(0));
}

void ParticleSet::permute(const std::vector<LocalIndex>& order) { permute(ExecutionSpace::serial(), order); }

void ParticleSet::permute(const ExecutionSpace& ex, const std::vector<LocalIndex>& order) {
  if (order.size() != n_) throw std::logic_error("ParticleSet::permute: wrong permutation size");
  std::vector<aligned_vector<Real>*> arrays;
  for (auto& f : comps_)
    for (auto& c : f) arrays.push_back(&c);
  // a slice of the arrays per thread, each gathered through that thread's scratch array, which
  // then holds the old one's storage for the next: no allocation after the first reordering
  const std::size_t ns = static_cast<std::size_t>(std::max(1, ex.concurrency()));
  if (scratch_.size() < ns) scratch_.resize(ns);
  detail::run_chunks(ex, ns, [&](std::size_t t) {
    aligned_vector<Real>& tmp = scratch_[t];
    tmp.resize(n_);
    for (std::size_t a = t; a < arrays.size(); a += ns) {
      aligned_vector<Real>& c = *arrays[a];
      for (std::size_t k = 0; k < n_; ++k) tmp[k] = c[order[k]];
      c.swap(tmp);
    }
  });
  std::vector<std::int8_t> t(n_);
  std::vector<std::int64_t> ids(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    t[k] = itype[order[k]];
    ids[k] = id[order[k]];
  }
  itype.swap(t);
  id.swap(ids);
}

std::size_t ParticleSet::bytes() const {
  std::size_t b = n_ * (sizeof(std::int8_t) + sizeof(std::int64_t));
  for (const auto& f : comps_)
    for (const auto& c : f) b += c.capacity() * sizeof(Real);
  return b;
}

}  // namespace mote
