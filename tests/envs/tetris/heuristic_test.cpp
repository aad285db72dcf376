#include "gammarl/envs/tetris/heuristic.hpp"

#include <gtest/gtest.h>

#include "gammarl/envs/tetris/tetris_env.hpp"
#include "tetris_test_util.hpp"

namespace gammarl::tetris {
namespace {

using testing::draw;

TEST(Heuristic, BoardFeaturesByHand) {
  Board board(6, 4, 2);
  draw(board, {"......", "#.....", "#.#...", "##.#.#"});
  const BoardFeatures f = board_features(board);
  // Holes: (2,0) under (2,1).
  EXPECT_EQ(f.holes, 1);
  // Row transitions, walls counted as filled (W = wall):
  //   row 0 W##.#.#W -> 4;  row 1 W#.#...W -> 4;  row 2 W#.....W -> 2;  row 3 W......W -> 2.
  EXPECT_EQ(f.row_transitions, 12);
  // Column transitions (floor filled, from row 0 up, top not counted):
  //   col0 #,#,#,. -> 1; col1 #,.,.,. -> 1; col2 .,#,.,. -> 2 (floor->., .->#, #->.) = 3;
  //   col3 #,.,.,. -> 1; col4 .,.,.,. -> 1; col5 #,.,.,. -> 1.
  EXPECT_EQ(f.column_transitions, 1 + 1 + 3 + 1 + 1 + 1);
  // Wells: open empty cells with both neighbours filled (walls count): (1,1) and (4,0),
  // each of depth 1. (2,0) has filled neighbours too, but it is covered: a hole, not a well.
  EXPECT_EQ(f.wells, 2);
}

TEST(Heuristic, TakesTheTetrisWhenOffered) {
  Board board(10, 20, 2);
  draw(board, {"#########.", "#########.", "#########.", "#########."});
  const int action = heuristic_action(board, Piece::I);
  const Placement at = execute_action(board, Piece::I, action);
  Board after = board;
  EXPECT_EQ(after.lock(shape(Piece::I, at.rotation), at.x, at.y), 4);
}

TEST(Heuristic, AvoidsMakingHoles) {
  Board board(10, 20, 2);
  draw(board, {"##########"});
  board.set_cell(0, 0, false);  // a one-cell gap at the left wall of the bottom row
  // Score every O placement: the one that covers the gap leaves a hole and must lose.
  const double covering = score_action(board, Piece::O, make_action(0, -4, 10));
  const double flat = score_action(board, Piece::O, make_action(0, 4, 10));
  EXPECT_LT(covering, flat);
}

TEST(Heuristic, SurvivesAndClearsLinesOnTheDefaultRules) {
  TetrisRules rules;
  rules.max_pieces = 500;
  TetrisEnv env(rules);
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(2024, obs);
  StepResult result;
  while (!env.episode_over())
    result =
        env.step(Action::discrete(heuristic_action(env.game().board(), env.game().current())), obs);
  EXPECT_TRUE(result.truncated);  // survives all 500 pieces
  // 500 pieces are 2000 cells, at most 200 lines; a good player clears nearly all of them.
  EXPECT_GE(env.game().lines_cleared(), 180);
}

// Lines per 1000 pieces over games of at most `pieces` pieces, seeds 0..games-1.
double lines_per_1000_pieces(int width, int games, int64_t pieces) {
  TetrisRules rules;
  rules.width = width;
  rules.max_pieces = pieces;
  TetrisEnv env(rules);
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  double lines = 0, placed = 0;
  for (int game = 0; game < games; ++game) {
    env.reset(static_cast<uint64_t>(game), obs);
    while (!env.episode_over())
      env.step(Action::discrete(heuristic_action(env.game().board(), env.game().current())), obs);
    lines += static_cast<double>(env.game().lines_cleared());
    placed += static_cast<double>(env.game().pieces_placed());
  }
  return 1000.0 * lines / placed;
}

// Issue 33, defect 6: with the seed's 9 shifts the heuristic cleared 19 lines per 1000
// pieces at width 12 and none at 16; with every column in reach it clears 332 and 248 (10
// games of 1000 pieces; 1000 pieces fill at most 4000 / width lines). The bound is 60% of
// that most, on 2 games.
TEST(Heuristic, ClearsLinesOnBoardsWiderThan10) {
  for (int width : {12, 16})
    EXPECT_GE(lines_per_1000_pieces(width, 2, 1000), 0.6 * 4000.0 / width) << "width " << width;
}

}  // namespace
}  // namespace gammarl::tetris
