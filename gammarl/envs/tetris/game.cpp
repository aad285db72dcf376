#include "gammarl/envs/tetris/game.hpp"

#include <stdexcept>
#include <utility>

namespace gammarl::tetris {

Placement spawn_placement(const Board& board, Piece piece) {
  const Shape& s = shape(piece, 0);
  return Placement{0, (board.width() - s.box) / 2, board.height() - 1 + s.top};
}

Placement execute_action(const Board& board, Piece piece, int action) {
  Placement at = spawn_placement(board, piece);
  const int rotations = action_rotation(action, board.width());
  for (int r = 0; r < rotations; ++r) {
    if (board.collides(shape(piece, at.rotation + 1), at.x, at.y)) break;
    at.rotation = (at.rotation + 1) & 3;
  }
  const Shape& s = shape(piece, at.rotation);
  const int shift = action_shift(action, board.width());
  const int step = shift < 0 ? -1 : 1;
  for (int moved = 0; moved != shift; moved += step) {
    if (board.collides(s, at.x + step, at.y)) break;
    at.x += step;
  }
  at.y = board.drop_row(s, at.x, at.y);
  return at;
}

Piece PieceGenerator::next(Rng& rng) {
  if (kind_ == Generator::uniform)
    return piece_from_index(static_cast<int>(rng.uniform_int(kNumPieces)));
  if (bag_left_ == 0) {
    for (int i = 0; i < kNumPieces; ++i) bag_[i] = piece_from_index(i);
    for (int i = kNumPieces - 1; i > 0; --i)
      std::swap(bag_[i], bag_[rng.uniform_int(static_cast<uint32_t>(i + 1))]);
    bag_left_ = kNumPieces;
  }
  return bag_[--bag_left_];
}

TetrisGame::TetrisGame(const TetrisRules& rules)
    : rules_(rules),
      board_(rules.width, rules.height, rules.hidden_rows),
      generator_(rules.generator) {}

void TetrisGame::start(Rng& rng) {
  board_.clear();
  generator_.restart();
  current_ = generator_.next(rng);
  game_over_ = false;
  lines_cleared_ = 0;
  pieces_placed_ = 0;
}

void TetrisGame::restore(const Snapshot& s) {
  if (s.board.width() != board_.width() || s.board.height() != board_.height() ||
      s.board.total_rows() != board_.total_rows())
    throw std::runtime_error("Tetris checkpoint is for another board size");
  board_ = s.board;
  generator_.set_state(s.generator);
  current_ = s.current;
  last_piece_ = s.last_piece;
  last_placement_ = s.last_placement;
  game_over_ = s.game_over;
  lines_cleared_ = s.lines_cleared;
  pieces_placed_ = s.pieces_placed;
}

PlaceResult TetrisGame::place(int action, Rng& rng) {
  PlaceResult result;
  const Placement at = execute_action(board_, current_, action);
  const Shape& s = shape(current_, at.rotation);
  const bool locked_above = at.y - s.bottom >= board_.height();  // every cell in the hidden rows
  result.lines = board_.lock(s, at.x, at.y);
  last_placement_ = at;
  last_piece_ = current_;
  lines_cleared_ += result.lines;
  ++pieces_placed_;
  current_ = generator_.next(rng);
  const Placement spawn = spawn_placement(board_, current_);
  result.game_over = locked_above || board_.collides(shape(current_, 0), spawn.x, spawn.y);
  game_over_ = result.game_over;
  return result;
}

}  // namespace gammarl::tetris
