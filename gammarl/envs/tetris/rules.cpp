#include "gammarl/envs/tetris/rules.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gammarl/envs/tetris/board.hpp"

namespace gammarl::tetris {

TetrisRules TetrisRules::from_options(const Options& options) {
  OptionReader reader(options, "tetris");
  TetrisRules rules;
  rules.width = static_cast<int>(
      reader.get_int("width", rules.width, kMinWidth, kMaxWidth,
                     "board columns (up to 10: the seed's 36 actions; wider: 4 x width)"));
  rules.hidden_rows = static_cast<int>(reader.get_int("hidden_rows", rules.hidden_rows, 1, 8,
                                                        "rows above the visible board where pieces spawn"));
  rules.height =
      static_cast<int>(reader.get_int("height", rules.height, 4, kMaxRows - rules.hidden_rows,
                                            "visible board rows"));
  rules.generator = reader.get_choice("generator", "uniform", {"uniform", "bag7"},
                                      "piece sequence: uniform draws or shuffled bags of the 7") == "bag7"
                        ? Generator::bag7
                        : Generator::uniform;
  const auto rewards =
      reader.get_doubles("line_rewards", {rules.line_rewards.begin(), rules.line_rewards.end()},
                         "reward for clearing 0, 1, 2, 3 and 4 lines with one piece");
  std::copy(rewards.begin(), rewards.end(), rules.line_rewards.begin());
  rules.game_over_reward = reader.get_double("game_over_reward", rules.game_over_reward, -1e9, 1e9,
                                             "reward when a piece cannot be placed (the game ends)");
  rules.survival_reward = reader.get_double("survival_reward", rules.survival_reward, -1e9, 1e9,
                                            "reward for every piece placed");
  rules.max_pieces = reader.get_int("max_pieces", rules.max_pieces, 1, int64_t{1} << 40,
                                    "pieces per episode before it is truncated");
  reader.finish();
  return rules;
}

Options TetrisRules::to_options() const {
  return {
      {"width", std::to_string(width)},
      {"height", std::to_string(height)},
      {"hidden_rows", std::to_string(hidden_rows)},
      {"generator", generator == Generator::bag7 ? "bag7" : "uniform"},
      {"line_rewards", fmt::format("{}", fmt::join(line_rewards, ","))},
      {"game_over_reward", fmt::format("{}", game_over_reward)},
      {"survival_reward", fmt::format("{}", survival_reward)},
      {"max_pieces", std::to_string(max_pieces)},
  };
}

}  // namespace gammarl::tetris
