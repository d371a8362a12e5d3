// Tests of mote_io: HDF5 round trip (bit-exact, Phantom HDF5 layout checked with
// h5py when available), atomic writes, error reporting, and the Phantom native
// dump read back by our reader and by `splash to ascii`.
//
// `splash to ascii --codeunits <dump>` writes <dump>.ascii whose last '#' line
// labels the columns; for a hydro dump with massoftype set (splash 3.6) they are:
//   x  y  z  particle mass  h  density  v_x  v_y  v_z  u  <further reals,
//   e.g. \alpha>  itype
// where particle mass = massoftype(itype), density = m (hfact/h)^3 is computed by
// splash from the real*4 h, and the itype column is splash's particle type
// (1 gas, 2 dust). Integer arrays other than itype (iorig) are not shown.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mote/io/io.hpp"

namespace fs = std::filesystem;
using mote::io::IoError;
using mote::io::Snapshot;

namespace {

// A fresh directory under the system temp dir, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "mote_io_test_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A snapshot with every kind of header entry and several particle arrays.
Snapshot random_snapshot(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Snapshot s;
  s.header_real = {{"time", 0.1 + 1e-17},      {"gamma", 5.0 / 3.0}, {"hfact", 1.2},
                   {"udist", 1.495978707e13},  {"umass", 1.98847e33}, {"utime", 5.0226e6},
                   {"umagfd", 3.5e-7},         {"dtnext", -0.0},
                   {"tiny", std::numeric_limits<double>::denorm_min()},
                   {"big", std::numeric_limits<double>::max()},
                   {"inf", std::numeric_limits<double>::infinity()},
                   {"nan", std::numeric_limits<double>::quiet_NaN()}};
  s.header_int = {{"nparttot", static_cast<long long>(n)}, {"ndim", 3}, {"ntypes", 2},
                  {"isink", -1}, {"huge", std::numeric_limits<long long>::max()},
                  {"most_negative", std::numeric_limits<long long>::min()}};
  s.header_real_array = {{"massoftype", {1.0 / 3.0, 1e-3}}, {"grainsize", {1e-4}}, {"no_values", {}}};
  s.header_int_array = {{"npartoftype", {static_cast<long long>(n) - 10, 10}}, {"one", {7}}};
  s.header_string = {{"fileident", "FT:Phantom:Mote test"},
                     {"mote_scene", "[scene]\nname = \"test\"\n# comment with ü\n\n"},
                     {"empty", ""}};
  Snapshot::RealArray xyz{"xyz", 3, {}}, vxyz{"vxyz", 3, {}}, h{"h", 1, {}}, u{"u", 1, {}},
      dustfrac{"dustfrac", 2, {}}, alpha{"alpha", 1, {}};
  std::vector<std::int8_t> itype;
  std::vector<std::int64_t> iorig;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) xyz.data.push_back(uni(rng));
    for (int c = 0; c < 3; ++c) vxyz.data.push_back(uni(rng) * 1e-3);
    h.data.push_back(0.05 + 0.01 * std::abs(uni(rng)));
    u.data.push_back(1.5 + uni(rng));
    dustfrac.data.push_back(0.01 * std::abs(uni(rng)));
    dustfrac.data.push_back(0.02 * std::abs(uni(rng)));
    alpha.data.push_back(std::abs(uni(rng)));
    itype.push_back(i + 10 >= n ? 2 : 1);
    iorig.push_back(static_cast<std::int64_t>(i) * 1000003 + (std::int64_t(1) << 40));
  }
  s.particle_real = {xyz, vxyz, h, u, dustfrac, alpha};
  s.particle_int8 = {{"itype", itype}};
  s.particle_int64 = {{"iorig", iorig}};
  return s;
}

