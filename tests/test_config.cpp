// Tests for mote_config: schema defaults, scene files, command-line overrides,
// every user-facing error message, write_toml round trip and parse_command_line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mote/config/config.hpp"

namespace {

using namespace mote::config;
namespace fs = std::filesystem;

Schema make_schema() {
  Schema s;
  s.add_real("hydro.gamma", 1.4, "", "adiabatic index", above(1.0))
      .add_string("hydro.eos", "adiabatic", "equation of state",
                  {"adiabatic", "isothermal", "locally_isothermal"})
      .add_real("hydro.alpha", 1.0, "", "artificial viscosity", at_least(0.0), at_most(1.0))
      .add_real("run.tmax", 0.2, "code time", "end time", above(0.0))
      .add_int("setup.nx", 64, "particles", "particles along x", 1)
      .add_bool("run.verbose", false, "print more")
      .add_string("run.name", "sod", "run label")
      .add_real_list("setup.box", {0.0, 1.0}, "code length", "box extent", 2, 2)
      .add_real("dust.drag.K", 1.0, "", "drag coefficient", at_least(0.0))
      .add_int("seed", 7, "", "random seed");
  return s;
}

class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mote_config_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // The ConfigError message of load(), or "" if it succeeded.
  std::string load_error(const std::string& path, const std::vector<std::string>& overrides = {}) {
    try {
      Scene::load(schema_, path, overrides);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  Schema schema_ = make_schema();
  fs::path dir_;
};

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) \
    << "missing \"" << (needle) << "\" in:\n" << (haystack)

TEST_F(ConfigTest, Defaults) {
  Scene sc = Scene::load(schema_, "", {});
  EXPECT_EQ(sc.source(), "<defaults>");
  EXPECT_DOUBLE_EQ(sc.get_real("hydro.gamma"), 1.4);
  EXPECT_EQ(sc.get_string("hydro.eos"), "adiabatic");
  EXPECT_EQ(sc.get_int("setup.nx"), 64);
  EXPECT_FALSE(sc.get_bool("run.verbose"));
  EXPECT_EQ(sc.get_real_list("setup.box"), (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(sc.get_int("seed"), 7);
  EXPECT_FALSE(sc.is_set("hydro.gamma"));
}

TEST_F(ConfigTest, FileValuesAndNesting) {
  const auto path = write("a.toml",
                          "seed = 3\n[hydro]\ngamma = 1.6667\neos = \"isothermal\"\n"
                          "[setup]\nnx = 128\nbox = [-1, 2.5]\n[run]\nverbose = true\n"
                          "[dust.drag]\nK = 2.5\n");
  Scene sc = Scene::load(schema_, path, {});
  EXPECT_EQ(sc.source(), path);
  EXPECT_DOUBLE_EQ(sc.get_real("hydro.gamma"), 1.6667);
  EXPECT_EQ(sc.get_string("hydro.eos"), "isothermal");
  EXPECT_EQ(sc.get_int("setup.nx"), 128);
  EXPECT_EQ(sc.get_real_list("setup.box"), (std::vector<double>{-1.0, 2.5}));
  EXPECT_TRUE(sc.get_bool("run.verbose"));
  EXPECT_DOUBLE_EQ(sc.get_real("dust.drag.K"), 2.5);
  EXPECT_EQ(sc.get_int("seed"), 3);
  EXPECT_TRUE(sc.is_set("hydro.gamma"));
  EXPECT_FALSE(sc.is_set("run.tmax"));
  // Dotted keys inside a table are the same keys.
  Scene sc2 = Scene::load(schema_, write("b.toml", "hydro.gamma = 2\ndust.drag.K = 0\n"), {});
  EXPECT_DOUBLE_EQ(sc2.get_real("hydro.gamma"), 2.0);
  EXPECT_DOUBLE_EQ(sc2.get_real("dust.drag.K"), 0.0);
}

// A message about a key names where its value came from: the file and line, the command line
// (which wins over the file), or the default, saying where it was not set.
TEST_F(ConfigTest, WhereNamesTheOriginOfEachValue) {
  const auto path = write("a.toml", "seed = 3\n\n[hydro]\ngamma = 1.6\neos = \"isothermal\"\n");
  Scene sc = Scene::load(schema_, path, {"hydro.eos=adiabatic"});
  EXPECT_EQ(sc.where("seed"), path + ":1");
  EXPECT_EQ(sc.where("hydro.gamma"), path + ":4");
  EXPECT_EQ(sc.where("hydro.eos"), "command line");
  EXPECT_EQ(sc.where("setup.nx"), "default, not set in " + path + " or on the command line");
  EXPECT_EQ(sc.with({"hydro.gamma=2"}).where("hydro.gamma"), "command line");
  EXPECT_EQ(sc.with({"hydro.gamma=2"}).where("seed"), path + ":1");  // with() keeps the others
  EXPECT_EQ(sc.with({"hydro.gamma=2"}, "a driver's choice").where("hydro.gamma"), "a driver's choice");
  EXPECT_EQ(Scene::load(schema_, "", {}).where("setup.nx"), "default, not set on the command line");
  EXPECT_THROW(sc.where("hydro.gama"), ConfigError);
}

TEST_F(ConfigTest, IntegersAcceptedForReals) {
  Scene sc = Scene::load(schema_, write("a.toml", "[hydro]\ngamma = 2\n[run]\ntmax = 1\n"), {});
  EXPECT_DOUBLE_EQ(sc.get_real("hydro.gamma"), 2.0);
  EXPECT_DOUBLE_EQ(sc.get_real("run.tmax"), 1.0);
  Scene sc2 = Scene::load(schema_, "", {"hydro.gamma=3"});
  EXPECT_DOUBLE_EQ(sc2.get_real("hydro.gamma"), 3.0);
}

TEST_F(ConfigTest, OverridesBeatFile) {
  const auto path = write("a.toml", "[hydro]\ngamma = 1.6\neos = \"isothermal\"\n");
  Scene sc = Scene::load(schema_, path,
                         {"hydro.gamma=1.3", "hydro.eos=\"adiabatic\"", "setup.nx = 10",
                          "run.verbose=yes", "run.name=my run", "setup.nx=12"});
  EXPECT_DOUBLE_EQ(sc.get_real("hydro.gamma"), 1.3);
  EXPECT_EQ(sc.get_string("hydro.eos"), "adiabatic");
  EXPECT_EQ(sc.get_int("setup.nx"), 12);  // the last override wins
  EXPECT_TRUE(sc.get_bool("run.verbose"));
  EXPECT_EQ(sc.get_string("run.name"), "my run");
  EXPECT_TRUE(sc.is_set("setup.nx"));
}

TEST_F(ConfigTest, BoolSpellings) {
  for (const char* t : {"true", "1", "yes", "on", "TRUE"})
    EXPECT_TRUE(Scene::load(schema_, "", {std::string("run.verbose=") + t}).get_bool("run.verbose")) << t;
  for (const char* f : {"false", "0", "no", "off"})
    EXPECT_FALSE(Scene::load(schema_, "", {std::string("run.verbose=") + f}).get_bool("run.verbose")) << f;
  EXPECT_HAS(load_error("", {"run.verbose=maybe"}), "key 'run.verbose' expects a boolean");
}

TEST_F(ConfigTest, ListParsing) {
  using V = std::vector<double>;
  EXPECT_EQ(Scene::load(schema_, "", {"setup.box=1,2"}).get_real_list("setup.box"), (V{1, 2}));
  EXPECT_EQ(Scene::load(schema_, "", {"setup.box=[-1.5, 3e2]"}).get_real_list("setup.box"),
            (V{-1.5, 300}));
  EXPECT_EQ(Scene::load(schema_, "", {"setup.box= [ 0 , 1 ] "}).get_real_list("setup.box"), (V{0, 1}));
  std::string e = load_error("", {"setup.box=1,x"});
  EXPECT_HAS(e, "command line: key 'setup.box' expects a list of real numbers");
  EXPECT_HAS(e, "\"x\"");
  e = load_error("", {"setup.box=1,2,3"});
  EXPECT_HAS(e, "command line: key 'setup.box' must have 2 elements, got 3");
  e = load_error(write("a.toml", "[setup]\nbox = [1, \"a\"]\n"));
  EXPECT_HAS(e, "a.toml: key 'setup.box' expects a list of real numbers, got string \"a\"");
  e = load_error(write("b.toml", "[setup]\nbox = 1.0\n"));
  EXPECT_HAS(e, "key 'setup.box' expects a list of real numbers, got real number 1");
}

TEST_F(ConfigTest, MissingFile) {
  const std::string path = (dir_ / "nope.toml").string();
  EXPECT_HAS(load_error(path), "cannot open scene file '" + path + "': No such file or directory");
}

TEST_F(ConfigTest, MalformedToml) {
  const auto path = write("bad.toml", "[hydro]\ngamma = = 1.4\n");
  const std::string e = load_error(path);
  EXPECT_HAS(e, path + ":2:");
  EXPECT_HAS(e, ": TOML parse error: ");
}

TEST_F(ConfigTest, UnknownKeySuggestsNearest) {
  const auto path = write("a.toml", "[hydro]\ngama = 1.4\n");
  EXPECT_HAS(load_error(path), path + ": unknown key 'hydro.gama' (did you mean 'hydro.gamma'?)");
  EXPECT_HAS(load_error("", {"hydro.gama=1.4"}),
             "command line: unknown key 'hydro.gama' (did you mean 'hydro.gamma'?)");
  // Right name, wrong or missing section.
  EXPECT_HAS(load_error("", {"gamma=1.4"}), "(did you mean 'hydro.gamma'?)");
  EXPECT_HAS(load_error("", {"eos.tmax=1"}), "(did you mean 'run.tmax'?)");
  EXPECT_HAS(load_error(write("b.toml", "[hydor]\ngamma = 1.4\n")),
             "unknown key 'hydor.gamma' (did you mean 'hydro.gamma'?)");
  // Nothing close: no suggestion.
  const std::string e = load_error("", {"completely_unrelated_thing=1"});
  EXPECT_HAS(e, "unknown key 'completely_unrelated_thing'");
  EXPECT_EQ(e.find("did you mean"), std::string::npos);
  EXPECT_EQ(schema_.nearest("hydro.gamm"), "hydro.gamma");
  EXPECT_EQ(schema_.nearest("Hydro.Gamma"), "hydro.gamma");
}

TEST_F(ConfigTest, WrongType) {
  const auto path = write("a.toml", "[hydro]\ngamma = \"abc\"\n");
  EXPECT_HAS(load_error(path), path + ": key 'hydro.gamma' expects a real number, got string \"abc\"");
  EXPECT_HAS(load_error("", {"hydro.gamma=abc"}),
             "command line: key 'hydro.gamma' expects a real number, got string \"abc\"");
  // A real for an integer key is an error, in the file and on the command line.
  EXPECT_HAS(load_error(write("b.toml", "[setup]\nnx = 1.5\n")),
             "key 'setup.nx' expects an integer, got real number 1.5");
  EXPECT_HAS(load_error("", {"setup.nx=1.5"}),
             "command line: key 'setup.nx' expects an integer, got real number 1.5");
  EXPECT_HAS(load_error(write("c.toml", "[run]\nverbose = 1\n")),
             "key 'run.verbose' expects a boolean, got integer 1");
  EXPECT_HAS(load_error(write("d.toml", "[hydro]\neos = 3\n")),
             "key 'hydro.eos' expects a string, got integer 3");
  EXPECT_HAS(load_error(write("e.toml", "hydro = 3\n")), "'hydro' is a section");
  EXPECT_HAS(load_error(write("f.toml", "[hydro.gamma]\nx = 1\n")),
             "key 'hydro.gamma' expects a real number, got table");
}

TEST_F(ConfigTest, OutOfRange) {
  const auto path = write("a.toml", "[hydro]\ngamma = 0.9\n");
  EXPECT_HAS(load_error(path), path + ": key 'hydro.gamma' must be > 1, got 0.9");
  EXPECT_HAS(load_error("", {"hydro.alpha=2"}),
             "command line: key 'hydro.alpha' must be >= 0 and <= 1, got 2");
  EXPECT_HAS(load_error("", {"setup.nx=0"}), "key 'setup.nx' must be >= 1, got 0");
  EXPECT_HAS(load_error("", {"run.tmax=0"}), "key 'run.tmax' must be > 0, got 0");
  EXPECT_HAS(load_error("", {"hydro.gamma=nan"}), "key 'hydro.gamma' expects a real number");
  EXPECT_EQ(load_error("", {"hydro.alpha=0", "hydro.alpha=1"}), "");  // inclusive ends
}

TEST_F(ConfigTest, BadChoice) {
  const auto path = write("a.toml", "[hydro]\neos = \"foo\"\n");
  EXPECT_HAS(load_error(path),
             path + ": key 'hydro.eos' must be one of adiabatic, isothermal, locally_isothermal; "
                    "got \"foo\"");
  EXPECT_HAS(load_error("", {"hydro.eos=foo"}), "command line: key 'hydro.eos' must be one of");
}

TEST_F(ConfigTest, MalformedOverride) {
  EXPECT_HAS(load_error("", {"foo"}), "command line: expected key=value, got 'foo'");
  EXPECT_HAS(load_error("", {"=3"}), "command line: expected key=value, got '=3'");
}

TEST_F(ConfigTest, ReportsEveryProblemAndReturnsNothing) {
  const auto path = write("a.toml", "[hydro]\ngamma = 0.5\neos = \"x\"\n");
  const std::string e = load_error(path, {"setup.nx=0"});
  EXPECT_HAS(e, "hydro.gamma");
  EXPECT_HAS(e, "hydro.eos");
  EXPECT_HAS(e, "setup.nx");
}

TEST_F(ConfigTest, WrongGetterThrows) {
  Scene sc = Scene::load(schema_, "", {});
  EXPECT_THROW(sc.get_int("hydro.gamma"), ConfigError);
  EXPECT_THROW(sc.get_real("hydro.nope"), ConfigError);
  EXPECT_THROW(sc.is_set("hydro.nope"), ConfigError);
}

TEST_F(ConfigTest, SchemaRejectsBadDeclarations) {
  Schema s;
  s.add_real("a.b", 1.0, "", "");
  EXPECT_THROW(s.add_real("a.b", 1.0, "", ""), ConfigError);        // duplicate
  EXPECT_THROW(s.add_int("a", 1, "", ""), ConfigError);             // a is a section
  EXPECT_THROW(s.add_int("a.b.c", 1, "", ""), ConfigError);         // a.b is a key
  EXPECT_THROW(s.add_real("x", 0.0, "", "", above(0.0)), ConfigError);  // default out of range
  EXPECT_THROW(s.add_string("y", "q", "", {"a", "b"}), ConfigError);
  EXPECT_THROW(s.add_bool("bad key", true, ""), ConfigError);
}

TEST_F(ConfigTest, WriteTomlRoundTrip) {
  Scene sc = Scene::load(schema_, write("a.toml", "[hydro]\ngamma = 1.1\n"),
                         {"run.name=a \"quoted\" \\ name", "setup.box=[0.1, 1e20]", "run.tmax=0.3",
                          "dust.drag.K=1e-300"});
  std::ostringstream os;
  sc.write_toml(os);
  const auto path = write("record.toml", os.str());
  Scene back = Scene::load(schema_, path, {});
  for (const KeySpec& k : schema_.keys()) {
    switch (k.type) {
      case KeyType::Bool: EXPECT_EQ(back.get_bool(k.key), sc.get_bool(k.key)); break;
      case KeyType::Int: EXPECT_EQ(back.get_int(k.key), sc.get_int(k.key)); break;
      case KeyType::Real: EXPECT_EQ(back.get_real(k.key), sc.get_real(k.key)) << k.key; break;
      case KeyType::String: EXPECT_EQ(back.get_string(k.key), sc.get_string(k.key)); break;
      case KeyType::RealList: EXPECT_EQ(back.get_real_list(k.key), sc.get_real_list(k.key)); break;
    }
    EXPECT_TRUE(back.is_set(k.key));
  }
  EXPECT_HAS(os.str(), "[dust.drag]\nK = 1e-300");
  EXPECT_HAS(os.str(), "gamma = 1.1");
  EXPECT_LT(os.str().find("seed = 7"), os.str().find("[hydro]"));  // top level, before tables
}

TEST_F(ConfigTest, PrintHelpListsEveryKey) {
  std::ostringstream os;
  schema_.print_help(os);
  const std::string h = os.str();
  for (const KeySpec& k : schema_.keys()) EXPECT_HAS(h, k.key);
  EXPECT_HAS(h, "[hydro]");
  EXPECT_HAS(h, "> 1");
  EXPECT_HAS(h, "one of adiabatic, isothermal, locally_isothermal");
  EXPECT_HAS(h, "adiabatic index");
  std::ostringstream us;
  print_usage(us, "mote-sod", schema_);
  EXPECT_HAS(us.str(), "usage: mote-sod");
  EXPECT_HAS(us.str(), "--backend");
  EXPECT_HAS(us.str(), "hydro.gamma");
}

CommandLine parse(std::vector<std::string> args) {
  std::vector<const char*> argv{"app"};
  for (const auto& a : args) argv.push_back(a.c_str());
  return parse_command_line(static_cast<int>(argv.size()), argv.data());
}

std::string parse_error(std::vector<std::string> args) {
  try {
    parse(std::move(args));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST_F(ConfigTest, CommandLineDefaults) {
  CommandLine cl = parse({});
  EXPECT_EQ(cl.scene_path, "");
  EXPECT_TRUE(cl.overrides.empty());
  EXPECT_EQ(cl.out_dir, "out");
  EXPECT_EQ(cl.backend, "openmp");
  EXPECT_EQ(cl.threads, 0);
  EXPECT_EQ(cl.restart_from, "");
  EXPECT_FALSE(cl.help);
}

TEST_F(ConfigTest, CommandLineFull) {
  const auto existing = write("scene_no_ext", "");
  CommandLine cl = parse({"scenes/sod.toml", "hydro.gamma=1.4", "--out", "runs/a", "--backend=serial",
                          "--threads", "4", "--restart=snap_0010.h5", "run.name=x=y", "-h"});
  EXPECT_EQ(cl.scene_path, "scenes/sod.toml");
  EXPECT_EQ(cl.overrides, (std::vector<std::string>{"hydro.gamma=1.4", "run.name=x=y"}));
  EXPECT_EQ(cl.out_dir, "runs/a");
  EXPECT_EQ(cl.backend, "serial");
  EXPECT_EQ(cl.threads, 4);
  EXPECT_EQ(cl.restart_from, "snap_0010.h5");
  EXPECT_TRUE(cl.help);
  EXPECT_EQ(parse({existing, "--out=o", "--threads=2", "--help"}).scene_path, existing);
  EXPECT_EQ(parse({"--backend", "cuda"}).backend, "cuda");
}

TEST_F(ConfigTest, CommandLineErrors) {
  EXPECT_HAS(parse_error({"--backend", "gpu"}), "unknown backend 'gpu'");
  EXPECT_HAS(parse_error({"--backend", "gpu"}), "serial, threads, openmp, cuda");
  EXPECT_HAS(parse_error({"--threads", "0"}), "--threads expects an integer >= 1, got '0'");
  EXPECT_HAS(parse_error({"--threads", "x"}), "--threads");
  EXPECT_HAS(parse_error({"--threads", "-2"}), "--threads");
  EXPECT_HAS(parse_error({"--out"}), "option --out needs a value");
  EXPECT_HAS(parse_error({"--frobnicate"}), "unknown option '--frobnicate'");
  EXPECT_HAS(parse_error({"a.toml", "b.toml"}), "more than one scene file");
  EXPECT_HAS(parse_error({"foo"}), "command line: expected key=value, got 'foo'");
}

// The numeric options of the drivers (mote-study --rounds, mote-bench --n, ...): all of the text a
// number, in bounds, or a ConfigError naming the option, the text and what was expected.
TEST(DriverOptions, NumbersAreWholeTextAndInBounds) {
  EXPECT_EQ(option_whole_number("--rounds", "3"), 3);
  EXPECT_EQ(option_whole_number("--rounds", "+3"), 3);
  EXPECT_EQ(option_whole_number("--x", "0", 0), 0);
  EXPECT_DOUBLE_EQ(option_positive_real("--tol", "1e-3"), 1e-3);
  EXPECT_DOUBLE_EQ(option_positive_real("--n", "1e6"), 1e6);
  auto error = [](auto f) -> std::string {
    try {
      f();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  for (const char* bad : {"", "2x", "two", "1.5", "0", "-1", " 3"})
    EXPECT_EQ(error([&] { option_whole_number("--rounds", bad); }),
              std::string("--rounds '") + bad + "': expected a whole number >= 1");
  // above the bound (2^30 unless given), so that an int caller cannot wrap: 4294967297 is not 1
  EXPECT_EQ(error([&] { option_whole_number("--threads", "4294967297"); }),
            "--threads '4294967297': expected a whole number >= 1 and <= 1073741824");
  EXPECT_EQ(error([&] { option_whole_number("--x", "11", 1, 10); }), "--x '11': expected a whole number >= 1 and <= 10");
  for (const char* bad : {"", "abc", "0", "-1e-3", "inf", "nan", "1e-3x"})
    EXPECT_EQ(error([&] { option_positive_real("--tol", bad); }),
              std::string("--tol '") + bad + "': expected a positive number");
}

}  // namespace
