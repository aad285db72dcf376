#pragma once
// The rules of one game, independent of the Env interface (the heuristic player and the
// renderer use them too).
//
// A compound action a in [0, 36) is rotation r = a / 9 and shift s = a % 9 - 4, executed as
// a player would: at spawn rotate clockwise r times, then move one column at a time |s|
// times, then hard drop. A rotation or move that is blocked (wall or stack; there are no
// wall kicks) ends that phase: the action is carried out as far as the board allows, so no
// action is ever illegal.
#include <algorithm>
#include <cstdint>
#include <iterator>

#include "gammarl/core/rng.hpp"
#include "gammarl/envs/tetris/board.hpp"
#include "gammarl/envs/tetris/pieces.hpp"
#include "gammarl/envs/tetris/rules.hpp"

namespace gammarl::tetris {

inline constexpr int kNumShifts = 9;  // -4..+4
inline constexpr int kNumActions = kNumRotations * kNumShifts;

inline int action_rotation(int action) { return action / kNumShifts; }
inline int action_shift(int action) { return action % kNumShifts - 4; }
inline int make_action(int rotation, int shift) { return rotation * kNumShifts + shift + 4; }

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
