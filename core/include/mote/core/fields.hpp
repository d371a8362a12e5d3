// Structure-of-arrays particle storage. Physics modules register the fields they need by name
// (so a scene without dust or magnetic field allocates none of theirs); kernels capture raw typed
// pointers resolved once per launch from the handles returned at registration.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mote/core/aligned.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/types.hpp"

namespace mote {

// Handle of a registered real field with ncomp components (each stored contiguously).
struct FieldRef {
  int id = -1;
  int ncomp = 0;
  bool valid() const { return id >= 0; }
};

// What a field is for: written to snapshots (with its Phantom name), and/or needed to restart.
struct FieldInfo {
  FieldInfo(std::string name_, int ncomp_ = 1, bool output_ = true, bool restart_ = true, std::string missing_hint_ = {})
      : name(std::move(name_)), ncomp(ncomp_), output(output_), restart(restart_), missing_hint(std::move(missing_hint_)) {}
  std::string name;      // Phantom HDF5 name: "xyz", "vxyz", "h", "u", "alpha", ...
  int ncomp = 1;
  bool output = true;    // written to every snapshot
  bool restart = true;   // needed to continue bit-identically (always written)
  // a restart field only: what the refusal of a snapshot without it adds (how to restart it), or empty
  std::string missing_hint;
};

class ParticleSet {
 public:
  std::size_t size() const { return n_; }

  // Registers (or returns the existing) field; components are sized to the current particle count.
  FieldRef add_field(const FieldInfo& info);
  FieldRef find(const std::string& name) const;  // invalid handle if absent
  FieldRef require(const std::string& name) const;  // throws std::logic_error if absent
  const FieldInfo& info(FieldRef f) const { return infos_.at(f.id); }
  std::size_t nfields() const { return infos_.size(); }
  FieldRef handle(int id) const { return FieldRef{id, infos_.at(id).ncomp}; }

  Real* data(FieldRef f, int comp = 0) { return comps_[f.id][comp].data(); }
  const Real* data(FieldRef f, int comp = 0) const { return comps_[f.id][comp].data(); }

  // Particle type (Phantom itype: 1 gas, 7 dust) and original id; always present.
  std::vector<std::int8_t> itype;
  std::vector<std::int64_t> id;

  void resize(std::size_t n);
  // Reorders every field so that new index k holds old index order[k].
  void permute(const std::vector<LocalIndex>& order);
  // The same with the arrays gathered in parallel on ex.
  void permute(const ExecutionSpace& ex, const std::vector<LocalIndex>& order);
  // Bytes held by particle fields (for the benchmark's memory report).
  std::size_t bytes() const;

 private:
  std::size_t n_ = 0;
  std::vector<FieldInfo> infos_;
  std::vector<std::vector<aligned_vector<Real>>> comps_;
  std::vector<aligned_vector<Real>> scratch_;  // one per thread of the last permute
};

}  // namespace mote
