// Command-line parser shared by every Mote app: flags (--out, --backend, --threads,
// --restart, --help), an optional scene file and key=value scene overrides.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "mote/config/schema.hpp"

namespace mote::config {

struct CommandLine {
  std::string scene_path;              // empty: defaults only
  std::vector<std::string> overrides;  // "key=value", in command-line order
  std::string out_dir = "out";
  std::string backend = "openmp";      // serial | threads | openmp | cuda
  int threads = 0;                     // 0 = all cores
  std::string restart_from;            // empty: fresh start
  bool help = false;
};

// Backend names accepted by --backend.
const std::vector<std::string>& backend_names();

// argv[0] is the program name and is skipped. Options take "--opt VALUE" or
// "--opt=VALUE". Throws ConfigError on an unknown flag, a missing or bad flag value,
// a second scene file, or a token that is neither a scene file nor key=value.
CommandLine parse_command_line(int argc, const char* const* argv);

// The value of a numeric option of a driver (mote-study, mote-bench, ...), all of its text a
// number ("2x" and "" are refused). Throw ConfigError "OPTION 'TEXT': expected ...".
long long option_whole_number(const std::string& option, const std::string& text, long long min = 1,
                              long long max = 1 << 30);
double option_positive_real(const std::string& option, const std::string& text);

// Usage line, the flags, then schema.print_help().
void print_usage(std::ostream& os, const std::string& app_name, const Schema& schema);

}  // namespace mote::config
