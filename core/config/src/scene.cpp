// Scene loading: parse the TOML scene file with toml++, apply command-line
// key=value overrides, check every value against the Schema (type, bounds,
// choices, list length), and write the effective scene back as TOML.
#include "mote/config/scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <toml++/toml.h>
#include <utility>

#include "format.hpp"

namespace mote::config {

namespace detail {
namespace {

struct Problem {
  std::size_t line = 0, col = 0;
  std::string message;
};

std::string expects(const KeySpec& s) {
  return "key '" + s.key + "' expects " + (s.type == KeyType::Int ? "an " : "a ") +
         std::string(type_name(s.type));
}

// What a TOML node holds, for "got ..." in messages.
std::string describe(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "string " + quote_toml(n.as_string()->get());
    case toml::node_type::integer: return "integer " + std::to_string(n.as_integer()->get());
    case toml::node_type::floating_point:
      return "real number " + format_real(n.as_floating_point()->get());
    case toml::node_type::boolean: return n.as_boolean()->get() ? "boolean true" : "boolean false";
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

bool is_quoted(std::string_view t) {
  return t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front();
}

std::string_view unquote(std::string_view t) { return is_quoted(t) ? t.substr(1, t.size() - 2) : t; }

// What a command-line value looks like, for "got ..." in messages.
std::string describe_text(std::string_view t) {
  if (t.empty()) return "an empty value";
  if (is_quoted(t)) return "string " + quote_toml(unquote(t));
  if (t == "true" || t == "false") return "boolean " + std::string(t);
  if (parse_int(t)) return "integer " + std::string(t);
  if (parse_real(t)) return "real number " + std::string(t);
  if (t.front() == '[' || t.find(',') != std::string_view::npos) return "list " + std::string(t);
  return "string " + quote_toml(t);
}

// Typed value from a TOML node, or an error message (without the source prefix).
std::optional<Value> from_node(const toml::node& n, const KeySpec& s, std::string& err) {
  auto real_of = [](const toml::node& x) -> std::optional<double> {
    if (auto i = x.as_integer()) return static_cast<double>(i->get());
    if (auto f = x.as_floating_point()) {
      if (std::isnan(f->get())) return std::nullopt;
      return f->get();
    }
    return std::nullopt;
  };
  switch (s.type) {
    case KeyType::Bool:
      if (auto b = n.as_boolean()) return Value(b->get());
      break;
    case KeyType::Int:
      if (auto i = n.as_integer()) return Value(static_cast<long long>(i->get()));
      break;
    case KeyType::Real:
      if (auto r = real_of(n)) return Value(*r);
      break;
    case KeyType::String:
      if (auto str = n.as_string()) return Value(str->get());
      break;
    case KeyType::RealList:
      if (auto arr = n.as_array()) {
        std::vector<double> v;
        for (std::size_t i = 0; i < arr->size(); ++i) {
          auto r = real_of((*arr)[i]);
          if (!r) {
            err = expects(s) + ", got " + describe((*arr)[i]) + " as element " + std::to_string(i + 1);
            return std::nullopt;
          }
          v.push_back(*r);
        }
        return Value(std::move(v));
      }
      break;
  }
  err = expects(s) + ", got " + describe(n);
  return std::nullopt;
}

// Typed value from command-line text, or an error message.
std::optional<Value> from_text(std::string_view text, const KeySpec& s, std::string& err) {
  text = trim(text);
  switch (s.type) {
    case KeyType::String: return Value(std::string(unquote(text)));
    case KeyType::Bool: {
      const std::string t = lower(unquote(text));
      if (t == "true" || t == "yes" || t == "on" || t == "1") return Value(true);
      if (t == "false" || t == "no" || t == "off" || t == "0") return Value(false);
      break;
    }
    case KeyType::Int:
      if (auto i = parse_int(text)) return Value(*i);
      break;
    case KeyType::Real:
      if (auto r = parse_real(text); r && !std::isnan(*r)) return Value(*r);
      break;
    case KeyType::RealList: {
      std::string_view inner = text;
      if (!inner.empty() && inner.front() == '[') {
        if (inner.back() != ']') break;
        inner = trim(inner.substr(1, inner.size() - 2));
      }
      std::vector<double> v;
      if (inner.empty()) return Value(std::move(v));
      std::size_t start = 0, index = 0;
      while (true) {
        const std::size_t comma = inner.find(',', start);
        std::string_view item = trim(inner.substr(start, comma == std::string_view::npos
                                                             ? std::string_view::npos
                                                             : comma - start));
        ++index;
        auto r = parse_real(item);
        // A trailing comma ("1,2,") is allowed, as in TOML.
        if (item.empty() && comma == std::string_view::npos && index > 1) break;
        if (!r || std::isnan(*r)) {
          err = expects(s) + ", got " + describe_text(item) + " as element " + std::to_string(index);
          return std::nullopt;
        }
        v.push_back(*r);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      return Value(std::move(v));
    }
  }
  err = expects(s) + ", got " + describe_text(text);
  return std::nullopt;
}

// Bounds, choices and list length; empty if the value is acceptable.
std::string check(const KeySpec& s, const Value& v) {
  const std::string must = "key '" + s.key + "' must ";
  switch (s.type) {
    case KeyType::Int: {
      long long x = std::get<long long>(v);
      if ((s.int_min && x < *s.int_min) || (s.int_max && x > *s.int_max))
        return must + "be " + s.constraint_text() + ", got " + std::to_string(x);
      break;
    }
    case KeyType::Real: {
      double x = std::get<double>(v);
      bool bad = (s.lo.set && (s.lo.inclusive ? !(x >= s.lo.value) : !(x > s.lo.value))) ||
                 (s.hi.set && (s.hi.inclusive ? !(x <= s.hi.value) : !(x < s.hi.value)));
      if (bad) return must + "be " + s.constraint_text() + ", got " + format_real(x);
      break;
    }
    case KeyType::String: {
      const std::string& x = std::get<std::string>(v);
      if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), x) == s.choices.end())
        return must + "be " + s.constraint_text() + "; got " + quote_toml(x);
      break;
    }
    case KeyType::RealList: {
      std::size_t n = std::get<std::vector<double>>(v).size();
      if (n < s.min_len || n > s.max_len)
        return must + "have " + s.constraint_text() + ", got " + std::to_string(n);
      break;
    }
    case KeyType::Bool: break;
  }
  return {};
}

std::string unknown_key(const Schema& schema, const std::string& key) {
  std::string msg = "unknown key '" + key + "'";
  std::string near = schema.nearest(key);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  return msg;
}

std::string value_text(const Value& v) {
  switch (v.index()) {
    case 0: return std::get<bool>(v) ? "true" : "false";
    case 1: return std::to_string(std::get<long long>(v));
    case 2: return format_real_toml(std::get<double>(v));
    case 3: return quote_toml(std::get<std::string>(v));
    default: return format_real_list(std::get<std::vector<double>>(v));
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError("cannot open scene file '" + path + "': " + std::strerror(EISDIR));
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw ConfigError("cannot open scene file '" + path + "': " + std::strerror(errno));
  std::string text;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f);
  const int err = errno;
  std::fclose(f);
  if (failed) throw ConfigError("cannot read scene file '" + path + "': " + std::strerror(err));
  return text;
}

class Loader {
 public:
  Loader(const Schema& schema, std::map<std::string, Value>& values, std::map<std::string, std::string>& origins)
      : schema_(schema), values_(values), origins_(origins) {}

