#include "gammarl/envs/tetris/recording.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <charconv>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/core/toml_parse.hpp"
#include "gammarl/envs/tetris/game.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"

namespace gammarl::tetris {
namespace {
constexpr const char* kFormat = "gammarl-tetris-recording";
constexpr int64_t kVersion = 2;  // 1: no step hashes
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
      {"ended", recording.ended},
      {"rules", rules},
      {"actions", actions},
  };
  toml::array hashes;
  for (uint64_t h : recording.step_hashes) hashes.push_back(fmt::format("{:016x}", h));
  root.insert("step_hashes", hashes);
  std::ostringstream text;
  text << "# A Tetris game recorded by gammarl: replay with `gammarl play tetris --replay FILE`\n"
       << root << "\n";
  write_file_atomically(path, text.str());  // an interrupted save leaves no half-written file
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
  const int64_t version = get_int("version");
  if (version != 1 && version != kVersion)
    throw bad("version", fmt::format("must be 1 or {}", kVersion));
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
  // The rules come first: how many actions there are depends on the width.
  int width = 0;
  try {
    width = TetrisRules::from_options(recording.rules).width;
  } catch (const UsageError& e) {
    throw UsageError(fmt::format("recording '{}': {}", path, e.what()));
  }
  const toml::array* actions = root["actions"].as_array();
  if (!actions) throw bad("actions", "is missing or not an array");
  for (size_t i = 0; i < actions->size(); ++i) {
    const auto action = (*actions)[i].value<int64_t>();
    if (!action || *action < 0 || *action >= num_actions(width))
      throw bad(fmt::format("actions[{}]", i),
                fmt::format("must be an integer in [0, {}), the actions of a board {} wide",
                            num_actions(width), width));
    recording.actions.push_back(static_cast<int>(*action));
  }
  if (version >= 2) {
    const auto ended = root["ended"].value<bool>();
    if (!ended) throw bad("ended", "is missing or not a boolean");
    recording.ended = *ended;
    const toml::array* hashes = root["step_hashes"].as_array();
    if (!hashes || (!hashes->empty() && hashes->size() != recording.actions.size()))
      throw bad("step_hashes", fmt::format("must be an array of {} hashes, one per action (or empty)",
                                           recording.actions.size()));
    for (size_t i = 0; i < hashes->size(); ++i) {
      const auto text = (*hashes)[i].value<std::string>();
      uint64_t h = 0;
      const char* end = text ? text->data() + text->size() : nullptr;
      if (!text || text->size() != 16 || std::from_chars(text->data(), end, h, 16).ptr != end)
        throw bad(fmt::format("step_hashes[{}]", i), "must be 16 hexadecimal digits");
      recording.step_hashes.push_back(h);
    }
  }
  return recording;
}

uint64_t step_hash(const TetrisGame& game, double reward, bool terminated, bool truncated) {
  std::vector<uint8_t> bytes;
  auto put = [&](const auto& value) {
    const auto* p = reinterpret_cast<const uint8_t*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof value);
  };
  const Board& board = game.board();
  for (int row = 0; row < board.total_rows(); ++row) put(board.row_bits(row));
  put(static_cast<int32_t>(game.current()));
  put(game.lines_cleared());
  put(game.pieces_placed());
  put(reward);
  put(static_cast<uint8_t>(terminated));
  put(static_cast<uint8_t>(truncated));
  return checksum(bytes);
}

void replay_recording(const Recording& recording, const std::string& name,
                      const std::function<void(const TetrisEnv&)>& on_step) {
  TetrisRules rules;
  try {
    rules = TetrisRules::from_options(recording.rules);
  } catch (const UsageError& e) {
    throw UsageError(fmt::format("recording '{}': {}", name, e.what()));
  }
  TetrisEnv env(rules);
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(recording.seed, obs);
  if (on_step) on_step(env);
  const bool hashed = !recording.step_hashes.empty() || recording.actions.empty();
  for (size_t i = 0; i < recording.actions.size(); ++i) {
    if (env.episode_over())
      throw UsageError(fmt::format("recording '{}': the game ended after {} of its {} actions",
                                   name, i, recording.actions.size()));
    const StepResult r = env.step(Action::discrete(recording.actions[i]), obs);
    if (on_step) on_step(env);
    if (hashed && step_hash(env.game(), r.reward, r.terminated, r.truncated) !=
                      recording.step_hashes[i])
      throw UsageError(fmt::format(
          "recording '{}': step {} (action {}) does not give the recorded board, piece or "
          "reward: the recording was changed at or before that step, or its rules were",
          name, i, recording.actions[i]));
  }
  const auto& game = env.game();
  if (game.lines_cleared() != recording.lines_cleared ||
      game.pieces_placed() != recording.pieces_placed)
    throw UsageError(fmt::format(
        "recording '{}': the replay gives {} pieces and {} lines, the recording says {} and {}",
        name, game.pieces_placed(), game.lines_cleared(), recording.pieces_placed,
        recording.lines_cleared));
  if (hashed && env.episode_over() != recording.ended)
    throw UsageError(fmt::format("recording '{}': the game {} after its last action, the "
                                 "recording says it {}",
                                 name, env.episode_over() ? "is over" : "goes on",
                                 recording.ended ? "was over" : "went on"));
}

}  // namespace gammarl::tetris
