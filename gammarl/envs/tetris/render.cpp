#include "gammarl/envs/tetris/render.hpp"

#include <fmt/format.h>

#include <cmath>

namespace gammarl::tetris {
namespace {

// ANSI 256-colour backgrounds per piece, Guideline colours: I cyan, O yellow, T purple,
// S green, Z red, J blue, L orange.
constexpr int kPieceColor[kNumPieces] = {51, 226, 129, 46, 196, 21, 208};

bool in_shape(const Shape& s, const Placement& at, int col, int row) {
  const int i = at.y - row, j = col - at.x;
  return i >= 0 && i < 4 && j >= 0 && j < 4 && ((s.rows[i] >> j) & 1u);
}

// The same colours as RGB: I cyan, O yellow, T purple, S green, Z red, J blue, L orange.
constexpr Rgb kPieceRgb[kNumPieces] = {{0, 200, 220}, {230, 210, 0}, {150, 50, 200}, {40, 190, 60},
                                       {220, 40, 40}, {40, 70, 220}, {240, 140, 20}};

Rgb mix(Rgb a, Rgb b, double t) {
  Rgb out;
  for (size_t k = 0; k < 3; ++k) out[k] = static_cast<uint8_t>(std::lround(a[k] + t * (b[k] - a[k])));
  return out;
}

}  // namespace

Image render_image(const TetrisGame& game, int cell) {
  const Board& board = game.board();
  const int pitch = cell + 1, border = 2;
  Image image(board.width() * pitch + 1 + 2 * border, board.height() * pitch + 1 + 2 * border,
              {110, 110, 110});
  const Placement spawn = spawn_placement(board, game.current());
  const Shape& spawn_shape = shape(game.current(), 0);
  const Shape& last_shape = shape(game.last_piece(), game.last_placement().rotation);
  const bool have_last = game.pieces_placed() > 0;
  for (int row = 0; row < board.height(); ++row)
    for (int col = 0; col < board.width(); ++col) {
      Rgb color{20, 20, 25};
      if (in_shape(spawn_shape, spawn, col, row) && !game.game_over()) {
        color = mix(kPieceRgb[static_cast<int>(game.current())], {255, 255, 255}, 0.5);
      } else if (board.cell(col, row)) {
        const bool last = have_last && in_shape(last_shape, game.last_placement(), col, row);
        color = last ? kPieceRgb[static_cast<int>(game.last_piece())] : Rgb{150, 150, 160};
      }
      const int x = border + 1 + col * pitch;
      const int y = border + 1 + (board.height() - 1 - row) * pitch;  // row 0 at the bottom
      image.fill_rect(x, y, x + cell - 1, y + cell - 1, color);
    }
  return image;
}

std::string render_game(const TetrisGame& game, const RenderStyle& style) {
  const Board& board = game.board();
  const Placement spawn = spawn_placement(board, game.current());
  const Shape& spawn_shape = shape(game.current(), 0);
  const Shape& last_shape = shape(game.last_piece(), game.last_placement().rotation);
  const bool have_last = style.show_last_placed && game.pieces_placed() > 0;
  std::string out;
  out += fmt::format("pieces {:>6}   lines {:>6}   next {}\n", game.pieces_placed(),
                     game.lines_cleared(), piece_letter(game.current()));
  auto cell_text = [&](int color, const char* plain) {
    return style.color ? fmt::format("\x1b[48;5;{}m  \x1b[0m", color) : std::string(plain);
  };
  for (int row = board.height() - 1; row >= 0; --row) {
    out += "|";
    for (int col = 0; col < board.width(); ++col) {
      if (in_shape(spawn_shape, spawn, col, row) && !game.game_over()) {
        out += cell_text(kPieceColor[static_cast<int>(game.current())], "@@");
      } else if (board.cell(col, row)) {
        const bool last = have_last && in_shape(last_shape, game.last_placement(), col, row);
        out += last ? cell_text(kPieceColor[static_cast<int>(game.last_piece())], "##")
                    : cell_text(245, "[]");
      } else {
        out += " .";
      }
    }
    out += "|\n";
  }
  out += fmt::format("+{}+\n", std::string(static_cast<size_t>(2 * board.width()), '-'));
  if (game.game_over()) out += "game over\n";
  return out;
}

}  // namespace gammarl::tetris
