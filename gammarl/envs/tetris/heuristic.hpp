#pragma once
// The reference heuristic player: Pierre Dellacherie's six board features (as described by
// Colin Fahey and in El-Tetris), scored for each compound action of the board's width (the
// seed's 36 up to width 10, 4 x width beyond: game.hpp); the best is played. It gives a
// lines-per-game figure for this exact rule set (docs/tetris.md).
#include "gammarl/envs/tetris/board.hpp"
#include "gammarl/envs/tetris/pieces.hpp"

namespace gammarl::tetris {

struct HeuristicWeights {
  double landing_height = -1.0;      // height of the placed piece's middle
  double eroded_cells = 1.0;         // lines cleared x the piece's cells in them
  double row_transitions = -1.0;     // filled/empty changes along rows (walls filled)
  double column_transitions = -1.0;  // filled/empty changes up columns (floor filled)
  double holes = -4.0;               // empty cells under a filled one
  double wells = -1.0;               // sum over wells of 1 + 2 + ... + depth
  double spawn_blocked = -1e6;       // the placement leaves a cell in the spawn rows
};

struct BoardFeatures {
  int row_transitions = 0;
  int column_transitions = 0;
  int holes = 0;
  int wells = 0;
};

// Features of the visible board as it stands.
BoardFeatures board_features(const Board& board);

// Score of playing `action` with `piece` (higher is better).
double score_action(const Board& board, Piece piece, int action,
                    const HeuristicWeights& weights = {});

// The best of the board's num_actions(width) actions (the first one on ties).
int heuristic_action(const Board& board, Piece piece, const HeuristicWeights& weights = {});

}  // namespace gammarl::tetris