  std::vector<Problem> problems;

  void walk(const toml::table& table, const std::string& prefix, const std::string& where) {
    for (auto&& [k, node] : table) {
      const std::string name = (prefix.empty() ? "" : prefix + ".") + toml_key(k.str());
      const auto& src = node.source().begin;
      auto report = [&](const std::string& msg) {
        problems.push_back({src.line, src.column, where + ": " + msg});
      };
      if (const KeySpec* s = schema_.find(name)) {
        std::string err;
        auto v = from_node(node, *s, err);
        if (v && (err = check(*s, *v)).empty()) {
          values_[name] = std::move(*v);
          origins_[name] = where + ":" + std::to_string(src.line);
        } else {
          report(err);
        }
      } else if (const toml::table* sub = node.as_table()) {
        if (sub->empty() && !schema_.has_section(name))
          report("unknown table [" + name + "]");
        else
          walk(*sub, name, where);  // unknown keys inside are reported one by one
      } else if (schema_.has_section(name)) {
        report("'" + name + "' is a section, write its keys under [" + name + "]; got " +
               describe(node));
      } else {
        report(unknown_key(schema_, name));
      }
    }
  }

  // Every problem found, one per line, as one ConfigError.
  void throw_if_problems() const {
    if (problems.empty()) return;
    std::string msg;
    for (const auto& p : problems) msg += (msg.empty() ? "" : "\n") + p.message;
    throw ConfigError(msg);
  }

  void apply_override(const std::string& text, const std::string& where = "command line") {
    auto report = [&](const std::string& msg) { problems.push_back({0, 0, where + ": " + msg}); };
    const auto eq = text.find('=');
    const std::string key(eq == std::string::npos ? std::string_view() : trim(std::string_view(text).substr(0, eq)));
    if (key.empty()) return report("expected key=value, got '" + text + "'");
    const KeySpec* s = schema_.find(key);
    if (!s) return report(unknown_key(schema_, key));
    std::string err;
    auto v = from_text(std::string_view(text).substr(eq + 1), *s, err);
    if (v && (err = check(*s, *v)).empty()) {
      values_[key] = std::move(*v);
      origins_[key] = where;
    } else {
      report(err);
    }
  }

