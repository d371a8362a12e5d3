// HDF5 snapshot writer/reader (HDF5 C API >= 1.10) following the Phantom HDF5
// dump layout: /header/<name> datasets (0-d scalars, 1-d arrays, strings) and
// /particles/<name> datasets of shape (npart) or (npart, ncomp).
#include "mote/io/hdf5.hpp"

#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <set>
#include <utility>
#include <vector>

namespace mote::io {
namespace detail {
namespace {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer close) : id_(id), close_(close) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  ~Hid() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now and reports whether the close succeeded (H5Fclose flushes).
  bool close() {
    if (id_ < 0) return true;
    const herr_t rc = close_(id_);
    id_ = -1;
    return rc >= 0;
  }

 private:
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// Silences HDF5's automatic error-stack printing for its lifetime: failures are
// reported through IoError instead.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// ---------------------------------------------------------------- writing --

class Writer {
 public:
  // Writes to `tmp`; messages name the destination `path`.
  Writer(std::string tmp, std::string path) : tmp_(std::move(tmp)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& object, const std::string& why) const {
    throw IoError("mote::io::write_hdf5: '" + path_ + "'" +
                  (object.empty() ? std::string() : ": dataset '" + object + "'") + ": " + why);
  }

  Hid check(hid_t id, Hid::Closer close, const std::string& object, const char* what) const {
    if (id < 0) fail(object, std::string(what) + " failed");
    return Hid(id, close);
  }

  // Group whose links remember creation order, so that arrays read back in
  // the order they were written.
  Hid make_group(hid_t file, const char* name) const {
    Hid gcpl = check(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, name, "H5Pcreate");
    if (H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0)
      fail(name, "H5Pset_link_creation_order failed");
    return check(H5Gcreate2(file, name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, name,
                 "H5Gcreate2");
  }

  void write_dataset(hid_t loc, const std::string& object, const std::string& name, hid_t file_type,
                     hid_t mem_type, int rank, const hsize_t* dims, const void* buf,
                     std::size_t nelem) const {
    Hid space = check(rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr),
                      H5Sclose, object, "H5Screate");
    Hid dset = check(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT),
                     H5Dclose, object, "H5Dcreate2");
    if (nelem > 0 && H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
      fail(object, "H5Dwrite failed");
    if (!dset.close()) fail(object, "H5Dclose failed");
  }

  void write_string(hid_t loc, const std::string& object, const std::string& name,
                    const std::string& value) const {
    // Fixed-length, null-padded string of exactly the value's length (as the
    // Fortran writer produces); an empty string is stored as one NUL byte.
    Hid type = check(H5Tcopy(H5T_C_S1), H5Tclose, object, "H5Tcopy");
    const std::size_t len = value.empty() ? 1 : value.size();
    if (H5Tset_size(type.get(), len) < 0 || H5Tset_strpad(type.get(), H5T_STR_NULLPAD) < 0 ||
        H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
      fail(object, "setting up the string type failed");
    std::vector<char> buf(len, '\0');
    std::memcpy(buf.data(), value.data(), value.size());
    write_dataset(loc, object, name, type.get(), type.get(), 0, nullptr, buf.data(), 1);
  }

  void write(const Snapshot& snap) const {
    snap.validate("mote::io::write_hdf5: '" + path_ + "'");
    std::set<std::string> header_names;
    auto claim = [&](const std::string& name) {
      if (name.empty()) fail("", "header entry with an empty name");
      if (!header_names.insert(name).second)
        fail("/header/" + name, "name used by two header entries");
    };
    for (const auto& kv : snap.header_real) claim(kv.first);
    for (const auto& kv : snap.header_int) claim(kv.first);
    for (const auto& kv : snap.header_real_array) claim(kv.first);
    for (const auto& kv : snap.header_int_array) claim(kv.first);
    for (const auto& kv : snap.header_string) claim(kv.first);

    Hid file = check(H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "",
                     "H5Fcreate");
    {
      Hid header = make_group(file.get(), "header");
      const hid_t g = header.get();
      for (const auto& [name, v] : snap.header_string) write_string(g, "/header/" + name, name, v);
      for (const auto& [name, v] : snap.header_int) {
        const long long x = v;
        write_dataset(g, "/header/" + name, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, 0, nullptr, &x, 1);
      }
      for (const auto& [name, v] : snap.header_int_array) {
        const hsize_t dims[1] = {v.size()};
        write_dataset(g, "/header/" + name, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, 1, dims, v.data(),
                      v.size());
      }
      for (const auto& [name, v] : snap.header_real) {
        const double x = v;
        write_dataset(g, "/header/" + name, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0, nullptr, &x,
                      1);
      }
      for (const auto& [name, v] : snap.header_real_array) {
        const hsize_t dims[1] = {v.size()};
        write_dataset(g, "/header/" + name, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, dims,
                      v.data(), v.size());
      }
      if (!header.close()) fail("/header", "H5Gclose failed");
    }
    {
      Hid particles = make_group(file.get(), "particles");
      const hid_t g = particles.get();
      const hsize_t n = snap.npart();
      for (const Snapshot::RealArray& a : snap.particle_real) {
        const hsize_t dims[2] = {n, static_cast<hsize_t>(a.ncomp)};
        write_dataset(g, "/particles/" + a.name, a.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      a.ncomp == 1 ? 1 : 2, dims, a.data.data(), a.data.size());
      }
      for (const auto& [name, v] : snap.particle_int8) {
        const hsize_t dims[1] = {v.size()};
        write_dataset(g, "/particles/" + name, name, H5T_STD_I8LE, H5T_NATIVE_INT8, 1, dims,
                      v.data(), v.size());
      }
      for (const auto& [name, v] : snap.particle_int64) {
        const hsize_t dims[1] = {v.size()};
        write_dataset(g, "/particles/" + name, name, H5T_STD_I64LE, H5T_NATIVE_INT64, 1, dims,
                      v.data(), v.size());
      }
      if (!particles.close()) fail("/particles", "H5Gclose failed");
    }
    if (!file.close()) fail("", "H5Fclose failed (data not flushed)");
  }

 private:
  std::string tmp_;
  std::string path_;
};

// ---------------------------------------------------------------- reading --

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& object, const std::string& why) const {
    throw IoError("mote::io::read_hdf5: '" + path_ + "'" +
                  (object.empty() ? std::string() : ": dataset '" + object + "'") + ": " + why);
  }

