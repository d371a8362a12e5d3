// Snapshot: a generic, named, in-memory description of one SPH output (header
// scalars/arrays/strings plus per-particle arrays), independent of the solver.
// Names follow Phantom's HDF5 dump names (xyz, vxyz, h, u, itype, iorig, ...).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mote::io {

// Every failure of the snapshot I/O layer; the message names the file (and the
// dataset or record where one is involved).
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Snapshot {
  // Header: scalars and short arrays (written under /header in HDF5).
  std::map<std::string, double> header_real;                       // time, gamma, hfact, udist, ...
  std::map<std::string, long long> header_int;                     // nparttot, ntypes, isink, ...
  std::map<std::string, std::vector<double>> header_real_array;    // massoftype (length ntypes), ...
  std::map<std::string, std::vector<long long>> header_int_array;  // npartoftype (length ntypes), ...
  std::map<std::string, std::string> header_string;                // fileident, mote_scene (TOML), ...

  // One per-particle real array; data is particle-major: data[i*ncomp + c].
  struct RealArray {
    std::string name;
    int ncomp = 1;
    std::vector<double> data;
  };
  std::vector<RealArray> particle_real;                                            // xyz, vxyz, h, u, ...
  std::vector<std::pair<std::string, std::vector<std::int8_t>>> particle_int8;     // itype
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> particle_int64;   // iorig

  // Number of particles: taken from the first particle array present (real,
  // then int8, then int64); 0 when there is none.
  std::size_t npart() const;

  // Look-ups by name; nullptr if absent.
  const RealArray* find_real(const std::string& name) const;
  RealArray* find_real(const std::string& name);
  const std::vector<std::int8_t>* find_int8(const std::string& name) const;
  const std::vector<std::int64_t>* find_int64(const std::string& name) const;

  // Throws IoError (mentioning `what`) unless every particle array holds
  // npart() particles, every ncomp >= 1 and array names are unique and non-empty.
  void validate(const std::string& what) const;
};

namespace detail {

// Atomic file replacement: calls write(tmp) with tmp = path + ".tmp", then
// renames tmp onto path. If write throws or the rename fails, tmp is removed
// and an IoError naming `path` is thrown; `path` itself is never left partial.
template <class WriteFn>
void write_atomically(const std::string& path, WriteFn&& write);

void remove_quietly(const std::string& path) noexcept;
void rename_or_throw(const std::string& from, const std::string& to);

}  // namespace detail
}  // namespace mote::io

// ---- template implementation ------------------------------------------------
namespace mote::io::detail {

template <class WriteFn>
void write_atomically(const std::string& path, WriteFn&& write) {
  const std::string tmp = path + ".tmp";
  try {
    write(tmp);
    rename_or_throw(tmp, path);
  } catch (const IoError&) {
    remove_quietly(tmp);
    throw;
  } catch (const std::exception& e) {
    remove_quietly(tmp);
    throw IoError("mote::io: writing '" + path + "' failed: " + e.what());
  }
}

}  // namespace mote::io::detail
