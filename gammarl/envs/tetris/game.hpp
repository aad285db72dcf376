#pragma once
// The rules of one game, independent of the Env interface (the heuristic player and the
// renderer use them too).
//
// A compound action is a rotation r in [0, 4) and a shift s, executed as a player would: at
// spawn rotate clockwise r times, then move one column at a time |s| times, then hard drop.
// A rotation or move that is blocked (wall or stack; there are no wall kicks) ends that
// phase: the action is carried out as far as the board allows, so no action is ever illegal.
//
// The shifts depend on the board's width. Up to width 10 they are the seed's nine, -4..+4
// (36 actions, a = 9 r + s + 4). Wider, they are -(width - 1) / 2 .. +width / 2 (4 x width
// actions, a = width r + s + (width - 1) / 2): the fewest that bring every orientation of
// every piece from spawn to both walls. T, J and L need the most, (width - 1) / 2 moves to
// the left wall in rotation 1 and width / 2 to the right wall in rotation 3; at width 10
// that is 5, one more than the seed allows, so those three placements are the only ones out
// of reach there (docs/tetris.md).
#include <algorithm>
#include <cstdint>
#include <iterator>

#include "gammarl/core/rng.hpp"
#include "gammarl/envs/tetris/board.hpp"
#include "gammarl/envs/tetris/pieces.hpp"
#include "gammarl/envs/tetris/rules.hpp"

namespace gammarl::tetris {

inline constexpr int kSeedShifts = 9;  // the seed's "move left/right (9)": -4..+4

// The shifts of a board `width` columns wide are min_shift(width) .. min_shift + num_shifts - 1.
inline constexpr int num_shifts(int width) { return width <= 10 ? kSeedShifts : width; }
inline constexpr int min_shift(int width) { return width <= 10 ? -4 : -(width - 1) / 2; }
inline constexpr int num_actions(int width) { return kNumRotations * num_shifts(width); }

inline int action_rotation(int action, int width) { return action / num_shifts(width); }
inline int action_shift(int action, int width) {
  return action % num_shifts(width) + min_shift(width);
}
inline int make_action(int rotation, int shift, int width) {
  return rotation * num_shifts(width) + shift - min_shift(width);
}

// Where a piece stands: rotation state and its box's top-left cell (column x, row y).
struct Placement {
  int rotation = 0;
  int x = 0;
  int y = 0;
};

// The spawn placement: box centred (left of centre when odd), piece's top cells in the top
// visible row. Matches the Guideline's spawn columns on a 10-wide board.
Placement spawn_placement(const Board& board, Piece piece);

// Where the compound action leaves the piece after its hard drop.
Placement execute_action(const Board& board, Piece piece, int action);

// Draws pieces i.i.d. uniform, or from shuffled bags of all seven.
class PieceGenerator {
 public:
  struct State {
    Piece bag[kNumPieces];
    int left;
  };
  State state() const {
    State s{{}, bag_left_};
    std::copy(std::begin(bag_), std::end(bag_), s.bag);
    return s;
  }
  void set_state(const State& s) {
    std::copy(std::begin(s.bag), std::end(s.bag), bag_);
    bag_left_ = s.left;
  }
  explicit PieceGenerator(Generator kind = Generator::uniform) : kind_(kind) {}
  Piece next(Rng& rng);
  void restart() { bag_left_ = 0; }

 private:
  Generator kind_;
  Piece bag_[kNumPieces]{};
  int bag_left_ = 0;
};

struct PlaceResult {
  int lines = 0;           // rows cleared by this piece
  bool game_over = false;  // the next piece cannot spawn, or this one locked wholly above the board
};

class TetrisGame {
 public:
  explicit TetrisGame(const TetrisRules& rules);

  // Clears the board and spawns the first piece, drawing from `rng`.
  void start(Rng& rng);
  // Places the current piece with `action` and spawns the next one.
  PlaceResult place(int action, Rng& rng);

  const TetrisRules& rules() const { return rules_; }
  const Board& board() const { return board_; }
  Board& board() { return board_; }  // for tests and hand-built positions
  Piece current() const { return current_; }
  void set_current(Piece piece) { current_ = piece; }
  bool game_over() const { return game_over_; }
  int64_t lines_cleared() const { return lines_cleared_; }
  int64_t pieces_placed() const { return pieces_placed_; }
  Placement last_placement() const { return last_placement_; }
  Piece last_piece() const { return last_piece_; }

  // Everything that changes during a game (the rules stay), for checkpoints.
  struct Snapshot {
    Board board;
    PieceGenerator::State generator;
    Piece current, last_piece;
    Placement last_placement;
    bool game_over;
    int64_t lines_cleared, pieces_placed;
  };
  Snapshot snapshot() const {
    return {board_,          generator_.state(), current_,       last_piece_,
            last_placement_, game_over_,         lines_cleared_, pieces_placed_};
  }
  void restore(const Snapshot& s);

 private:
  TetrisRules rules_;
  Board board_;
  PieceGenerator generator_;
  Piece current_ = Piece::I;
  Piece last_piece_ = Piece::I;
  Placement last_placement_;
  bool game_over_ = false;
  int64_t lines_cleared_ = 0;
  int64_t pieces_placed_ = 0;
};

}  // namespace gammarl::tetris
