#include "gammarl/envs/tetris/tetris_env.hpp"

#include <gtest/gtest.h>

#include "tetris_test_util.hpp"

namespace gammarl::tetris {
namespace {

using testing::draw;
using testing::picture;

struct Fixture {
  TetrisEnv env;
  std::vector<float> obs;
  explicit Fixture(const TetrisRules& rules = {})
      : env(rules), obs(static_cast<size_t>(env.observation_space().size())) {
    env.reset(1, obs);
  }
  StepResult step(int action) { return env.step(Action::discrete(action), obs); }
};

// k full rows (all but column 9) under a marker; a vertical I in column 9 clears them.
class LineClears : public ::testing::TestWithParam<int> {};

TEST_P(LineClears, GiveTheTableRewardAndTheRightBoard) {
  const int k = GetParam();
  Fixture f;
  std::vector<std::string> rows;
  rows.push_back("#.........");  // marker above the full rows
  for (int i = 0; i < k; ++i) rows.push_back("#########.");
  draw(f.env.game().board(), rows);
  f.env.game().set_current(Piece::I);
  const StepResult result = f.step(make_action(1, 4, 10));
  EXPECT_EQ(f.env.last_lines(), k);
  EXPECT_DOUBLE_EQ(result.reward, TetrisRules{}.line_rewards[static_cast<size_t>(k)]);
  EXPECT_FALSE(result.terminated);
  // The marker falls to row 0; what is left of the I (4 - k cells) stands in column 9.
  std::vector<std::string> expected(4, "..........");
  expected[3][0] = '#';
  for (int i = 0; i < 4 - k; ++i) expected[3 - static_cast<size_t>(i)][9] = '#';
  EXPECT_EQ(picture(f.env.game().board(), 4), expected);
  EXPECT_EQ(f.env.game().lines_cleared(), k);
}

INSTANTIATE_TEST_SUITE_P(SingleDoubleTripleTetris, LineClears, ::testing::Values(1, 2, 3, 4));

TEST(TetrisEnv, CustomRewardTable) {
  TetrisRules rules;
  rules.line_rewards = {0.5, 10, 20, 30, 40};
  rules.survival_reward = 0.25;
  Fixture f(rules);
  draw(f.env.game().board(), {"#########.", "#########."});
  f.env.game().set_current(Piece::I);
  EXPECT_DOUBLE_EQ(f.step(make_action(1, 4, 10)).reward, 20 + 0.25);
  EXPECT_DOUBLE_EQ(f.step(make_action(0, 0, 10)).reward, 0.5 + 0.25);
}

TEST(TetrisEnv, GameOverWhenTheNextPieceCannotSpawn) {
  Fixture f;
  Board& board = f.env.game().board();
  for (int row = 0; row < 18; ++row) board.set_cell(4, row, true);  // tower up to row 17
  f.env.game().set_current(Piece::O);  // lands on rows 18-19, where every piece spawns
  const StepResult result = f.step(make_action(0, 0, 10));
  EXPECT_TRUE(result.terminated);
  EXPECT_FALSE(result.truncated);
  EXPECT_DOUBLE_EQ(result.reward, -5.0);
  EXPECT_TRUE(f.env.game().game_over());
  EXPECT_THROW(f.step(0), std::logic_error);
}

TEST(TetrisEnv, PieceCapIsTruncationNotTermination) {
  TetrisRules rules;
  rules.max_pieces = 5;
  Fixture f(rules);
  const int actions[] = {make_action(0, -4, 10), make_action(0, 4, 10), make_action(1, 0, 10),
                         make_action(0, -2, 10), make_action(0, 2, 10)};
  StepResult result;
  for (int a : actions) {
    ASSERT_FALSE(result.truncated);
    result = f.step(a);
  }
  EXPECT_TRUE(result.truncated);
  EXPECT_FALSE(result.terminated);
  std::vector<double> metrics(2);
  f.env.write_metrics(metrics);
  EXPECT_EQ(metrics[1], 5.0);
}

TEST(TetrisEnv, ObservationChannelsExactForAHandBuiltBoard) {
  TetrisRules rules;
  rules.width = 6;
  rules.height = 5;
  Fixture f(rules);
  draw(f.env.game().board(), {".#....", "##..#.", "######"});
  f.env.game().set_current(Piece::T);
  f.env.write_observation(f.obs);
  // Channel 0: the stack, image row 0 = top visible row.
  const std::vector<float> stack = {0, 0, 0, 0, 0, 0,  //
                                    0, 0, 0, 0, 0, 0,  //
                                    0, 1, 0, 0, 0, 0,  //
                                    1, 1, 0, 0, 1, 0,  //
                                    1, 1, 1, 1, 1, 1};
  // Channel 1: T at spawn on a 6-wide board: box x = (6 - 3) / 2 = 1, rows 4 and 3.
  const std::vector<float> piece = {0, 0, 1, 0, 0, 0,  //
                                    0, 1, 1, 1, 0, 0,  //
                                    0, 0, 0, 0, 0, 0,  //
                                    0, 0, 0, 0, 0, 0,  //
                                    0, 0, 0, 0, 0, 0};
  EXPECT_EQ(std::vector<float>(f.obs.begin(), f.obs.begin() + 30), stack);
  EXPECT_EQ(std::vector<float>(f.obs.begin() + 30, f.obs.end()), piece);
  EXPECT_EQ(f.env.observation_space().shape(), (std::vector<int64_t>{2, 5, 6}));
}

TEST(TetrisEnv, WideBoardObservationCrossesTheEightColumnChunk) {
  TetrisRules rules;
  rules.width = 13;
  Fixture f(rules);
  f.env.game().board().set_cell(12, 0, true);
  f.env.game().board().set_cell(8, 0, true);
  f.env.write_observation(f.obs);
  const size_t bottom = static_cast<size_t>(19 * 13);
  for (int col = 0; col < 13; ++col)
    EXPECT_EQ(f.obs[bottom + col], (col == 12 || col == 8) ? 1.0f : 0.0f) << col;
}

std::vector<float> play(uint64_t seed, int steps) {
  TetrisEnv env;
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  std::vector<float> all;
  env.reset(seed, obs);
  Rng actions(99);
  for (int t = 0; t < steps; ++t) {
    if (env.episode_over()) env.reset(std::nullopt, obs);
    env.step(Action::discrete(actions.uniform_int(num_actions(10))), obs);
    all.insert(all.end(), obs.begin(), obs.end());
  }
  return all;
}

TEST(TetrisEnv, SameSeedSameGameDifferentSeedsDiffer) {
  EXPECT_EQ(play(3, 300), play(3, 300));
  EXPECT_NE(play(3, 300), play(4, 300));
}

}  // namespace
}  // namespace gammarl::tetris
