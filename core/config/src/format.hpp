// Private helpers of mote_config: number and string formatting for messages and
// TOML output, strict number parsing, and edit distance for key suggestions.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mote::config::detail {

std::string format_real(double v);       // shortest round-trip text: 1, 0.9, 1e+20, inf
std::string format_real_toml(double v);  // as above but always a TOML float: 1.0
std::string format_real_list(const std::vector<double>& v);  // [1.0, 2.5]
std::string quote_toml(std::string_view s);                  // "..." with TOML escapes
std::string toml_key(std::string_view component);            // bare if possible, else quoted

std::optional<long long> parse_int(std::string_view s);  // whole text, optional sign
std::optional<double> parse_real(std::string_view s);    // whole text, also inf/nan
std::string_view trim(std::string_view s);
std::string lower(std::string_view s);

std::size_t levenshtein(std::string_view a, std::string_view b);

}  // namespace mote::config::detail
