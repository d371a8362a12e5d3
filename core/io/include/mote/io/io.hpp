// Umbrella header of mote_io: the Snapshot description and its two file
// formats, HDF5 (Phantom HDF5 layout) and Phantom's native tagged binary dump.
#pragma once

#include "mote/io/hdf5.hpp"
#include "mote/io/phantom.hpp"
#include "mote/io/snapshot.hpp"
