// A loaded scene: the effective value of every schema key after applying the
// scene TOML file and then command-line key=value overrides. All validation
// happens in load(); a Scene that exists is complete and valid.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "mote/config/schema.hpp"

namespace mote::config {

class Scene {
 public:
  Scene() = default;  // empty: no keys; use load()

  // path may be empty (defaults only). overrides are "key=value" strings; the value
  // is parsed per the key's type (bool: true/false/1/0/yes/no/on/off; list: "1,2,3"
  // or "[1,2,3]"; strings quoted or not). Later overrides win over earlier ones and
  // over the file. Throws ConfigError listing every problem found (one per line).
  static Scene load(const Schema& schema, const std::string& path,
                    const std::vector<std::string>& overrides);

  // Throw ConfigError if the key is not in the schema or has another type.
  bool get_bool(const std::string& key) const;
  long long get_int(const std::string& key) const;
  double get_real(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  std::vector<double> get_real_list(const std::string& key) const;

  // A copy with further key=value overrides applied (checked as in load); the source is kept.
  // `origin` is what where() says for these keys (a driver's choice names its reason).
  Scene with(const std::vector<std::string>& overrides, const std::string& origin = "command line") const;

  bool is_set(const std::string& key) const;  // given in the file or on the command line
  std::string source() const;                 // the scene file path or "<defaults>"
  // Where a key's value came from, to begin a message about it: "scene.toml:12" (file and line),
  // "command line", or "default, not set in scene.toml or on the command line".
  std::string where(const std::string& key) const;
  const Schema& schema() const { return schema_; }

  // Every key with its effective value as a valid TOML document (a run's record);
  // loading it again gives the same values.
  void write_toml(std::ostream& os) const;

 private:
  const Value& value_of(const std::string& key, KeyType wanted) const;
  Schema schema_;
  std::string source_ = "<defaults>";
  std::map<std::string, Value> values_;
  std::map<std::string, std::string> origins_;  // key -> "file:line" or "command line"; absent: default
};

}  // namespace mote::config
