#include "gammarl/envs/tetris/pieces.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <set>

namespace gammarl::tetris {
namespace {

std::set<std::pair<int, int>> cells_of(const Shape& s) {
  std::set<std::pair<int, int>> cells;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col)
      if ((s.rows[row] >> col) & 1u) cells.insert({row, col});
  return cells;
}

TEST(Pieces, EveryRotationStateHasFourCellsInsideItsBox) {
  for (int p = 0; p < kNumPieces; ++p)
    for (int r = 0; r < kNumRotations; ++r) {
      const Shape& s = shape(piece_from_index(p), r);
      int count = 0;
      for (uint16_t row : s.rows) count += std::popcount(row);
      EXPECT_EQ(count, 4) << piece_letter(piece_from_index(p)) << r;
      EXPECT_LT(s.bottom, s.box);
      EXPECT_LT(s.right, s.box);
    }
}

// SRS rotation is a pure clockwise quarter turn about the centre of the piece's box:
// box cell (row, col) goes to (col, box - 1 - row). Checks every state against the next.
TEST(Pieces, EachStateIsAClockwiseQuarterTurnOfThePrevious) {
  for (int p = 0; p < kNumPieces; ++p)
    for (int r = 0; r < kNumRotations; ++r) {
      const Shape& from = shape(piece_from_index(p), r);
      std::set<std::pair<int, int>> turned;
      for (auto [row, col] : cells_of(from)) turned.insert({col, from.box - 1 - row});
      EXPECT_EQ(turned, cells_of(shape(piece_from_index(p), r + 1)))
          << piece_letter(piece_from_index(p)) << r;
    }
}

TEST(Pieces, SpawnStatesMatchTheGuideline) {
  // Row masks, bit j = box column j.
  EXPECT_EQ(shape(Piece::I, 0).rows, (std::array<uint16_t, 4>{0b0000, 0b1111, 0b0000, 0b0000}));
  EXPECT_EQ(shape(Piece::I, 1).rows, (std::array<uint16_t, 4>{0b0100, 0b0100, 0b0100, 0b0100}));
  EXPECT_EQ(shape(Piece::O, 0).rows, (std::array<uint16_t, 4>{0b11, 0b11, 0, 0}));
  EXPECT_EQ(shape(Piece::T, 0).rows, (std::array<uint16_t, 4>{0b010, 0b111, 0, 0}));
  EXPECT_EQ(shape(Piece::S, 0).rows, (std::array<uint16_t, 4>{0b110, 0b011, 0, 0}));
  EXPECT_EQ(shape(Piece::Z, 0).rows, (std::array<uint16_t, 4>{0b011, 0b110, 0, 0}));
  EXPECT_EQ(shape(Piece::J, 0).rows, (std::array<uint16_t, 4>{0b001, 0b111, 0, 0}));
  EXPECT_EQ(shape(Piece::L, 0).rows, (std::array<uint16_t, 4>{0b100, 0b111, 0, 0}));
  // T pointing right, down, left.
  EXPECT_EQ(shape(Piece::T, 1).rows, (std::array<uint16_t, 4>{0b010, 0b110, 0b010, 0}));
  EXPECT_EQ(shape(Piece::T, 2).rows, (std::array<uint16_t, 4>{0b000, 0b111, 0b010, 0}));
  EXPECT_EQ(shape(Piece::T, 3).rows, (std::array<uint16_t, 4>{0b010, 0b011, 0b010, 0}));
  EXPECT_EQ(shape(Piece::T, 4).rows, shape(Piece::T, 0).rows);  // four turns are the identity
}

}  // namespace
}  // namespace gammarl::tetris
