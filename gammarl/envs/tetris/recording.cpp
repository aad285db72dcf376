#include "gammarl/envs/tetris/recording.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <fstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/toml_parse.hpp"
#include "gammarl/envs/tetris/game.hpp"

namespace gammarl::tetris {
namespace {
constexpr const char* kFormat = "gammarl-tetris-recording";
constexpr int64_t kVersion = 1;
}  // namespace

void save_recording(const Recording& recording, const std::string& path) {
  toml::table rules;
  for (const auto& [key, value] : recording.rules) rules.insert(key, value);
  toml::array actions;
  for (int action : recording.actions) actions.push_back(action);
  toml::table root{
      {"format", kFormat},
      {"version", kVersion},
      {"seed", static_cast<int64_t>(recording.seed)},
      {"agent", recording.agent},
      {"lines_cleared", recording.lines_cleared},
      {"pieces_placed", recording.pieces_placed},
      {"rules", rules},
      {"actions", actions},
  };
  // Write then rename, so an interrupted save never leaves a half-written file.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw UsageError(fmt::format("cannot write recording '{}'", path));
    out << "# A Tetris game recorded by gammarl: replay with `gammarl play tetris --replay FILE`\n"
        << root << "\n";
    if (!out) throw UsageError(fmt::format("cannot write recording '{}'", path));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw UsageError(fmt::format("cannot write recording '{}'", path));
}

Recording load_recording(const std::string& path) {
  const toml::table root = parse_toml_file(path, fmt::format("recording '{}'", path));
  auto bad = [&](const std::string& field, const std::string& expected) {
    return UsageError(fmt::format("recording '{}': field '{}' {}", path, field, expected));
  };
  auto get_int = [&](const char* field) {
    const auto value = root[field].value<int64_t>();
    if (!value) throw bad(field, "is missing or not an integer");
    return *value;
  };
  if (root["format"].value<std::string>() != kFormat)
    throw bad("format", fmt::format("must be \"{}\"", kFormat));
  if (get_int("version") != kVersion) throw bad("version", fmt::format("must be {}", kVersion));
  Recording recording;
  const int64_t seed = get_int("seed");
  if (seed < 0) throw bad("seed", "must be >= 0");
  recording.seed = static_cast<uint64_t>(seed);
  recording.agent = root["agent"].value_or(std::string("unknown"));
  recording.lines_cleared = get_int("lines_cleared");
  recording.pieces_placed = get_int("pieces_placed");
  const toml::table* rules = root["rules"].as_table();
  if (!rules) throw bad("rules", "is missing or not a table");
  for (const auto& [key, node] : *rules) {
    const auto text = node.value<std::string>();
    if (!text) throw bad(fmt::format("rules.{}", key.str()), "must be a string");
    recording.rules[std::string(key.str())] = *text;
  }
  const toml::array* actions = root["actions"].as_array();
  if (!actions) throw bad("actions", "is missing or not an array");
  for (size_t i = 0; i < actions->size(); ++i) {
    const auto action = (*actions)[i].value<int64_t>();
    if (!action || *action < 0 || *action >= kNumActions)
      throw bad(fmt::format("actions[{}]", i),
                fmt::format("must be an integer in [0, {})", kNumActions));
    recording.actions.push_back(static_cast<int>(*action));
  }
  return recording;
}

}  // namespace gammarl::tetris
