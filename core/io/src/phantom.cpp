// Phantom native dump writer/reader: the tagged "FT:Phantom" format (iversion 1)
// of Fortran sequential unformatted records, laid out as Phantom's dump_utils /
// readwrite_dumps_fortran write it; see mote/io/phantom.hpp for the layout.
#include "mote/io/phantom.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace mote::io {
namespace detail {
namespace {

// Magic numbers of the first record (int1, int2, old-format int1o, int2o).
constexpr std::int32_t kInt1 = 60769;
constexpr std::int32_t kInt2 = 60878;
constexpr std::int32_t kInt1o = 690706;
constexpr std::int32_t kInt2o = 780806;
constexpr std::int32_t kFormatVersion = 1;
constexpr std::size_t kLenTag = 16;
constexpr std::size_t kLenId = 100;

// Data type sections, in file order (Phantom's i_int .. i_real8, zero-based).
enum Kind : int { kInt = 0, kIntKind1, kIntKind2, kIntKind4, kIntKind8, kReal, kRealKind4, kRealKind8 };
constexpr int kNumKinds = 8;

// gfortran splits records longer than this into subrecords (sign of the
// markers flags continuation).
constexpr std::size_t kMaxSubrecord = 2147483639;

std::string make_tag(const std::string& name) {
  std::string t = name.substr(0, kLenTag);
  t.resize(kLenTag, ' ');
  return t;
}

std::string rtrim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

template <class T>
void append_bytes(std::vector<char>& buf, const T& v) {
  const char* p = reinterpret_cast<const char*>(&v);
  buf.insert(buf.end(), p, p + sizeof(T));
}

// ---------------------------------------------------------------- writing --

class RecordWriter {
 public:
  explicit RecordWriter(const std::string& path) : path_(path) {
    out_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw IoError("mote::io::write_phantom_native: cannot create '" + path + "'");
  }

  void record(const void* data, std::size_t nbytes) {
    const char* p = static_cast<const char*>(data);
    std::size_t left = nbytes;
    bool first = true;
    do {
      const std::size_t chunk = std::min(left, kMaxSubrecord);
      const bool last = chunk == left;
      const auto len = static_cast<std::int32_t>(chunk);
      const std::int32_t lead = last ? len : -len;
      const std::int32_t trail = first ? len : -len;
      out_.write(reinterpret_cast<const char*>(&lead), sizeof lead);
      if (chunk > 0) out_.write(p, static_cast<std::streamsize>(chunk));
      out_.write(reinterpret_cast<const char*>(&trail), sizeof trail);
      p += chunk;
      left -= chunk;
      first = false;
    } while (left > 0);
    if (!out_) throw IoError("mote::io::write_phantom_native: write error on '" + path_ + "'");
  }
  void record(const std::vector<char>& buf) { record(buf.data(), buf.size()); }
  template <class T>
  void record_of(const std::vector<T>& v) {
    record(v.data(), v.size() * sizeof(T));
  }
  void tags(const std::vector<std::string>& names) {
    std::string all;
    for (const std::string& n : names) all += make_tag(n);
    record(all.data(), all.size());
  }

  void close() {
    out_.close();
    if (!out_) throw IoError("mote::io::write_phantom_native: closing '" + path_ + "' failed");
  }

