#pragma once
// Text rendering of a Tetris game for the terminal: the stack, the piece just placed
// (highlighted) and the next controllable piece at its spawn position.
#include <string>

#include "gammarl/core/image.hpp"
#include "gammarl/envs/tetris/game.hpp"

namespace gammarl::tetris {

struct RenderStyle {
  bool color = true;             // ANSI colours (off when not writing to a terminal)
  bool show_last_placed = true;  // highlight the cells of the piece just locked
};

std::string render_game(const TetrisGame& game, const RenderStyle& style = {});

// The board as an image: `cell` pixels per cell with a one-pixel gap, pieces in the
// Guideline colours (the piece just placed brighter), the next piece at its spawn position
// lighter, a grey frame.
Image render_image(const TetrisGame& game, int cell = 12);

}  // namespace gammarl::tetris
