#pragma once
// Tetris as an environment (seed 5.1): compound actions (36 up to width 10, 4 x width
// beyond), the two-image state, rewards from the line-clear table. See game.hpp for the
// action semantics and docs/tetris.md.
//
// Observation (2 x height x width, binary, image row 0 = top visible row):
//   channel 0: the locked stack, without the controllable piece;
//   channel 1: the controllable piece at its spawn position, without the stack.
#include <vector>

#include "gammarl/core/env.hpp"
#include "gammarl/envs/tetris/game.hpp"

namespace gammarl::tetris {

class TetrisEnv final : public Env {
 public:
  explicit TetrisEnv(const TetrisRules& rules = {});

  const TetrisGame& game() const { return game_; }
  TetrisGame& game() { return game_; }  // for tests and hand-built positions
  const TetrisRules& rules() const { return game_.rules(); }
  int last_lines() const { return last_lines_; }

  std::vector<std::string> metric_names() const override {
    return {"lines_cleared", "pieces_placed"};
  }
  void write_metrics(std::span<double> values) const override;
  // The board (tetris/render: render_image).
  Image render_rgb() const override;

  // Writes the observation of the game as it stands.
  void write_observation(std::span<float> observation) const;

 protected:
  void reset_impl(std::span<float> observation) override;
  StepResult step_impl(const Action& action, std::span<float> observation) override;
  void save_impl(StateWriter& out) const override;
  void load_impl(StateReader& in) override;

 private:
  TetrisGame game_;
  int last_lines_ = 0;
  std::vector<float> spawn_images_;  // (7 x height x width): channel 1 for each piece
};

}  // namespace gammarl::tetris