 private:
  std::string path_;
  std::vector<char> buffer_ = std::vector<char>(1 << 20);
  std::ofstream out_;
};

template <class T>
struct Section {
  std::vector<std::string> tags;
  std::vector<T> values;
  void add(const std::string& tag, T v) {
    tags.push_back(tag);
    values.push_back(v);
  }
  bool has(const std::string& tag) const {
    return std::find(tags.begin(), tags.end(), tag) != tags.end();
  }
};

// One particle array as it goes to the file: a tag, a kind, a block, and the
// source (component `comp` of a Snapshot real array, or -1 for zero padding).
struct OutArray {
  std::string tag;
  int kind = kReal;
  int block = 0;  // zero-based: 0 hydro, 1 sinks, 2 (unused), 3 MHD
  const Snapshot::RealArray* real = nullptr;
  int comp = 0;
  const std::vector<std::int8_t>* i1 = nullptr;
  const std::vector<std::int64_t>* i8 = nullptr;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Phantom tags of the components of a multi-component array (see header).
std::vector<std::string> component_tags(const std::string& name, int ncomp, bool pad_to_3,
                                        const std::string& path) {
  std::vector<std::string> tags;
  if (ends_with(name, "xyz") && (ncomp <= 3)) {
    const std::string stem = name.substr(0, name.size() - 3);
    const int n = pad_to_3 ? 3 : ncomp;
    for (int c = 0; c < n; ++c) tags.push_back(stem + "xyz"[c]);
    return tags;
  }
  if (pad_to_3)
    throw IoError("mote::io::write_phantom_native: '" + path + "': array '" + name +
                  "' has ncomp " + std::to_string(ncomp) + " (at most 3 allowed)");
  if (ncomp == 1) return {name};
  for (int c = 0; c < ncomp; ++c)
    tags.push_back((name == "dustfrac" || name == "tstop") ? name
                                                           : name + "_" + std::to_string(c + 1));
  return tags;
}

bool is_mhd_array(const std::string& name) {
  return name == "Bxyz" || name == "psi" || name == "divB" || name == "curlBxyz" ||
         name == "divBsymm";
}

void write_native(const std::string& tmp, const std::string& path, const Snapshot& snap) {
  const std::string where = "mote::io::write_phantom_native: '" + path + "'";
  snap.validate(where);
  const std::size_t npart = snap.npart();
  const Snapshot::RealArray* xyz = snap.find_real("xyz");
  const Snapshot::RealArray* h = snap.find_real("h");
  if (!xyz) throw IoError(where + ": a Phantom dump needs particle array 'xyz'");
  if (!h || h->ncomp != 1) throw IoError(where + ": a Phantom dump needs particle array 'h' (ncomp 1)");
  const std::vector<std::int8_t>* itype = snap.find_int8("itype");

  // ---- header ---------------------------------------------------------------
  auto get_int = [&](const std::string& k, long long def) {
    auto it = snap.header_int.find(k);
    return it == snap.header_int.end() ? def : it->second;
  };
  std::vector<long long> npartoftype;
  if (auto it = snap.header_int_array.find("npartoftype"); it != snap.header_int_array.end())
    npartoftype = it->second;
  std::vector<double> massoftype;
  if (auto it = snap.header_real_array.find("massoftype"); it != snap.header_real_array.end())
    massoftype = it->second;
  long long ntypes = std::max<long long>({get_int("ntypes", 1), (long long)npartoftype.size(),
                                          (long long)massoftype.size()});
  if (itype)
    for (std::int8_t t : *itype) ntypes = std::max<long long>(ntypes, t);
  if (npartoftype.empty()) {
    npartoftype.assign(static_cast<std::size_t>(ntypes), 0);
    if (itype) {
      for (std::int8_t t : *itype)
        if (t >= 1) ++npartoftype[static_cast<std::size_t>(t - 1)];
    } else {
      npartoftype[0] = static_cast<long long>(npart);
    }
  }
  npartoftype.resize(static_cast<std::size_t>(ntypes), 0);
  massoftype.resize(static_cast<std::size_t>(ntypes), 0.0);
  const long long nparttot = get_int("nparttot", static_cast<long long>(npart));

  Section<std::int32_t> hint;
  Section<std::int64_t> hint8;
  Section<double> hreal, hreal8;
  auto fits32 = [](long long v) {
    return v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
  };
  auto add_int = [&](const std::string& tag, long long v) {
    if (fits32(v))
      hint.add(tag, static_cast<std::int32_t>(v));
    else
      hint8.add(tag, v);
  };
  // Phantom's order: nparttot, ntypes, npartoftype(:), nblocks, nptmass, ...
  add_int("nparttot", nparttot);
  add_int("ntypes", ntypes);
  for (long long v : npartoftype) add_int("npartoftype", v);
  add_int("nblocks", 1);  // this writer always produces a single block
  for (const char* k : {"nptmass", "ndustlarge", "ndustsmall"})
    add_int(k, get_int(k, 0));  // splash expects at least 7 default ints
  const std::set<std::string> done = {"nparttot", "ntypes",     "nblocks",
                                      "nptmass",  "ndustlarge", "ndustsmall"};
  for (const auto& [k, v] : snap.header_int)
    if (!done.count(k)) add_int(k, v);
  for (const auto& [k, v] : snap.header_int_array)
    if (k != "npartoftype")
      for (long long x : v) add_int(k, x);
  hint8.add("nparttot", nparttot);
  hint8.add("ntypes", ntypes);
  for (long long v : npartoftype) hint8.add("npartoftype", v);

  const std::set<std::string> units = {"udist", "umass", "utime", "umagfd"};
  if (auto it = snap.header_real.find("time"); it != snap.header_real.end()) hreal.add("time", it->second);
  for (const auto& [k, v] : snap.header_real)
    if (k != "time" && !units.count(k)) hreal.add(k, v);
  for (double m : massoftype) hreal.add("massoftype", m);
  for (const auto& [k, v] : snap.header_real_array)
    if (k != "massoftype")
      for (double x : v) hreal.add(k, x);
  for (const char* k : {"udist", "umass", "utime", "umagfd"}) {
    auto it = snap.header_real.find(k);
    hreal8.add(k, it == snap.header_real.end() ? 1.0 : it->second);  // code units if unset
  }

  std::string fileident = "FT:Phantom:Mote (hydro): mote_io";
  if (auto it = snap.header_string.find("fileident");
      it != snap.header_string.end() && it->second.rfind("FT:Phantom", 0) == 0)
    fileident = it->second;
  fileident.resize(kLenId, ' ');

  // ---- particle arrays ------------------------------------------------------
  std::vector<OutArray> arrays;
  const bool mhd = snap.find_real("Bxyz") != nullptr;
  if (itype) arrays.push_back({"itype", kIntKind1, 0, nullptr, 0, itype, nullptr});
  for (const auto& [name, v] : snap.particle_int8)
    if (name != "itype") arrays.push_back({name, kIntKind1, 0, nullptr, 0, &v, nullptr});
  for (const auto& [name, v] : snap.particle_int64)
    arrays.push_back({name, kIntKind8, 0, nullptr, 0, nullptr, &v});
  auto add_real = [&](const Snapshot::RealArray& a, int kind, int block) {
    const bool pad = a.name == "xyz" || a.name == "vxyz";
    const std::vector<std::string> tags = component_tags(a.name, a.ncomp, pad, path);
    for (std::size_t c = 0; c < tags.size(); ++c)
      arrays.push_back({tags[c], kind, block, &a, c < std::size_t(a.ncomp) ? int(c) : -1, nullptr,
                        nullptr});
  };
  add_real(*xyz, kReal, 0);  // splash takes the first three reals as x, y, z
  for (const Snapshot::RealArray& a : snap.particle_real) {
    if (&a == xyz || &a == h) continue;
    if (mhd && is_mhd_array(a.name)) continue;
    add_real(a, kReal, 0);
  }
  add_real(*h, kRealKind4, 0);  // h as real*4, as Phantom writes it
  if (mhd) {
    add_real(*snap.find_real("Bxyz"), kReal, 3);  // Bx, By, Bz lead block 4
    for (const Snapshot::RealArray& a : snap.particle_real)
      if (is_mhd_array(a.name) && a.name != "Bxyz") add_real(a, kReal, 3);
  }

  const int nblocks = mhd ? 4 : 2;
  std::int32_t nums[4][kNumKinds] = {};
  for (const OutArray& a : arrays) ++nums[a.block][a.kind];
  const std::int64_t blocklen[4] = {static_cast<std::int64_t>(npart), 0, 0,
                                    mhd ? static_cast<std::int64_t>(npart) : 0};

  // ---- write ----------------------------------------------------------------
  RecordWriter w(tmp);
  {
    std::vector<char> rec;
    append_bytes(rec, kInt1);
    append_bytes(rec, static_cast<double>(kInt2));
    append_bytes(rec, kInt2);
    append_bytes(rec, kFormatVersion);
    append_bytes(rec, kInt1o);
    w.record(rec);
    w.record(fileident.data(), fileident.size());
  }
  auto write_section = [&](const auto& sec) {
    const auto n = static_cast<std::int32_t>(sec.tags.size());
    w.record(&n, sizeof n);
    if (n > 0) {
      w.tags(sec.tags);
      w.record_of(sec.values);
    }
  };
  const std::int32_t zero = 0;
  write_section(hint);                        // default int
  for (int k = 0; k < 3; ++k) w.record(&zero, sizeof zero);  // int*1, int*2, int*4
  write_section(hint8);                       // int*8
  write_section(hreal);                       // default real (real*8)
  w.record(&zero, sizeof zero);               // real*4
  write_section(hreal8);                      // real*8

  const std::int32_t nblockarrays = nblocks;
  w.record(&nblockarrays, sizeof nblockarrays);
  for (int b = 0; b < nblocks; ++b) {
    std::vector<char> rec;
    append_bytes(rec, blocklen[b]);
    for (int k = 0; k < kNumKinds; ++k) append_bytes(rec, nums[b][k]);
    w.record(rec);
  }
  std::vector<double> d;
  std::vector<float> f;
  for (int b = 0; b < nblocks; ++b) {
    for (int k = 0; k < kNumKinds; ++k) {
      for (const OutArray& a : arrays) {
        if (a.block != b || a.kind != k) continue;
        w.tags({a.tag});
        if (a.i1) {
          w.record_of(*a.i1);
        } else if (a.i8) {
          w.record_of(*a.i8);
        } else {
          const std::size_t nc = static_cast<std::size_t>(a.real->ncomp);
          auto value = [&](std::size_t i) {
            return a.comp < 0 ? 0.0 : a.real->data[i * nc + static_cast<std::size_t>(a.comp)];
          };
          if (k == kRealKind4) {
            f.resize(npart);
            for (std::size_t i = 0; i < npart; ++i) f[i] = static_cast<float>(value(i));
            w.record_of(f);
          } else {
            d.resize(npart);
            for (std::size_t i = 0; i < npart; ++i) d[i] = value(i);
            w.record_of(d);
          }
        }
      }
    }
  }
  w.close();
}

// ---------------------------------------------------------------- reading --

class RecordReader {
 public:
  explicit RecordReader(const std::string& path) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      throw IoError("mote::io::read_phantom_native: '" + path + "': no such file");
    in_.open(path, std::ios::binary);
    if (!in_) throw IoError("mote::io::read_phantom_native: cannot open '" + path + "'");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw IoError("mote::io::read_phantom_native: '" + path_ + "': " + what);
  }

