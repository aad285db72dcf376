#pragma once
// CartPole-v1 with Gymnasium 1.0's exact dynamics (explicit Euler, tau = 0.02), reward 1
// per step (including the terminating one), termination at |x| > 2.4 or |theta| > 12 deg,
// truncation at 500 steps. The state is float64; observations are its float32 copy.
#include <array>

#include "gammarl/core/env.hpp"

namespace gammarl::classic {

class CartPole final : public Env {
 public:
  using State = std::array<double, 4>;  // x, x_dot, theta, theta_dot

  CartPole();
  const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }

 protected:
  void reset_impl(std::span<float> observation) override;
  StepResult step_impl(const Action& action, std::span<float> observation) override;
  void save_impl(StateWriter& out) const override { out.write(state_); }
  void load_impl(StateReader& in) override { state_ = in.read<State>(); }

 private:
  void write_observation(std::span<float> observation) const;
  State state_{};
};

}  // namespace gammarl::classic