 private:
  const Schema& schema_;
  std::map<std::string, Value>& values_;
  std::map<std::string, std::string>& origins_;
};

}  // namespace
}  // namespace detail

Scene Scene::load(const Schema& schema, const std::string& path,
                  const std::vector<std::string>& overrides) {
  Scene scene;
  scene.schema_ = schema;
  for (const KeySpec& s : schema.keys()) scene.values_[s.key] = s.default_value;
  detail::Loader loader(schema, scene.values_, scene.origins_);

  if (!path.empty()) {
    scene.source_ = path;
    const std::string text = detail::read_file(path);
    toml::table doc;
    try {
      doc = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
      const auto& b = e.source().begin;
      throw ConfigError(path + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                        ": TOML parse error: " + std::string(e.description()));
    }
    loader.walk(doc, "", path);
    std::stable_sort(loader.problems.begin(), loader.problems.end(),
                     [](const detail::Problem& a, const detail::Problem& b) {
                       return std::pair(a.line, a.col) < std::pair(b.line, b.col);
                     });
  }
  for (const std::string& o : overrides) loader.apply_override(o);
  loader.throw_if_problems();
  return scene;
}

Scene Scene::with(const std::vector<std::string>& overrides, const std::string& origin) const {
  Scene scene = *this;
  detail::Loader loader(scene.schema_, scene.values_, scene.origins_);
  for (const std::string& o : overrides) loader.apply_override(o, origin);
  loader.throw_if_problems();
  return scene;
}

const Value& Scene::value_of(const std::string& key, KeyType wanted) const {
  const KeySpec* s = schema_.find(key);
  if (!s) {
    std::string msg = "scene: no key '" + key + "' in the schema";
    std::string near = schema_.nearest(key);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw ConfigError(msg);
  }
  if (s->type != wanted)
    throw ConfigError("scene: key '" + key + "' is a " + std::string(type_name(s->type)) +
                      ", not a " + std::string(type_name(wanted)) + " (wrong getter)");
  return values_.at(key);
}

bool Scene::get_bool(const std::string& key) const {
  return std::get<bool>(value_of(key, KeyType::Bool));
}
long long Scene::get_int(const std::string& key) const {
  return std::get<long long>(value_of(key, KeyType::Int));
}
double Scene::get_real(const std::string& key) const {
  return std::get<double>(value_of(key, KeyType::Real));
}
std::string Scene::get_string(const std::string& key) const {
  return std::get<std::string>(value_of(key, KeyType::String));
}
std::vector<double> Scene::get_real_list(const std::string& key) const {
  return std::get<std::vector<double>>(value_of(key, KeyType::RealList));
}

bool Scene::is_set(const std::string& key) const {
  if (!schema_.find(key)) throw ConfigError("scene: no key '" + key + "' in the schema");
  return origins_.count(key) > 0;
}

std::string Scene::source() const { return source_; }

std::string Scene::where(const std::string& key) const {
  if (!schema_.find(key)) throw ConfigError("scene: no key '" + key + "' in the schema");
  if (auto it = origins_.find(key); it != origins_.end()) return it->second;
  return source_ == "<defaults>" ? "default, not set on the command line"
                                 : "default, not set in " + source_ + " or on the command line";
}

void Scene::write_toml(std::ostream& os) const {
  auto section_of = [](const std::string& key) {
    auto dot = key.rfind('.');
    return dot == std::string::npos ? std::string() : key.substr(0, dot);
  };
  std::vector<std::string> sections{""};  // top-level keys must precede every table
  for (const KeySpec& s : schema_.keys()) {
    std::string sec = section_of(s.key);
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) sections.push_back(sec);
  }
  os << "# Mote scene: effective value of every key (source: " << source_ << ")\n";
  for (const std::string& sec : sections) {
    bool header = false;
    for (const KeySpec& s : schema_.keys()) {
      if (section_of(s.key) != sec) continue;
      if (!header && !sec.empty()) os << "\n[" << sec << "]\n";
      header = true;
      os << s.key.substr(sec.empty() ? 0 : sec.size() + 1) << " = "
         << detail::value_text(values_.at(s.key));
      std::string note = (s.unit.empty() ? "" : "[" + s.unit + "] ") + s.help;
      std::replace_if(note.begin(), note.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
      if (!note.empty()) os << "  # " << note;
      os << '\n';
    }
  }
}

}  // namespace mote::config