  std::vector<char> record(const std::string& what) {
    std::vector<char> out;
    for (bool more = true; more;) {
      std::int32_t lead = 0, trail = 0;
      if (!in_.read(reinterpret_cast<char*>(&lead), sizeof lead))
        fail("unexpected end of file reading " + what);
      more = lead < 0;
      const std::size_t len = static_cast<std::size_t>(lead < 0 ? -static_cast<long long>(lead) : lead);
      const std::size_t old = out.size();
      out.resize(old + len);
      if (len > 0 && !in_.read(out.data() + old, static_cast<std::streamsize>(len)))
        fail("unexpected end of file reading " + what);
      if (!in_.read(reinterpret_cast<char*>(&trail), sizeof trail) ||
          static_cast<std::size_t>(trail < 0 ? -static_cast<long long>(trail) : trail) != len)
        fail("corrupt record marker in " + what);
    }
    return out;
  }

  template <class T>
  std::vector<T> values(const std::string& what, std::size_t n) {
    const std::vector<char> r = record(what);
    if (r.size() != n * sizeof(T))
      fail(what + ": record holds " + std::to_string(r.size()) + " bytes, expected " +
           std::to_string(n * sizeof(T)));
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), r.data(), r.size());
    return v;
  }

  std::vector<std::string> tags(const std::string& what, std::size_t n) {
    const std::vector<char> r = record(what);
    if (r.size() != n * kLenTag) fail(what + ": wrong tag record length");
    std::vector<std::string> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = rtrim(std::string(r.data() + i * kLenTag, kLenTag));
    return t;
  }

