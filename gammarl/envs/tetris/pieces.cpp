#include "gammarl/envs/tetris/pieces.hpp"

#include <string_view>

namespace gammarl::tetris {
namespace {

// SRS rotation states, drawn top row first ('#' occupied). Source: the Tetris Guideline's
// SRS tables; the spawn state (0) has the flat side down for J, L, T.
constexpr std::string_view kDrawings[kNumPieces][kNumRotations] = {
    // I
    {"...."
     "####"
     "...."
     "....",
     "..#."
     "..#."
     "..#."
     "..#.",
     "...."
     "...."
     "####"
     "....",
     ".#.."
     ".#.."
     ".#.."
     ".#.."},
    // O
    {"####", "####", "####", "####"},
    // T
    {".#.###...", ".#..##.#.", "...###.#.", ".#.##..#."},
    // S
    {".####....", ".#..##..#", "....####.", "#..##..#."},
    // Z
    {"##..##...", "..#.##.#.", "...##..##", ".#.##.#.."},
    // J
    {"#..###...", ".##.#..#.", "...###..#", ".#..#.##."},
    // L
    {"..####...", ".#..#..##", "...####..", "##..#..#."},
};

Shape parse(std::string_view drawing) {
  Shape shape;
  shape.box = drawing.size() == 16 ? 4 : drawing.size() == 9 ? 3 : 2;
  shape.top = shape.left = shape.box;
  shape.bottom = shape.right = -1;
  for (int row = 0; row < shape.box; ++row)
    for (int col = 0; col < shape.box; ++col)
      if (drawing[static_cast<size_t>(row * shape.box + col)] == '#') {
        shape.rows[static_cast<size_t>(row)] |= static_cast<uint16_t>(1u << col);
        shape.top = std::min(shape.top, row);
        shape.bottom = std::max(shape.bottom, row);
        shape.left = std::min(shape.left, col);
        shape.right = std::max(shape.right, col);
      }
  return shape;
}

struct ShapeTable {
  Shape shapes[kNumPieces][kNumRotations];
  ShapeTable() {
    for (int p = 0; p < kNumPieces; ++p)
      for (int r = 0; r < kNumRotations; ++r) shapes[p][r] = parse(kDrawings[p][r]);
  }
};

const ShapeTable kTable;

}  // namespace

const Shape& shape(Piece piece, int rotation) {
  return kTable.shapes[static_cast<int>(piece)][rotation & 3];
}

char piece_letter(Piece piece) { return "IOTSZJL"[static_cast<int>(piece)]; }

}  // namespace gammarl::tetris
