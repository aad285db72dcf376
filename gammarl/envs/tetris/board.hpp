#pragma once
// The Tetris playfield as one bit mask per row: fast to test, drop, lock and clear.
//
// Rows are counted from the bottom (row 0); rows [0, height) are visible and
// [height, height + hidden_rows) are the hidden spawn rows above them. Column c of a row
// is bit (c + kPad); the bits outside the playfield are always set, so the walls and the
// floor (rows below 0, all bits set) collide like locked cells and need no special case.
#include <array>
#include <cstdint>

#include "gammarl/envs/tetris/pieces.hpp"

namespace gammarl::tetris {

inline constexpr int kMinWidth = 4;
inline constexpr int kMaxWidth = 16;
inline constexpr int kMaxRows = 72;  // visible + hidden

class Board {
 public:
  static constexpr int kPad = 4;    // wall bits left of column 0
  static constexpr int kFloor = 4;  // all-set rows below row 0

  Board(int width, int height, int hidden_rows);

  int width() const { return width_; }
  int height() const { return height_; }  // visible rows
  int total_rows() const { return total_rows_; }

  bool cell(int col, int row) const { return (rows_[row + kFloor] >> (col + kPad)) & 1u; }
  void set_cell(int col, int row, bool filled);
  // Row `row`'s cells as bits 0..width-1.
  uint32_t row_bits(int row) const { return (rows_[row + kFloor] >> kPad) & column_mask_; }
  bool row_empty(int row) const { return rows_[row + kFloor] == empty_row_; }
  void clear();

  // Does `shape` with its box's top-left cell at (col x, row y) overlap a cell, wall or floor?
  bool collides(const Shape& shape, int x, int y) const {
    for (int i = shape.top; i <= shape.bottom; ++i)
      if (rows_[y - i + kFloor] & (static_cast<uint32_t>(shape.rows[i]) << (x + kPad))) return true;
    return false;
  }

  // The row a hard drop from (x, y) ends at (y itself if the piece cannot move down).
  int drop_row(const Shape& shape, int x, int y) const {
    while (!collides(shape, x, y - 1)) --y;
    return y;
  }

  // Locks the piece into the board and removes full rows. Returns the rows cleared (0-4).
  int lock(const Shape& shape, int x, int y);

 private:
  int width_, height_, total_rows_;
  uint32_t column_mask_;  // bits 0..width-1
  uint32_t empty_row_;    // a row with only the wall bits set
  std::array<uint32_t, kMaxRows + kFloor + 4> rows_{};
};

}  // namespace gammarl::tetris