  std::int32_t int32(const std::string& what) { return values<std::int32_t>(what, 1)[0]; }

 private:
  std::string path_;
  std::ifstream in_;
};

// Values of one header section, widened to long long or double.
template <class T>
std::vector<T> widen(RecordReader& r, int kind, std::size_t n, const std::string& what) {
  std::vector<T> out;
  auto take = [&](auto tag_type) {
    using S = decltype(tag_type);
    for (S v : r.values<S>(what, n)) out.push_back(static_cast<T>(v));
  };
  switch (kind) {
    case kInt: case kIntKind4: take(std::int32_t{}); break;
    case kIntKind1: take(std::int8_t{}); break;
    case kIntKind2: take(std::int16_t{}); break;
    case kIntKind8: take(std::int64_t{}); break;
    case kRealKind4: take(float{}); break;
    default: take(double{}); break;
  }
  return out;
}

bool is_header_array_name(const std::string& tag) {
  return tag == "npartoftype" || tag == "massoftype" || tag == "grainsize" || tag == "graindens" ||
         tag == "mdust_in";
}

template <class T>
void store_header(const std::vector<std::string>& tags, const std::vector<T>& vals,
                  std::map<std::string, T>& scalars, std::map<std::string, std::vector<T>>& arrays,
                  const std::set<std::string>& taken) {
  std::map<std::string, std::vector<T>> grouped;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (tags[i].empty() || taken.count(tags[i])) continue;
    if (!grouped.count(tags[i])) order.push_back(tags[i]);
    grouped[tags[i]].push_back(vals[i]);
  }
  for (const std::string& t : order) {
    if (scalars.count(t) || arrays.count(t)) continue;  // first section wins
    std::vector<T>& v = grouped[t];
    if (v.size() == 1 && !is_header_array_name(t))
      scalars[t] = v[0];
    else
      arrays[t] = std::move(v);
  }
}

