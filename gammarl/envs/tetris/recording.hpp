#pragma once
// A recorded Tetris game: the rules, the seed and every action, so the game can be shared
// and replayed exactly (the piece sequence follows from the seed). The recorded totals let
// a replay check itself. Stored as TOML.
#include <cstdint>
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
};

void save_recording(const Recording& recording, const std::string& path);
// Throws UsageError naming the file and the bad or missing field.
Recording load_recording(const std::string& path);

}  // namespace gammarl::tetris
