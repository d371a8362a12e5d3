// Snapshot helpers (particle count, look-ups, consistency checks) and the
// atomic write-then-rename primitive shared by the HDF5 and Phantom writers.
#include "mote/io/snapshot.hpp"

#include <filesystem>
#include <set>
#include <system_error>

namespace mote::io {

std::size_t Snapshot::npart() const {
  if (!particle_real.empty()) {
    const RealArray& a = particle_real.front();
    return a.ncomp > 0 ? a.data.size() / static_cast<std::size_t>(a.ncomp) : 0;
  }
  if (!particle_int8.empty()) return particle_int8.front().second.size();
  if (!particle_int64.empty()) return particle_int64.front().second.size();
  return 0;
}

const Snapshot::RealArray* Snapshot::find_real(const std::string& name) const {
  for (const RealArray& a : particle_real)
    if (a.name == name) return &a;
  return nullptr;
}

Snapshot::RealArray* Snapshot::find_real(const std::string& name) {
  for (RealArray& a : particle_real)
    if (a.name == name) return &a;
  return nullptr;
}

const std::vector<std::int8_t>* Snapshot::find_int8(const std::string& name) const {
  for (const auto& [n, v] : particle_int8)
    if (n == name) return &v;
  return nullptr;
}

const std::vector<std::int64_t>* Snapshot::find_int64(const std::string& name) const {
  for (const auto& [n, v] : particle_int64)
    if (n == name) return &v;
  return nullptr;
}

void Snapshot::validate(const std::string& what) const {
  const std::size_t n = npart();
  std::set<std::string> names;
  auto check_name = [&](const std::string& name) {
    if (name.empty()) throw IoError(what + ": particle array with an empty name");
    if (!names.insert(name).second)
      throw IoError(what + ": particle array '" + name + "' appears twice");
  };
  for (const RealArray& a : particle_real) {
    check_name(a.name);
    if (a.ncomp < 1)
      throw IoError(what + ": particle array '" + a.name + "' has ncomp " +
                    std::to_string(a.ncomp) + " (must be >= 1)");
    if (a.data.size() != n * static_cast<std::size_t>(a.ncomp))
      throw IoError(what + ": particle array '" + a.name + "' holds " +
                    std::to_string(a.data.size()) + " values, expected npart*ncomp = " +
                    std::to_string(n) + "*" + std::to_string(a.ncomp));
  }
  auto check_len = [&](const std::string& name, std::size_t len) {
    check_name(name);
    if (len != n)
      throw IoError(what + ": particle array '" + name + "' has " + std::to_string(len) +
                    " entries, expected npart = " + std::to_string(n));
  };
  for (const auto& [name, v] : particle_int8) check_len(name, v.size());
  for (const auto& [name, v] : particle_int64) check_len(name, v.size());
}

namespace detail {

void remove_quietly(const std::string& path) noexcept {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

void rename_or_throw(const std::string& from, const std::string& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec)
    throw IoError("mote::io: cannot rename '" + from + "' onto '" + to + "': " + ec.message());
}

}  // namespace detail
}  // namespace mote::io