struct InReal {
  std::string tag;
  std::vector<double> data;
};

// Joins per-component arrays back into multi-component Snapshot arrays.
void regroup_reals(std::vector<InReal>& in, std::size_t npart, Snapshot& snap) {
  std::size_t i = 0;
  auto join = [&](const std::string& name, std::size_t first, std::size_t n) {
    Snapshot::RealArray a{name, static_cast<int>(n), std::vector<double>(npart * n)};
    for (std::size_t c = 0; c < n; ++c)
      for (std::size_t p = 0; p < npart; ++p) a.data[p * n + c] = in[first + c].data[p];
    snap.particle_real.push_back(std::move(a));
  };
  while (i < in.size()) {
    const std::string& t = in[i].tag;
    // <stem>x <stem>y <stem>z -> <stem>xyz
    if (!t.empty() && t.back() == 'x' && i + 2 < in.size()) {
      const std::string stem = t.substr(0, t.size() - 1);
      if (in[i + 1].tag == stem + "y" && in[i + 2].tag == stem + "z") {
        join(stem + "xyz", i, 3);
        i += 3;
        continue;
      }
    }
    // name_1 .. name_n -> name (ncomp n)
    if (ends_with(t, "_1")) {
      const std::string stem = t.substr(0, t.size() - 2);
      std::size_t n = 1;
      while (i + n < in.size() && in[i + n].tag == stem + "_" + std::to_string(n + 1)) ++n;
      if (n > 1) {
        join(stem, i, n);
        i += n;
        continue;
      }
    }
    // repeated tag (Phantom's dustfrac, tstop) -> one array
    std::size_t n = 1;
    while (i + n < in.size() && in[i + n].tag == t) ++n;
    join(t, i, n);
    i += n;
  }
}

