// Command-line parsing shared by the Mote apps: run flags, an optional scene file
// and key=value scene overrides (checked later by Scene::load), plus the usage text.
#include "mote/config/cli.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string_view>

#include "format.hpp"

namespace mote::config {

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names{"serial", "threads", "openmp", "cuda"};
  return names;
}

namespace detail {
namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool is_scene_file(const std::string& token) {
  std::error_code ec;
  return ends_with(token, ".toml") || std::filesystem::exists(token, ec);  // load() reports a directory
}

}  // namespace
}  // namespace detail

CommandLine parse_command_line(int argc, const char* const* argv) {
  CommandLine cl;
  const std::vector<std::string> valued{"--out", "--backend", "--threads", "--restart"};
  bool options_done = false;  // after "--" every token is a scene file or key=value
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i] ? argv[i] : "";
    if (!options_done && token == "--") {
      options_done = true;
      continue;
    }
    if (!options_done && token.size() > 1 && token[0] == '-') {
      if (token == "-h" || token == "--help") {
        cl.help = true;
        continue;
      }
      const auto eq = token.find('=');
      const std::string name = token.substr(0, eq);
      if (std::find(valued.begin(), valued.end(), name) == valued.end())
        throw ConfigError("command line: unknown option '" + name +
                          "' (options: --help, --out DIR, --backend NAME, --threads N, "
                          "--restart FILE)");
      std::string value;
      if (eq != std::string::npos) {
        value = token.substr(eq + 1);
      } else if (i + 1 < argc && argv[i + 1]) {
        value = argv[++i];
      } else {
        throw ConfigError("command line: option " + name + " needs a value");
      }
      if (value.empty()) throw ConfigError("command line: option " + name + " needs a value");
      if (name == "--out") {
        cl.out_dir = value;
      } else if (name == "--restart") {
        cl.restart_from = value;
      } else if (name == "--backend") {
        const auto& names = backend_names();
        if (std::find(names.begin(), names.end(), value) == names.end()) {
          std::string list;
          for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
          throw ConfigError("command line: unknown backend '" + value + "' for --backend (choices: " +
                            list + ")");
        }
        cl.backend = value;
      } else {  // --threads
        auto n = detail::parse_int(value);
        if (!n || *n < 1 || *n > 1 << 20)
          throw ConfigError("command line: option --threads expects an integer >= 1, got '" +
                            value + "'");
        cl.threads = static_cast<int>(*n);
      }
      continue;
    }
    std::error_code ec;
    if (token.find('=') != std::string::npos && !std::filesystem::is_regular_file(token, ec)) {
      cl.overrides.push_back(token);  // checked against the schema by Scene::load
    } else if (detail::is_scene_file(token)) {
      if (!cl.scene_path.empty())
        throw ConfigError("command line: more than one scene file given: '" + cl.scene_path +
                          "' and '" + token + "'");
      cl.scene_path = token;
    } else {
      throw ConfigError("command line: expected key=value, got '" + token +
                        "' (a scene file must end in .toml or exist)");
    }
  }
  return cl;
}

long long option_whole_number(const std::string& option, const std::string& text, long long min, long long max) {
  const auto n = detail::parse_int(text);
  if (!n || *n < min || *n > max)
    throw ConfigError(option + " '" + text + "': expected a whole number >= " + std::to_string(min) +
                      (n && *n > max ? " and <= " + std::to_string(max) : std::string()));
  return *n;
}

double option_positive_real(const std::string& option, const std::string& text) {
  const auto x = detail::parse_real(text);
  if (!x || !(*x > 0) || !std::isfinite(*x)) throw ConfigError(option + " '" + text + "': expected a positive number");
  return *x;
}

void print_usage(std::ostream& os, const std::string& app_name, const Schema& schema) {
  os << "usage: " << app_name << " [options] [scene.toml] [key=value ...]\n"
     << "\n"
     << "options:\n"
     << "  -h, --help        show this help and exit\n"
     << "  --out DIR         output directory (default: out)\n"
     << "  --backend NAME    serial, threads, openmp or cuda (default: openmp)\n"
     << "  --threads N       number of threads, N >= 1 (default: all cores)\n"
     << "  --restart FILE    continue from a snapshot file\n"
     << "\n"
     << "scene keys (set in the scene file or as key=value; key=value wins):\n";
  schema.print_help(os);
}

}  // namespace mote::config
