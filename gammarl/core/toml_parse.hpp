#pragma once
// TOML parsing with one error form for every file a user writes (run configs, sweep files,
// recordings, run records): a UsageError "<what>: line N: <toml++'s description>".
// Include only from .cpp files: it brings in toml++.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <sstream>
#include <string>
#include <string_view>

#include "gammarl/core/error.hpp"

namespace gammarl {

inline UsageError toml_error(const std::string& what, const toml::parse_error& e) {
  return UsageError(fmt::format("{}: line {}: {}", what, e.source().begin.line, e.description()));
}

// `source` names the text in errors (and is toml++'s source path).
inline toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw toml_error(source, e);
  }
}

// `what` names the file in errors, e.g. "recording 'game.toml'".
inline toml::table parse_toml_file(const std::string& path, const std::string& what) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw toml_error(what, e);
  }
}

// `text` as a TOML basic string, quoted and escaped (quotes, backslashes, control
// characters): every string gammarl writes into a TOML file reads back as it was.
inline std::string toml_string(std::string_view text) {
  std::ostringstream out;
  out << toml::toml_formatter{toml::value<std::string>(std::string(text)), toml::format_flags::none};
  return out.str();
}

}  // namespace gammarl
