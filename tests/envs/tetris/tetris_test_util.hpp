#pragma once
// Helpers for hand-built Tetris positions.
#include <string>
#include <vector>

#include "gammarl/envs/tetris/board.hpp"

namespace gammarl::tetris::testing {

// Fills the board from a drawing: the last string is row 0, '#' a filled cell.
inline void draw(Board& board, const std::vector<std::string>& rows) {
  board.clear();
  for (size_t i = 0; i < rows.size(); ++i) {
    const int row = static_cast<int>(rows.size() - 1 - i);
    for (int col = 0; col < static_cast<int>(rows[i].size()); ++col)
      board.set_cell(col, row, rows[i][col] == '#');
  }
}

// The visible board as a drawing (top row first), for readable expectations.
inline std::vector<std::string> picture(const Board& board, int rows) {
  std::vector<std::string> out;
  for (int row = rows - 1; row >= 0; --row) {
    std::string line;
    for (int col = 0; col < board.width(); ++col) line += board.cell(col, row) ? '#' : '.';
    out.push_back(line);
  }
  return out;
}

// The cells (col, row) of a piece placed at `at`.
inline std::vector<std::pair<int, int>> cells(Piece piece, const Placement& at) {
  std::vector<std::pair<int, int>> result;
  const Shape& s = shape(piece, at.rotation);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if ((s.rows[i] >> j) & 1u) result.emplace_back(at.x + j, at.y - i);
  return result;
}

}  // namespace gammarl::tetris::testing
