#pragma once
// A recorded Tetris game: the rules, the seed and every action, so the game can be shared
// and replayed exactly (the piece sequence follows from the seed). Each step also has a
// hash of what it produced (board, next piece, counters, reward, how it ended), so a replay
// checks every step, and a recording changed anywhere (an action, the rules, the cap) is
// an error naming the first step that differs. Stored as TOML (version 2; version 1
// recordings, without hashes, are checked by their totals).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gammarl/core/options.hpp"

namespace gammarl::tetris {

struct Recording {
  Options rules;      // TetrisRules::to_options()
  uint64_t seed = 0;  // reset seed
  std::string agent;  // who played (informational)
  std::vector<int> actions;
  int64_t lines_cleared = 0;
  int64_t pieces_placed = 0;
  std::vector<uint64_t> step_hashes;  // one per action (empty: a version 1 recording)
  bool ended = true;                  // the game was over after the last action
};

class TetrisGame;
class TetrisEnv;

// The hash of a game's state after a step and of what the step gave.
uint64_t step_hash(const TetrisGame& game, double reward, bool terminated, bool truncated);

// Plays the recording again and checks every step (and the totals and the end); `on_step`
// sees the environment after each step (to render it). Throws UsageError naming `name` and
// the first step that differs.
void replay_recording(const Recording& recording, const std::string& name,
                      const std::function<void(const TetrisEnv&)>& on_step = {});

void save_recording(const Recording& recording, const std::string& path);
// Throws UsageError naming the file and the bad or missing field.
Recording load_recording(const std::string& path);

}  // namespace gammarl::tetris