Snapshot read_native(const std::string& path) {
  RecordReader r(path);
  Snapshot snap;
  {
    const std::vector<char> rec = r.record("the file key");
    if (rec.size() != 24) {
      if (rec.size() == 20) r.fail("single-precision dumps are not supported");
      r.fail("not a Phantom/sphNG dump (first record has " + std::to_string(rec.size()) + " bytes)");
    }
    std::int32_t i1 = 0, i2 = 0, iv = 0, i3 = 0;
    std::memcpy(&i1, rec.data(), 4);
    std::memcpy(&i2, rec.data() + 12, 4);
    std::memcpy(&iv, rec.data() + 16, 4);
    std::memcpy(&i3, rec.data() + 20, 4);
    if ((i1 != kInt1 && i1 != kInt1o) || (i2 != kInt2 && i2 != kInt2o) || i3 != kInt1o)
      r.fail("bad magic numbers (not a Phantom dump, or wrong endianness)");
    if (iv > kFormatVersion) r.fail("format version " + std::to_string(iv) + " is newer than supported");
  }
  std::vector<char> id = r.record("the file identifier");
  const std::string fileident = rtrim(std::string(id.begin(), id.end()));
  if (fileident.size() < 2 || fileident[1] != 'T') r.fail("untagged dumps are not supported");
  snap.header_string["fileident"] = fileident;

  static const char* kKindName[kNumKinds] = {"int", "int*1", "int*2", "int*4",
                                             "int*8", "real", "real*4", "real*8"};
  std::set<std::string> none;
  for (int k = 0; k < kNumKinds; ++k) {
    const std::string what = std::string("header ") + kKindName[k] + " section";
    const std::int32_t n = r.int32(what + " count");
    if (n <= 0) continue;
    const std::vector<std::string> tags = r.tags(what + " tags", static_cast<std::size_t>(n));
    if (k < kReal) {
      const auto v = widen<long long>(r, k, static_cast<std::size_t>(n), what);
      store_header(tags, v, snap.header_int, snap.header_int_array, none);
    } else {
      const auto v = widen<double>(r, k, static_cast<std::size_t>(n), what);
      store_header(tags, v, snap.header_real, snap.header_real_array, none);
    }
  }
  if (auto it = snap.header_int.find("nblocks"); it != snap.header_int.end() && it->second != 1)
    r.fail("multi-block (MPI) dumps are not supported");

  const std::int32_t nblockarrays = r.int32("the number of array blocks");
  if (nblockarrays < 1 || nblockarrays > 16) r.fail("implausible number of array blocks");
  std::vector<std::int64_t> len(static_cast<std::size_t>(nblockarrays));
  std::vector<std::array<std::int32_t, kNumKinds>> nums(len.size());
  for (std::size_t b = 0; b < len.size(); ++b) {
    const std::vector<char> rec = r.record("block header " + std::to_string(b + 1));
    if (rec.size() != 8 + 4 * kNumKinds) r.fail("bad block header " + std::to_string(b + 1));
    std::memcpy(&len[b], rec.data(), 8);
    std::memcpy(nums[b].data(), rec.data() + 8, 4 * kNumKinds);
  }
  const std::size_t npart = static_cast<std::size_t>(len[0]);
  std::vector<InReal> reals;
  for (std::size_t b = 0; b < len.size(); ++b) {
    const bool keep = b != 1 && static_cast<std::size_t>(len[b]) == npart;
    for (int k = 0; k < kNumKinds; ++k) {
      for (std::int32_t a = 0; a < nums[b][k]; ++a) {
        const std::string what = "block " + std::to_string(b + 1) + " " + kKindName[k] + " array";
        const std::string tag = r.tags(what + " tag", 1)[0];
        const std::size_t n = static_cast<std::size_t>(len[b]);
        if (!keep) {
          r.record(what + " '" + tag + "'");
          continue;
        }
        const std::string whatn = what + " '" + tag + "'";
        if (k == kIntKind1) {
          snap.particle_int8.emplace_back(tag, r.values<std::int8_t>(whatn, n));
        } else if (k < kReal) {
          std::vector<std::int64_t> v;
          for (long long x : widen<long long>(r, k, n, whatn)) v.push_back(x);
          snap.particle_int64.emplace_back(tag, std::move(v));
        } else {
          reals.push_back({tag, widen<double>(r, k, n, whatn)});
        }
      }
    }
  }
  regroup_reals(reals, npart, snap);
  snap.validate("mote::io::read_phantom_native: '" + path + "'");
  return snap;
}

}  // namespace
}  // namespace detail

void write_phantom_native(const std::string& path, const Snapshot& snap) {
  detail::write_atomically(path, [&](const std::string& tmp) { detail::write_native(tmp, path, snap); });
}

Snapshot read_phantom_native(const std::string& path) { return detail::read_native(path); }

}  // namespace mote::io
