#pragma once
// The seven tetrominoes and their four rotation states, as in the Super Rotation System
// (SRS, the Tetris Guideline): each state is a square box (4x4 for I, 2x2 for O, 3x3 for
// the others) and rotation 0 is the spawn state. Rotation r = r clockwise quarter turns.
#include <array>
#include <cstdint>

namespace gammarl::tetris {

enum class Piece : uint8_t { I, O, T, S, Z, J, L };
inline constexpr int kNumPieces = 7;
inline constexpr int kNumRotations = 4;

// One rotation state. rows[i] is box row i counted from the top; bit j is box column j.
struct Shape {
  std::array<uint16_t, 4> rows{};
  int box = 0;     // box side (2, 3 or 4)
  int top = 0;     // first occupied box row
  int bottom = 0;  // last occupied box row
  int left = 0;    // first occupied box column
  int right = 0;   // last occupied box column
};

const Shape& shape(Piece piece, int rotation);
char piece_letter(Piece piece);  // 'I', 'O', ...
inline Piece piece_from_index(int index) { return static_cast<Piece>(index); }

}  // namespace gammarl::tetris