void expect_bit_equal(const Snapshot& a, const Snapshot& b) {
  ASSERT_EQ(a.header_real.size(), b.header_real.size());
  for (const auto& [k, v] : a.header_real) {
    ASSERT_TRUE(b.header_real.count(k)) << k;
    EXPECT_TRUE(same_bits(v, b.header_real.at(k))) << k;
  }
  EXPECT_EQ(a.header_int, b.header_int);
  EXPECT_EQ(a.header_int_array, b.header_int_array);
  EXPECT_EQ(a.header_string, b.header_string);
  ASSERT_EQ(a.header_real_array.size(), b.header_real_array.size());
  for (const auto& [k, v] : a.header_real_array) {
    ASSERT_TRUE(b.header_real_array.count(k)) << k;
    const auto& w = b.header_real_array.at(k);
    ASSERT_EQ(v.size(), w.size()) << k;
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(same_bits(v[i], w[i])) << k;
  }
  ASSERT_EQ(a.particle_real.size(), b.particle_real.size());
  for (std::size_t j = 0; j < a.particle_real.size(); ++j) {
    const auto& x = a.particle_real[j];
    const auto& y = b.particle_real[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.ncomp, y.ncomp) << x.name;
    ASSERT_EQ(x.data.size(), y.data.size()) << x.name;
    if (!x.data.empty()) {
      EXPECT_EQ(0, std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(double)))
          << x.name;
    }
  }
  EXPECT_EQ(a.particle_int8, b.particle_int8);
  EXPECT_EQ(a.particle_int64, b.particle_int64);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool have_command(const std::string& cmd) {
  return std::system(("command -v " + cmd + " > /dev/null 2>&1").c_str()) == 0;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

// ------------------------------------------------------------------ HDF5 --

TEST(Hdf5, RoundTripIsBitExact) {
  TempDir dir;
  const Snapshot s = random_snapshot(300, 42);
  ASSERT_EQ(s.npart(), 300u);
  const std::string path = dir.file("snap.h5");
  mote::io::write_hdf5(path, s);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Snapshot r = mote::io::read_hdf5(path);
  EXPECT_EQ(r.npart(), 300u);
  expect_bit_equal(s, r);
  ASSERT_NE(r.find_real("xyz"), nullptr);
  EXPECT_EQ(r.find_real("missing"), nullptr);
}

TEST(Hdf5, EmptySnapshotRoundTrips) {
  TempDir dir;
  Snapshot s;
  s.header_real["time"] = 0.0;
  s.particle_real.push_back({"xyz", 3, {}});
  s.particle_int8.push_back({"itype", {}});
  mote::io::write_hdf5(dir.file("e.h5"), s);
  const Snapshot r = mote::io::read_hdf5(dir.file("e.h5"));
  EXPECT_EQ(r.npart(), 0u);
  expect_bit_equal(s, r);
}

TEST(Hdf5, LayoutFollowsPhantomNamesSeenByH5py) {
  if (!have_command("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import h5py, numpy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 with h5py not available";
  TempDir dir;
  const Snapshot s = random_snapshot(50, 7);
  const std::string path = dir.file("snap.h5");
  mote::io::write_hdf5(path, s);
  const std::string script = dir.file("check.py");
  std::ofstream(script) << R"PY(
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
assert set(f.keys()) == {'header', 'particles'}, list(f.keys())
h, p = f['header'], f['particles']
assert h['time'].shape == () and h['time'].dtype == np.float64
assert h['ntypes'].shape == () and h['ntypes'][()] == 2
assert h['massoftype'].shape == (2,) and h['massoftype'][0] == 1.0 / 3.0
assert list(h['npartoftype'][()]) == [40, 10]
assert h['mote_scene'][()].decode('utf-8').startswith('[scene]')
assert p['xyz'].shape == (50, 3) and p['xyz'].dtype == np.float64
assert p['vxyz'].shape == (50, 3)
assert p['h'].shape == (50,) and p['u'].shape == (50,)
assert p['dustfrac'].shape == (50, 2)
assert p['itype'].dtype == np.int8 and p['itype'].shape == (50,)
assert p['iorig'].dtype == np.int64 and p['iorig'][1] == 1000003 + 2**40
print('ok')
)PY";
  const int rc = std::system(("/usr/bin/python3 " + shell_quote(script) + " " +
                              shell_quote(path) + " > " + shell_quote(dir.file("py.log")) + " 2>&1")
                                 .c_str());
  EXPECT_EQ(rc, 0) << slurp(dir.file("py.log"));
}

TEST(Hdf5, UnsupportedDatasetGivesIoErrorNamingFileAndDataset) {
  if (!have_command("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import h5py, numpy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 with h5py not available";
  TempDir dir;
  const std::string path = dir.file("bad.h5");
  const std::string cmd =
      "/usr/bin/python3 -c \"import sys, h5py, numpy as np; f = h5py.File(sys.argv[1], 'w'); "
      "f['particles/xyz'] = np.zeros((4, 3)); f['particles/pairs'] = np.zeros((4, 2), "
      "dtype=np.int32)\" " + shell_quote(path);
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  try {
    mote::io::read_hdf5(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("/particles/pairs"), std::string::npos) << msg;
  }
}

TEST(Hdf5, MissingFileGivesIoErrorNamingTheFile) {
  const std::string path = "/nonexistent_dir_mote/no_such_snapshot.h5";
  try {
    mote::io::read_hdf5(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Hdf5, NonHdf5FileGivesIoError) {
  TempDir dir;
  std::ofstream(dir.file("junk.h5")) << "this is not HDF5";
  try {
    mote::io::read_hdf5(dir.file("junk.h5"));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.h5"), std::string::npos) << e.what();
  }
}

TEST(Hdf5, FailedOverwriteLeavesOldFileAndNoTmp) {
  TempDir dir;
  const std::string path = dir.file("snap.h5");
  const Snapshot good = random_snapshot(20, 1);
  mote::io::write_hdf5(path, good);
  const std::string before = slurp(path);

  // A dataset name with '/' makes H5Dcreate fail after PATH.tmp was created.
  Snapshot bad = random_snapshot(20, 2);
  bad.particle_real.push_back({"no/such/group", 1, std::vector<double>(20, 1.0)});
  try {
    mote::io::write_hdf5(path, bad);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no/such/group"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(path), before);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  expect_bit_equal(good, mote::io::read_hdf5(path));

  // Inconsistent particle counts are rejected before anything is written.
  Snapshot ragged = good;
  ragged.particle_real[0].data.pop_back();
  EXPECT_THROW(mote::io::write_hdf5(path, ragged), IoError);
  EXPECT_EQ(slurp(path), before);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(Hdf5, WriteIntoUnwritableDirectoryFails) {
  if (geteuid() == 0) GTEST_SKIP() << "running as root: directory permissions are not enforced";
  TempDir dir;
  const fs::path sub = dir.path() / "ro";
  fs::create_directory(sub);
  const std::string path = (sub / "snap.h5").string();
  const Snapshot good = random_snapshot(20, 1);
  mote::io::write_hdf5(path, good);
  const std::string before = slurp(path);
  fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec);
  try {
    mote::io::write_hdf5(path, random_snapshot(20, 3));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  fs::permissions(sub, fs::perms::owner_all);
  EXPECT_EQ(slurp(path), before);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

// -------------------------------------------------------- Phantom native --

namespace {

// 100 particles of two Phantom types with simple, exactly known values.
Snapshot phantom_test_snapshot(int ndim) {
  const int n = 100;
  Snapshot s;
  s.header_real = {{"time", 0.5}, {"gamma", 5.0 / 3.0}, {"hfact", 1.2},
                   {"udist", 1.0}, {"umass", 1.0},      {"utime", 1.0}};
  s.header_int = {{"ntypes", 2}};
  s.header_real_array = {{"massoftype", {1e-2, 2.5e-3}}};
  s.header_int_array = {{"npartoftype", {80, 20}}};
  s.header_string = {{"mote_scene", "dropped = true\n"}};
  Snapshot::RealArray xyz{"xyz", ndim, {}}, v{"vxyz", ndim, {}}, h{"h", 1, {}}, u{"u", 1, {}},
      alpha{"alpha", 1, {}};
  std::vector<std::int8_t> itype;
  std::vector<std::int64_t> iorig;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < ndim; ++c) xyz.data.push_back(0.01 * i + 0.1 * c - 0.3);
    for (int c = 0; c < ndim; ++c) v.data.push_back(1.0 + i + 10.0 * c);
    h.data.push_back(0.1 + 0.001 * i);
    u.data.push_back(1.5 + 0.25 * i);
    alpha.data.push_back(0.01 * i);
    itype.push_back(i < 80 ? 1 : 2);
    iorig.push_back(1000 + i);
  }
  s.particle_real = {xyz, v, h, u, alpha};
  s.particle_int8 = {{"itype", itype}};
  s.particle_int64 = {{"iorig", iorig}};
  return s;
}

struct AsciiTable {
  std::vector<std::string> labels;
  std::vector<std::vector<double>> rows;
  std::string header;  // all '#' lines
  int column(const std::string& label) const {
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == label) return static_cast<int>(i);
    return -1;
  }
};

// Parses splash's ascii output: '#' comment lines, the last of which holds the
// column labels separated by runs of two or more spaces.
AsciiTable read_splash_ascii(const std::string& path) {
  AsciiTable t;
  std::ifstream in(path);
  std::string line, last_comment;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      t.header += line + "\n";
      last_comment = line.substr(1);
      continue;
    }
    std::istringstream ss(line);
    std::vector<double> row;
    double x;
    while (ss >> x) row.push_back(x);
    t.rows.push_back(row);
  }
  std::size_t i = 0;
  while (i < last_comment.size()) {
    while (i < last_comment.size() && last_comment[i] == ' ') ++i;
    std::size_t j = i;
    while (j < last_comment.size() && !(last_comment[j] == ' ' && j + 1 < last_comment.size() &&
                                        last_comment[j + 1] == ' '))
      ++j;
    std::string label = last_comment.substr(i, j - i);
    while (!label.empty() && label.back() == ' ') label.pop_back();
    if (!label.empty()) t.labels.push_back(label);
    i = j;
  }
  return t;
}

void expect_close(double expected, double got, double rel, const std::string& what) {
  EXPECT_LE(std::abs(got - expected), rel * std::abs(expected) + 1e-300)
      << what << ": expected " << expected << " got " << got;
}

}  // namespace

TEST(PhantomNative, ReadBackMatchesWhatWasWritten) {
  TempDir dir;
  const Snapshot s = phantom_test_snapshot(3);
  const std::string path = dir.file("dump_00000");
  mote::io::write_phantom_native(path, s);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const Snapshot r = mote::io::read_phantom_native(path);
  EXPECT_EQ(r.npart(), 100u);
  EXPECT_EQ(r.header_string.at("fileident").rfind("FT:Phantom", 0), 0u);
  EXPECT_EQ(r.header_int.at("nparttot"), 100);
  EXPECT_EQ(r.header_int.at("ntypes"), 2);
  EXPECT_EQ(r.header_int.at("nblocks"), 1);
  EXPECT_EQ(r.header_int_array.at("npartoftype"), (std::vector<long long>{80, 20}));
  EXPECT_EQ(r.header_real_array.at("massoftype"), (std::vector<double>{1e-2, 2.5e-3}));
  EXPECT_EQ(r.header_real.at("time"), 0.5);
  EXPECT_EQ(r.header_real.at("gamma"), 5.0 / 3.0);
  EXPECT_EQ(r.header_real.at("udist"), 1.0);
  EXPECT_EQ(r.header_real.at("umagfd"), 1.0);  // filled in with code units

  for (const char* name : {"xyz", "vxyz", "u", "alpha"}) {
    const auto* a = s.find_real(name);
    const auto* b = r.find_real(name);
    ASSERT_NE(b, nullptr) << name;
    EXPECT_EQ(a->ncomp, b->ncomp) << name;
    EXPECT_EQ(a->data, b->data) << name;  // real*8: exact
  }
  const auto* h = r.find_real("h");
  ASSERT_NE(h, nullptr);
  for (std::size_t i = 0; i < 100; ++i)
    EXPECT_EQ(h->data[i], static_cast<double>(static_cast<float>(s.find_real("h")->data[i])));
  ASSERT_NE(r.find_int8("itype"), nullptr);
  EXPECT_EQ(*r.find_int8("itype"), *s.find_int8("itype"));
  ASSERT_NE(r.find_int64("iorig"), nullptr);
  EXPECT_EQ(*r.find_int64("iorig"), *s.find_int64("iorig"));
}

TEST(PhantomNative, MultiComponentNamesAndPadding) {
  TempDir dir;
  Snapshot s;
  const std::size_t n = 5;
  s.particle_real = {{"xyz", 2, std::vector<double>(2 * n, 1.0)},
                     {"h", 1, std::vector<double>(n, 0.1)},
                     {"deltavxyz", 3, std::vector<double>(3 * n, 2.0)},
                     {"dustfrac", 2, std::vector<double>(2 * n, 0.01)},
                     {"curlv", 4, std::vector<double>(4 * n, 3.0)},
                     {"Bxyz", 3, std::vector<double>(3 * n, 4.0)},
                     {"psi", 1, std::vector<double>(n, 5.0)}};
  const std::string path = dir.file("dump");
  mote::io::write_phantom_native(path, s);
  const std::string bytes = slurp(path);
  for (const char* tag : {"x               ", "z               ", "deltavx         ",
                          "deltavz         ", "dustfrac        ", "curlv_4         ",
                          "Bx              ", "psi             ", "umagfd          "})
    EXPECT_NE(bytes.find(tag), std::string::npos) << tag;

  const Snapshot r = mote::io::read_phantom_native(path);
  const auto* xyz = r.find_real("xyz");
  ASSERT_NE(xyz, nullptr);
  EXPECT_EQ(xyz->ncomp, 3);  // padded to three dimensions
  EXPECT_EQ(xyz->data[0], 1.0);
  EXPECT_EQ(xyz->data[2], 0.0);
  for (const auto& [name, ncomp] : std::vector<std::pair<std::string, int>>{
           {"deltavxyz", 3}, {"dustfrac", 2}, {"curlv", 4}, {"Bxyz", 3}, {"psi", 1}}) {
    const auto* a = r.find_real(name);
    ASSERT_NE(a, nullptr) << name;
    EXPECT_EQ(a->ncomp, ncomp) << name;
    EXPECT_EQ(a->data, s.find_real(name)->data) << name;
  }
}

TEST(PhantomNative, RejectsSnapshotWithoutPositionsAndKeepsOldFile) {
  TempDir dir;
  const std::string path = dir.file("dump");
  mote::io::write_phantom_native(path, phantom_test_snapshot(3));
  const std::string before = slurp(path);
  Snapshot s = phantom_test_snapshot(3);
  s.particle_real.erase(s.particle_real.begin());  // drop xyz
  try {
    mote::io::write_phantom_native(path, s);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(path), before);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_THROW(mote::io::read_phantom_native(dir.file("missing")), IoError);
}

class SplashAscii : public ::testing::TestWithParam<int> {};

TEST_P(SplashAscii, ColumnsMatchWrittenValues) {
  if (!have_command("splash")) GTEST_SKIP() << "splash not on PATH: cannot check the native dump";
  const int ndim = GetParam();
  TempDir dir;
  const Snapshot s = phantom_test_snapshot(ndim);
  const std::string dump = dir.file("dump_00000");
  mote::io::write_phantom_native(dump, s);
  const std::string cmd = "cd " + shell_quote(dir.path().string()) +
                          " && splash to ascii --codeunits dump_00000 < /dev/null > splash.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir.file("splash.log"));
  const std::string ascii = dump + ".ascii";
  ASSERT_TRUE(fs::exists(ascii)) << slurp(dir.file("splash.log"));
  const AsciiTable t = read_splash_ascii(ascii);

  const std::vector<std::string> expected_labels = {
      "x", "y", "z", "particle mass", "h", "density", "v_x", "v_y", "v_z", "u", "\\alpha", "itype"};
  EXPECT_EQ(t.labels, expected_labels) << t.header;
  ASSERT_EQ(t.rows.size(), 100u) << t.header;
  EXPECT_NE(t.header.find("80"), std::string::npos);  // npart line: 80 gas, 20 dust

  const int cx = t.column("x"), cm = t.column("particle mass"), ch = t.column("h"),
            crho = t.column("density"), cvx = t.column("v_x"), cu = t.column("u"),
            calpha = t.column("\\alpha"), ctype = t.column("itype");
  ASSERT_TRUE(cx >= 0 && cm >= 0 && ch >= 0 && crho >= 0 && cvx >= 0 && cu >= 0 && calpha >= 0 &&
              ctype >= 0);
  const auto& xyz = s.find_real("xyz")->data;
  const auto& v = s.find_real("vxyz")->data;
  const double mass[2] = {1e-2, 2.5e-3}, hfact = 1.2;
  for (std::size_t i = 0; i < 100; ++i) {
    const auto& row = t.rows[i];
    ASSERT_EQ(row.size(), t.labels.size()) << "row " << i;
    const std::string at = " (particle " + std::to_string(i) + ")";
    for (int c = 0; c < 3; ++c) {
      const double want = c < ndim ? xyz[i * ndim + c] : 0.0;
      const double vwant = c < ndim ? v[i * ndim + c] : 0.0;
      expect_close(want, row[cx + c], 1e-14, "x" + std::to_string(c) + at);
      expect_close(vwant, row[cvx + c], 1e-14, "v" + std::to_string(c) + at);
    }
    const int type = s.find_int8("itype")->at(i);
    const double m = mass[type - 1];
    const double hf = static_cast<float>(s.find_real("h")->data[i]);  // h is real*4
    expect_close(m, row[cm], 1e-14, "mass" + at);
    expect_close(hf, row[ch], 1e-14, "h" + at);
    expect_close(m * std::pow(hfact / hf, 3), row[crho], 1e-6, "density" + at);
    expect_close(s.find_real("u")->data[i], row[cu], 1e-14, "u" + at);
    expect_close(s.find_real("alpha")->data[i], row[calpha], 1e-14, "alpha" + at);
    EXPECT_EQ(row[ctype], type) << at;
  }
}

INSTANTIATE_TEST_SUITE_P(Dimensions, SplashAscii, ::testing::Values(3, 2, 1));
