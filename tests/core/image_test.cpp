#include "gammarl/core/image.hpp"

#include <gtest/gtest.h>

#include "gammarl/envs/manipulator/reach_env.hpp"
#include "gammarl/envs/tetris/render.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"

namespace gammarl {
namespace {

int count(const Image& image, Rgb color) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += image.at(x, y) == color;
  return n;
}

TEST(Image, PrimitivesCoverWhatTheyShouldAndClip) {
  Image image(10, 6, {0, 0, 0});
  image.fill_rect(-5, 1, 2, 2, {1, 0, 0});  // clipped on the left: columns 0..2, rows 1..2
  EXPECT_EQ(count(image, {1, 0, 0}), 6);
  image.draw_line(0.5, 4.5, 9.5, 4.5, 1.0, {0, 2, 0});  // one row, end to end
  EXPECT_EQ(count(image, {0, 2, 0}), 10);
  image.fill_disc(100, 100, 3, {0, 0, 3});  // wholly outside: nothing drawn
  EXPECT_EQ(count(image, {0, 0, 3}), 0);
  // Two pixel rows per text row, each pixel one half block, colours reset at each line end.
  const std::string text = terminal_text(image);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  size_t blocks = 0;
  for (size_t at = text.find("\u2580"); at != std::string::npos; at = text.find("\u2580", at + 1)) ++blocks;
  EXPECT_EQ(blocks, 30u);
}

// The board's picture has one coloured square per filled cell and per cell of the next
// piece at spawn: on a fresh board, the 4 cells of the spawn piece alone.
TEST(Image, TetrisShowsTheFilledCellsAndTheSpawnPiece) {
  tetris::TetrisEnv env(tetris::TetrisRules{});
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(1, obs);
  const int cell = 12;
  const Image fresh = tetris::render_image(env.game(), cell);
  EXPECT_EQ(fresh.width, 10 * (cell + 1) + 5);
  const Rgb empty{20, 20, 25};
  const int empty_cells = count(fresh, empty) / (cell * cell);
  EXPECT_EQ(empty_cells, 10 * 20 - 4);
  env.step(Action::discrete(0), obs);
  const Image after = env.render_rgb();
  EXPECT_EQ(count(after, empty) / (cell * cell), 10 * 20 - 4 - 4);  // a placed piece, a new spawn
}

TEST(Image, ReachShowsTheGoalWhereItIs) {
  manipulator::ReachEnv env(manipulator::ReachConfig{});
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(2, obs);
  const Image image = env.render_rgb();
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 160);
  // The top view: x to the right, y up, 0.8 m each side of the centre, 100 pixels per metre.
  const auto goal = env.goal();
  const int x = 160 + static_cast<int>((goal[0] + 0.8) * 100), y = static_cast<int>((0.8 - goal[1]) * 100);
  const Rgb at = image.at(x, y);
  EXPECT_TRUE(at == (Rgb{30, 170, 60}) || at == (Rgb{240, 140, 20}))
      << "goal " << goal[0] << "," << goal[1] << " pixel " << int(at[0]) << "," << int(at[1]) << "," << int(at[2]);
}

}  // namespace
}  // namespace gammarl
