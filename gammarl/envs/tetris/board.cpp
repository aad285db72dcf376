#include "gammarl/envs/tetris/board.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace gammarl::tetris {

Board::Board(int width, int height, int hidden_rows)
    : width_(width), height_(height), total_rows_(height + hidden_rows) {
  if (width < 4 || width > kMaxWidth)
    throw std::invalid_argument(fmt::format("board width {} not in [4, {}]", width, kMaxWidth));
  if (height < 4 || hidden_rows < 1 || total_rows_ > kMaxRows)
    throw std::invalid_argument(
        fmt::format("board height {} + hidden rows {} not allowed", height, hidden_rows));
  column_mask_ = (1u << width) - 1u;
  empty_row_ = ~(column_mask_ << kPad);
  clear();
}

void Board::clear() {
  for (int i = 0; i < kFloor; ++i) rows_[i] = ~0u;
  // Rows above the playfield stay empty too (a piece's box may reach past the top).
  for (size_t i = kFloor; i < rows_.size(); ++i) rows_[i] = empty_row_;
}

void Board::set_cell(int col, int row, bool filled) {
  const uint32_t bit = 1u << (col + kPad);
  uint32_t& bits = rows_[row + kFloor];
  bits = filled ? (bits | bit) : (bits & ~bit);
}

int Board::lock(const Shape& shape, int x, int y) {
  for (int i = shape.top; i <= shape.bottom; ++i)
    rows_[y - i + kFloor] |= static_cast<uint32_t>(shape.rows[i]) << (x + kPad);
  // Only the rows the piece touched can have become full.
  const int lowest = y - shape.bottom;
  const int highest = y - shape.top;
  int cleared = 0;
  for (int row = lowest; row <= highest; ++row)
    if (rows_[row + kFloor] == ~0u) ++cleared;
  if (cleared == 0) return 0;
  int write = lowest;
  for (int read = lowest; read < total_rows_; ++read)
    if (rows_[read + kFloor] != ~0u) rows_[(write++) + kFloor] = rows_[read + kFloor];
  for (; write < total_rows_; ++write) rows_[write + kFloor] = empty_row_;
  return cleared;
}

}  // namespace gammarl::tetris