  Hid check(hid_t id, Hid::Closer close, const std::string& object, const char* what) const {
    if (id < 0) fail(object, std::string(what) + " failed");
    return Hid(id, close);
  }

  // Names of the datasets directly in `group`, in creation order where the
  // file tracks it (files from write_hdf5), else in name order.
  std::vector<std::string> dataset_names(hid_t group, const std::string& gname) const {
    H5_index_t index = H5_INDEX_NAME;
    {
      Hid gcpl = check(H5Gget_create_plist(group), H5Pclose, gname, "H5Gget_create_plist");
      unsigned flags = 0;
      if (H5Pget_link_creation_order(gcpl.get(), &flags) >= 0 && (flags & H5P_CRT_ORDER_INDEXED))
        index = H5_INDEX_CRT_ORDER;
    }
    std::vector<std::string> names;
    auto collect = [](hid_t, const char* name, const H5L_info_t*, void* op) -> herr_t {
      static_cast<std::vector<std::string>*>(op)->emplace_back(name);
      return 0;
    };
    hsize_t idx = 0;
    if (H5Literate(group, index, H5_ITER_INC, &idx, collect, &names) < 0)
      fail(gname, "listing the group failed");
    std::vector<std::string> datasets;
    for (const std::string& name : names) {
      const hid_t obj = H5Oopen(group, name.c_str(), H5P_DEFAULT);
      if (obj < 0) continue;  // dangling or external link: nothing to read
      const bool is_dataset = H5Iget_type(obj) == H5I_DATASET;
      H5Oclose(obj);
      if (is_dataset) datasets.push_back(name);
    }
    return datasets;
  }

  struct Shape {
    int rank = 0;
    std::vector<hsize_t> dims;
    std::size_t nelem = 1;
  };

