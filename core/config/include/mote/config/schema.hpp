// Typed key schema for Mote scene files: every key has a type, default, unit,
// help text and optional bounds or choices. Scene (scene.hpp) checks files and
// command-line overrides against it; print_help() documents every key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

namespace mote::config {

// Every user-facing configuration problem (bad file, bad key, bad value, bad flag).
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class KeyType { Bool, Int, Real, String, RealList };

// "boolean", "integer", "real number", "string", "list of real numbers".
std::string_view type_name(KeyType type);

// A typed value; the alternative index follows KeyType.
using Value = std::variant<bool, long long, double, std::string, std::vector<double>>;

// One side of a numeric range for real keys; unset (the default) means unbounded.
struct Bound {
  double value = 0.0;
  bool inclusive = false;
  bool set = false;
};
inline Bound above(double v) { return {v, false, true}; }     // > v
inline Bound at_least(double v) { return {v, true, true}; }   // >= v
inline Bound below(double v) { return {v, false, true}; }     // < v
inline Bound at_most(double v) { return {v, true, true}; }    // <= v

struct KeySpec {
  std::string key;           // dotted, e.g. "hydro.gamma"
  KeyType type = KeyType::Real;
  std::string default_text;  // the default as TOML text, e.g. 1.4, "adiabatic", [0.0, 1.0]
  std::string unit;          // free text, may be empty (dimensionless)
  std::string help;
  Value default_value;
  // Real keys: optional lower/upper bound, each inclusive or exclusive.
  Bound lo, hi;
  // Int keys: optional inclusive bounds.
  std::optional<long long> int_min, int_max;
  // String keys: allowed values; empty means any string.
  std::vector<std::string> choices;
  // RealList keys: allowed number of elements.
  std::size_t min_len = 0, max_len = SIZE_MAX;

  // Human-readable constraint, e.g. "> 1", ">= 0 and <= 1", "one of a, b",
  // "3 elements"; empty when unconstrained.
  std::string constraint_text() const;
};

class Schema {
 public:
  // key is dotted: "hydro.gamma", "run.tmax", "setup.nx". Section = text before the
  // last dot. Each add_* throws ConfigError on a malformed or duplicate key, a key
  // that clashes with another key's section, or a default that breaks its own bounds.
  Schema& add_bool(std::string key, bool def, std::string help);
  Schema& add_int(std::string key, long long def, std::string unit, std::string help,
                  std::optional<long long> min = {}, std::optional<long long> max = {});
  Schema& add_real(std::string key, double def, std::string unit, std::string help,
                   Bound lo = {}, Bound hi = {});
  // Empty choices = any string.
  Schema& add_string(std::string key, std::string def, std::string help,
                     std::vector<std::string> choices = {});
  Schema& add_real_list(std::string key, std::vector<double> def, std::string unit,
                        std::string help, std::size_t min_len = 0,
                        std::size_t max_len = SIZE_MAX);

  const KeySpec* find(const std::string& key) const;  // nullptr if absent
  // True if some key lies below `section` (e.g. "dust" or "dust.drag").
  bool has_section(const std::string& section) const;
  // Nearest valid key by edit distance (full dotted key; a key with the same last
  // component also counts as near). Empty if the schema has nothing close.
  std::string nearest(const std::string& key) const;
  // Every key grouped by section: key, type, default, unit, bounds/choices, help.
  void print_help(std::ostream& os) const;

  const std::vector<KeySpec>& keys() const { return specs_; }  // in declaration order

 private:
  Schema& add(KeySpec spec);
  std::vector<KeySpec> specs_;
  std::unordered_map<std::string, std::size_t> index_;
};

}  // namespace mote::config
