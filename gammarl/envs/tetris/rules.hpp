#pragma once
// The rule set of one Tetris game. Every field is an environment option (`--set key=value`);
// defaults follow shared/design/environments.md, and docs/tetris.md says which of them the
// paper fixes.
#include <array>
#include <cstdint>
#include <string>

#include "gammarl/core/options.hpp"

namespace gammarl::tetris {

enum class Generator { uniform, bag7 };

struct TetrisRules {
  int width = 10;       // columns
  int height = 20;      // visible rows
  int hidden_rows = 2;  // rows above the visible board, room for rotating at spawn
  Generator generator =
      Generator::uniform;  // uniform: i.i.d. pieces; bag7: shuffled bags of all seven
  std::array<double, 5> line_rewards{0, 1, 3, 5,
                                     8};  // reward for clearing 0, 1, 2, 3, 4 lines at once
  double game_over_reward = -5.0;         // added on the step that ends the game
  double survival_reward = 0.0;           // added for every piece placed without ending the game
  int64_t max_pieces = 10000;             // episode cap (truncation, not termination)

  // Reads the rules from options (key names as the fields); throws UsageError on a bad one.
  static TetrisRules from_options(const Options& options);
  // Every field as an option, so that from_options(to_options()) gives the same rules.
  Options to_options() const;
};

}  // namespace gammarl::tetris