  Shape shape_of(hid_t dset, const std::string& object) const {
    Hid space = check(H5Dget_space(dset), H5Sclose, object, "H5Dget_space");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail(object, "H5Sget_simple_extent_ndims failed");
    Shape s;
    s.rank = rank;
    s.dims.resize(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), s.dims.data(), nullptr) < 0)
      fail(object, "H5Sget_simple_extent_dims failed");
    for (hsize_t d : s.dims) s.nelem *= static_cast<std::size_t>(d);
    if (H5Sget_simple_extent_type(space.get()) == H5S_NULL) s.nelem = 0;
    return s;
  }

  template <class T>
  std::vector<T> read_all(hid_t dset, hid_t mem_type, std::size_t nelem,
                          const std::string& object) const {
    std::vector<T> v(nelem);
    if (nelem > 0 && H5Dread(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail(object, "H5Dread failed");
    return v;
  }

  std::string read_string(hid_t dset, hid_t ftype, const Shape& shape,
                          const std::string& object) const {
    if (shape.nelem != 1) fail(object, "only scalar string datasets are supported");
    const htri_t vlen = H5Tis_variable_str(ftype);
    if (vlen < 0) fail(object, "H5Tis_variable_str failed");
    if (vlen > 0) {
      Hid mtype = check(H5Tcopy(H5T_C_S1), H5Tclose, object, "H5Tcopy");
      H5Tset_size(mtype.get(), H5T_VARIABLE);
      char* p = nullptr;
      if (H5Dread(dset, mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
        fail(object, "H5Dread failed");
      std::string s = p ? std::string(p) : std::string();
      Hid space = check(H5Dget_space(dset), H5Sclose, object, "H5Dget_space");
      H5Dvlen_reclaim(mtype.get(), space.get(), H5P_DEFAULT, &p);
      return s;
    }
    const std::size_t len = H5Tget_size(ftype);
    if (len == 0) fail(object, "H5Tget_size failed");
    std::vector<char> buf(len, '\0');
    if (H5Dread(dset, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      fail(object, "H5Dread failed");
    std::string s(buf.data(), len);
    const H5T_str_t pad = H5Tget_strpad(ftype);
    const char padc = pad == H5T_STR_SPACEPAD ? ' ' : '\0';
    if (pad == H5T_STR_NULLTERM) {
      const std::size_t nul = s.find('\0');
      if (nul != std::string::npos) s.resize(nul);
    } else {
      while (!s.empty() && s.back() == padc) s.pop_back();
    }
    return s;
  }

  void read_header_entry(hid_t group, const std::string& name, Snapshot& snap) const {
    const std::string object = "/header/" + name;
    Hid dset = check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, object, "H5Dopen2");
    Hid ftype = check(H5Dget_type(dset.get()), H5Tclose, object, "H5Dget_type");
    const Shape shape = shape_of(dset.get(), object);
    switch (H5Tget_class(ftype.get())) {
      case H5T_FLOAT: {
        auto v = read_all<double>(dset.get(), H5T_NATIVE_DOUBLE, shape.nelem, object);
        if (shape.rank == 0)
          snap.header_real[name] = v.at(0);
        else
          snap.header_real_array[name] = std::move(v);
        break;
      }
      case H5T_INTEGER: {
        auto v = read_all<long long>(dset.get(), H5T_NATIVE_LLONG, shape.nelem, object);
        if (shape.rank == 0)
          snap.header_int[name] = v.at(0);
        else
          snap.header_int_array[name] = std::move(v);
        break;
      }
      case H5T_STRING:
        snap.header_string[name] = read_string(dset.get(), ftype.get(), shape, object);
        break;
      default:
        break;  // compound/enum/... entries have no Snapshot counterpart
    }
  }

  void read_particle_array(hid_t group, const std::string& name, Snapshot& snap) const {
    const std::string object = "/particles/" + name;
    Hid dset = check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, object, "H5Dopen2");
    Hid ftype = check(H5Dget_type(dset.get()), H5Tclose, object, "H5Dget_type");
    const Shape shape = shape_of(dset.get(), object);
    if (shape.rank < 1) fail(object, "particle dataset is not an array");
    std::size_t ncomp = 1;
    for (int r = 1; r < shape.rank; ++r) ncomp *= static_cast<std::size_t>(shape.dims[r]);
    switch (H5Tget_class(ftype.get())) {
      case H5T_FLOAT:
        snap.particle_real.push_back(
            {name, static_cast<int>(ncomp),
             read_all<double>(dset.get(), H5T_NATIVE_DOUBLE, shape.nelem, object)});
        break;
      case H5T_INTEGER:
        if (ncomp != 1) fail(object, "multi-component integer particle arrays are not supported");
        if (H5Tget_size(ftype.get()) == 1)
          snap.particle_int8.emplace_back(
              name, read_all<std::int8_t>(dset.get(), H5T_NATIVE_INT8, shape.nelem, object));
        else
          snap.particle_int64.emplace_back(
              name, read_all<std::int64_t>(dset.get(), H5T_NATIVE_INT64, shape.nelem, object));
        break;
      default:
        fail(object, "unsupported datatype class for a particle array");
    }
  }

  Snapshot read() const {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) fail("", "no such file");
    const htri_t is_hdf5 = H5Fis_hdf5(path_.c_str());
    if (is_hdf5 <= 0) fail("", "not an HDF5 file (or not readable)");
    Hid file = check(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "", "H5Fopen");
    Snapshot snap;
    if (H5Lexists(file.get(), "header", H5P_DEFAULT) > 0) {
      Hid g = check(H5Gopen2(file.get(), "header", H5P_DEFAULT), H5Gclose, "/header", "H5Gopen2");
      for (const std::string& name : dataset_names(g.get(), "/header"))
        read_header_entry(g.get(), name, snap);
    }
    if (H5Lexists(file.get(), "particles", H5P_DEFAULT) > 0) {
      Hid g = check(H5Gopen2(file.get(), "particles", H5P_DEFAULT), H5Gclose, "/particles",
                    "H5Gopen2");
      for (const std::string& name : dataset_names(g.get(), "/particles"))
        read_particle_array(g.get(), name, snap);
    }
    snap.validate("mote::io::read_hdf5: '" + path_ + "'");
    return snap;
  }

 private:
  std::string path_;
};

}  // namespace
}  // namespace detail

void write_hdf5(const std::string& path, const Snapshot& snap) {
  detail::QuietHdf5Errors quiet;
  detail::write_atomically(path,
                           [&](const std::string& tmp) { detail::Writer(tmp, path).write(snap); });
}

Snapshot read_hdf5(const std::string& path) {
  detail::QuietHdf5Errors quiet;
  return detail::Reader(path).read();
}

}  // namespace mote::io
