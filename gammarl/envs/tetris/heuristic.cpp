#include "gammarl/envs/tetris/heuristic.hpp"

#include <bit>
#include <limits>

#include "gammarl/envs/tetris/game.hpp"

namespace gammarl::tetris {

BoardFeatures board_features(const Board& board) {
  BoardFeatures f;
  const int width = board.width();
  const uint32_t columns = (1u << width) - 1u;
  // Cells as bits 0..width-1; walls as the bits at -1 and width (shifted by one here).
  const uint32_t walls = 1u | (1u << (width + 1));
  uint32_t below = columns;  // the floor counts as filled
  uint32_t covered = 0;      // columns with a filled cell above the current row
  int well_run[kMaxWidth] = {};
  for (int row = board.height() - 1; row >= 0; --row) {
    const uint32_t bits = board.row_bits(row);
    const uint32_t padded = (bits << 1) | walls;
    f.row_transitions += std::popcount((padded ^ (padded >> 1)) & ((1u << (width + 1)) - 1u));
    covered |= bits;
    f.holes += std::popcount(~bits & covered & columns);
    // Covered empty cells are holes, not wells: wells are open from above.
    const uint32_t well = ~padded & (padded << 1) & (padded >> 1) & ((columns & ~covered) << 1);
    for (int col = 0; col < width; ++col) {
      if ((well >> (col + 1)) & 1u) {
        f.wells += ++well_run[col];
      } else {
        well_run[col] = 0;
      }
    }
  }
  for (int row = 0; row < board.height(); ++row) {
    const uint32_t bits = board.row_bits(row);
    f.column_transitions += std::popcount((bits ^ below) & columns);
    below = bits;
  }
  return f;
}

double score_action(const Board& board, Piece piece, int action, const HeuristicWeights& w) {
  const Placement at = execute_action(board, piece, action);
  const Shape& s = shape(piece, at.rotation);
  if (at.y - s.bottom >= board.height()) return -std::numeric_limits<double>::infinity();
  // Eroded cells need the rows before they are cleared.
  int full_rows = 0, piece_cells_cleared = 0;
  for (int i = s.top; i <= s.bottom; ++i) {
    const int row = at.y - i;
    // at.x may be -1 (a box whose first column is empty): shift with the board's wall
    // padding so no shift count is negative, then drop the padding again.
    const uint32_t piece_bits =
        (static_cast<uint32_t>(s.rows[i]) << (at.x + Board::kPad)) >> Board::kPad;
    if ((board.row_bits(row) | piece_bits) == (1u << board.width()) - 1u) {
      ++full_rows;
      piece_cells_cleared += std::popcount(piece_bits);
    }
  }
  Board after = board;
  after.lock(s, at.x, at.y);
  const BoardFeatures f = board_features(after);
  const double landing_height = at.y - 0.5 * (s.top + s.bottom);
  const bool spawn_blocked =
      !after.row_empty(board.height() - 1) || !after.row_empty(board.height() - 2);
  return w.landing_height * landing_height + w.eroded_cells * full_rows * piece_cells_cleared +
         w.row_transitions * f.row_transitions + w.column_transitions * f.column_transitions +
         w.holes * f.holes + w.wells * f.wells + (spawn_blocked ? w.spawn_blocked : 0.0);
}

int heuristic_action(const Board& board, Piece piece, const HeuristicWeights& weights) {
  int best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  const int actions = num_actions(board.width());
  for (int action = 0; action < actions; ++action) {
    const double score = score_action(board, piece, action, weights);
    if (score > best_score) {
      best_score = score;
      best = action;
    }
  }
  return best;
}

}  // namespace gammarl::tetris
