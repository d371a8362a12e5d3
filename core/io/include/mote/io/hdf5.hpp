// HDF5 snapshot writer/reader following the Phantom HDF5 dump layout:
// /header/<name> (0-d scalars, 1-d arrays, string datasets) and
// /particles/<name> with shape (npart) or (npart, ncomp); doubles stay doubles.
#pragma once

#include <string>

#include "mote/io/snapshot.hpp"

namespace mote::io {

// Writes `snap` to `path` atomically (PATH.tmp, then rename). Throws IoError
// naming the path on any failure; on failure the tmp file is removed and an
// existing `path` is left untouched.
void write_hdf5(const std::string& path, const Snapshot& snap);

// Reads a file written by write_hdf5 (or a Phantom HDF5 dump) back into a
// Snapshot, bit-exactly for everything write_hdf5 stores. Float datasets are
// read as double, 1-byte integer particle datasets as int8, other integer
// particle datasets as int64. Throws IoError naming the file and dataset.
Snapshot read_hdf5(const std::string& path);

}  // namespace mote::io
