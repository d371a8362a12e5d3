// Phantom native dump ("FT:Phantom" tagged format, iversion 1): Fortran
// sequential unformatted records with 4-byte markers, as written by Phantom's
// dump_utils / readwrite_dumps_fortran and read by splash's sphNG/Phantom reader.
//
// File layout written (all little-endian native, default int = int32,
// default real = real8, i.e. a double-precision Phantom build):
//   rec  int32 60769, real8 60878.0, int32 60878, int32 iversion=1, int32 690706
//   rec  char[100] fileident ("FT:Phantom:..."; 'F' = full dump, 'T' = tagged)
//   header, 8 sections in the order int, int1, int2, int4, int8, real, real4, real8:
//     rec int32 n; if n > 0: rec n tags (char[16] each), rec n values.
//     Array entries (npartoftype, massoftype) repeat their tag once per element.
//   rec  int32 nblockarrays (2 = hydro + sinks, 4 when MHD arrays are present)
//   per block: rec int64 length, int32 nums[8] (arrays of each type in the block)
//   per block, per type in the order above: for each array rec char[16] tag, rec data.
//
// Name mapping from Snapshot:
//   header_int / header_int_array  -> default int (nparttot, ntypes, npartoftype also
//                                     duplicated as int8 like Phantom does); values that
//                                     do not fit int32 go to the int8 section only
//   header_real / header_real_array -> default real, except udist umass utime umagfd -> real8
//   header_string                  -> only "fileident" is used (must start "FT:Phantom",
//                                     otherwise a Mote one is made); other strings are dropped
//   nblocks = 1, nparttot, ntypes, npartoftype are filled in when absent.
//   particle arrays (block 1, or block 4 for Bxyz, psi, divB, curlBxyz, divBsymm):
//     xyz -> x y z, vxyz -> vx vy vz (1D/2D: missing components written as 0,
//     since Phantom and splash always use three dimensions);
//     <stem>xyz with ncomp <= 3 -> <stem>x <stem>y <stem>z (Bxyz -> Bx By Bz,
//     deltavxyz -> deltavx ...); dustfrac/tstop with ncomp > 1 -> tag repeated
//     (Phantom's convention); any other name with ncomp > 1 -> name_1 .. name_n;
//     h -> real4 (as Phantom), every other real array -> real8;
//     int8 arrays (itype) -> int1, int64 arrays (iorig) -> int8.
//   Tags longer than 16 characters are truncated.
#pragma once

#include <string>

#include "mote/io/snapshot.hpp"

namespace mote::io {

// Writes `snap` as a Phantom native full dump, atomically (PATH.tmp, then
// rename). Throws IoError naming the path on failure.
void write_phantom_native(const std::string& path, const Snapshot& snap);

// Reads a tagged Phantom native dump (double-precision build, one MPI block)
// written by write_phantom_native or by Phantom. Header tags become header
// entries (repeated tags and npartoftype/massoftype become arrays); block-1 and
// block-4 particle arrays become particle_real (x,y,z -> xyz, vx,vy,vz -> vxyz,
// <stem>x,y,z -> <stem>xyz, name_1..n and repeated tags -> one ncomp-n array;
// real4 data is widened to double), int1 arrays -> particle_int8 and int8
// arrays -> particle_int64. Sink-particle arrays (block 2) are skipped.
// The fileident goes to header_string["fileident"]. Throws IoError naming the file.
Snapshot read_phantom_native(const std::string& path);

}  // namespace mote::io
