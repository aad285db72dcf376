#pragma once
// Text rendering of a Tetris game for the terminal: the stack, the piece just placed
// (highlighted) and the next controllable piece at its spawn position.
#include <string>

#include "gammarl/envs/tetris/game.hpp"

namespace gammarl::tetris {

struct RenderStyle {
  bool color = true;             // ANSI colours (off when not writing to a terminal)
  bool show_last_placed = true;  // highlight the cells of the piece just locked
};

std::string render_game(const TetrisGame& game, const RenderStyle& style = {});

}  // namespace gammarl::tetris
