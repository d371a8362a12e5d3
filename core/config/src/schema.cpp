// Schema: declaration of typed scene keys, their defaults and constraints,
// nearest-key suggestions for typos, and the per-section help listing.
#include "mote/config/schema.hpp"

#include <algorithm>
#include <cctype>
#include <utility>

#include "format.hpp"

namespace mote::config {

namespace detail {
namespace {

std::string section_of(const std::string& key) {
  auto dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string last_of(const std::string& key) {
  auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

void check_key_syntax(const std::string& key) {
  bool ok = !key.empty() && key.front() != '.' && key.back() != '.' &&
            key.find("..") == std::string::npos &&
            std::all_of(key.begin(), key.end(), [](unsigned char c) {
              return std::isalnum(c) || c == '_' || c == '-' || c == '.';
            });
  if (!ok)
    throw ConfigError("schema: invalid key '" + key +
                      "' (use dot-separated names of letters, digits, '_' and '-')");
}

std::string bound_text(const char* op, const std::string& v) { return std::string(op) + " " + v; }

}  // namespace
}  // namespace detail

std::string_view type_name(KeyType type) {
  switch (type) {
    case KeyType::Bool: return "boolean";
    case KeyType::Int: return "integer";
    case KeyType::Real: return "real number";
    case KeyType::String: return "string";
    case KeyType::RealList: return "list of real numbers";
  }
  return "unknown";
}

std::string KeySpec::constraint_text() const {
  std::vector<std::string> parts;
  switch (type) {
    case KeyType::Int:
      if (int_min) parts.push_back(detail::bound_text(">=", std::to_string(*int_min)));
      if (int_max) parts.push_back(detail::bound_text("<=", std::to_string(*int_max)));
      break;
    case KeyType::Real:
      if (lo.set)
        parts.push_back(detail::bound_text(lo.inclusive ? ">=" : ">", detail::format_real(lo.value)));
      if (hi.set)
        parts.push_back(detail::bound_text(hi.inclusive ? "<=" : "<", detail::format_real(hi.value)));
      break;
    case KeyType::String:
      if (!choices.empty()) {
        std::string s = "one of ";
        for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
        parts.push_back(s);
      }
      break;
    case KeyType::RealList:
      if (min_len == max_len) {
        parts.push_back(std::to_string(min_len) + (min_len == 1 ? " element" : " elements"));
      } else if (min_len > 0 && max_len != SIZE_MAX) {
        parts.push_back(std::to_string(min_len) + " to " + std::to_string(max_len) + " elements");
      } else if (min_len > 0) {
        parts.push_back("at least " + std::to_string(min_len) +
                        (min_len == 1 ? " element" : " elements"));
      } else if (max_len != SIZE_MAX) {
        parts.push_back("at most " + std::to_string(max_len) +
                        (max_len == 1 ? " element" : " elements"));
      }
      break;
    case KeyType::Bool: break;
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? " and " : "") + parts[i];
  return out;
}

Schema& Schema::add(KeySpec spec) {
  detail::check_key_syntax(spec.key);
  if (index_.count(spec.key)) throw ConfigError("schema: duplicate key '" + spec.key + "'");
  // In TOML a name is either a value or a table, never both.
  for (const KeySpec& other : specs_) {
    const std::string& a = spec.key;
    const std::string& b = other.key;
    if ((b.size() > a.size() && b.compare(0, a.size() + 1, a + ".") == 0) ||
        (a.size() > b.size() && a.compare(0, b.size() + 1, b + ".") == 0))
      throw ConfigError("schema: key '" + a + "' clashes with key '" + b +
                        "' (a name cannot be both a key and a section)");
  }
  index_.emplace(spec.key, specs_.size());
  specs_.push_back(std::move(spec));
  return *this;
}

Schema& Schema::add_bool(std::string key, bool def, std::string help) {
  KeySpec s;
  s.key = std::move(key);
  s.type = KeyType::Bool;
  s.default_text = def ? "true" : "false";
  s.help = std::move(help);
  s.default_value = def;
  return add(std::move(s));
}

Schema& Schema::add_int(std::string key, long long def, std::string unit, std::string help,
                        std::optional<long long> min, std::optional<long long> max) {
  KeySpec s;
  s.key = std::move(key);
  s.type = KeyType::Int;
  s.default_text = std::to_string(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.default_value = def;
  s.int_min = min;
  s.int_max = max;
  if ((min && def < *min) || (max && def > *max))
    throw ConfigError("schema: default " + s.default_text + " of key '" + s.key +
                      "' breaks its own range " + s.constraint_text());
  return add(std::move(s));
}

Schema& Schema::add_real(std::string key, double def, std::string unit, std::string help,
                         Bound lo, Bound hi) {
  KeySpec s;
  s.key = std::move(key);
  s.type = KeyType::Real;
  s.default_text = detail::format_real_toml(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.default_value = def;
  s.lo = lo;
  s.hi = hi;
  bool bad = (lo.set && (lo.inclusive ? !(def >= lo.value) : !(def > lo.value))) ||
             (hi.set && (hi.inclusive ? !(def <= hi.value) : !(def < hi.value)));
  if (bad)
    throw ConfigError("schema: default " + s.default_text + " of key '" + s.key +
                      "' breaks its own range " + s.constraint_text());
  return add(std::move(s));
}

Schema& Schema::add_string(std::string key, std::string def, std::string help,
                           std::vector<std::string> choices) {
  KeySpec s;
  s.key = std::move(key);
  s.type = KeyType::String;
  s.default_text = detail::quote_toml(def);
  s.help = std::move(help);
  s.choices = std::move(choices);
  if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), def) == s.choices.end())
    throw ConfigError("schema: default \"" + def + "\" of key '" + s.key + "' is not " +
                      s.constraint_text());
  s.default_value = std::move(def);
  return add(std::move(s));
}

Schema& Schema::add_real_list(std::string key, std::vector<double> def, std::string unit,
                              std::string help, std::size_t min_len, std::size_t max_len) {
  KeySpec s;
  s.key = std::move(key);
  s.type = KeyType::RealList;
  s.default_text = detail::format_real_list(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.min_len = min_len;
  s.max_len = max_len;
  if (min_len > max_len || def.size() < min_len || def.size() > max_len)
    throw ConfigError("schema: default " + s.default_text + " of key '" + s.key +
                      "' does not have " + s.constraint_text());
  s.default_value = std::move(def);
  return add(std::move(s));
}

const KeySpec* Schema::find(const std::string& key) const {
  auto it = index_.find(key);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

bool Schema::has_section(const std::string& section) const {
  const std::string prefix = section + ".";
  return std::any_of(specs_.begin(), specs_.end(), [&](const KeySpec& s) {
    return s.key.compare(0, prefix.size(), prefix) == 0;
  });
}

std::string Schema::nearest(const std::string& key) const {
  const std::string k = detail::lower(key);
  const std::string k_last = detail::last_of(k);
  const KeySpec* best = nullptr;
  std::pair<double, std::size_t> best_score{1e300, 0};
  for (const KeySpec& s : specs_) {
    const std::string c = detail::lower(s.key);
    const std::size_t full = detail::levenshtein(k, c);
    double score = static_cast<double>(full);
    // "gamma" or "eos.gamma" for "hydro.gamma": right name, wrong or missing section.
    if (!k_last.empty() && detail::last_of(c) == k_last) score = std::min(score, 1.5);
    std::pair<double, std::size_t> sc{score, full};
    if (sc < best_score) {
      best_score = sc;
      best = &s;
    }
  }
  const double limit = std::max(2.0, static_cast<double>(key.size()) / 3.0);
  return best && best_score.first <= limit ? best->key : std::string();
}

void Schema::print_help(std::ostream& os) const {
  std::vector<std::string> sections;
  for (const KeySpec& s : specs_) {
    std::string sec = detail::section_of(s.key);
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) sections.push_back(sec);
  }
  // Top-level keys first, as in a TOML file.
  std::stable_partition(sections.begin(), sections.end(),
                        [](const std::string& s) { return s.empty(); });
  for (std::size_t i = 0; i < sections.size(); ++i) {
    if (i) os << '\n';
    os << (sections[i].empty() ? std::string("(top level)") : "[" + sections[i] + "]") << '\n';
    for (const KeySpec& s : specs_) {
      if (detail::section_of(s.key) != sections[i]) continue;
      os << "  " << s.key << " : " << type_name(s.type) << " = " << s.default_text;
      if (!s.unit.empty()) os << " [" << s.unit << "]";
      std::string c = s.constraint_text();
      if (!c.empty()) os << " (" << c << ")";
      os << '\n';
      if (!s.help.empty()) os << "      " << s.help << '\n';
    }
  }
}

}  // namespace mote::config
