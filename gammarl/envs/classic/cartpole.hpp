#pragma once
// CartPole-v1 with Gymnasium 1.0's exact dynamics (explicit Euler, tau = 0.02), reward 1
// per step (including the terminating one), termination at |x| > 2.4 or |theta| > 12 deg,
// truncation at 500 steps. The state is float64; observations are its float32 copy.
//
// The options (all off, or at Gymnasium's values, by default: then the trace is Gymnasium's)
// make the variants of the gamma benchmark (docs/gamma-benchmark.md): a coarser or finer time
// step, a shorter episode, and two kinds of uncertainty in the transitions.
#include <array>

#include "gammarl/core/env.hpp"
#include "gammarl/core/options.hpp"

namespace gammarl::classic {

struct CartPoleConfig {
  double tau = 0.02;          // seconds per step (explicit Euler)
  double force_noise = 0.0;   // std of Gaussian noise on the force, as a fraction of its 10 N
  double action_noise = 0.0;  // probability that the pushed direction is drawn at random
  int64_t max_steps = 500;    // truncation

  static CartPoleConfig from_options(const Options& options);
};

class CartPole final : public Env {
 public:
  using State = std::array<double, 4>;  // x, x_dot, theta, theta_dot

  explicit CartPole(const CartPoleConfig& config = {});
  const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }

 protected:
  void reset_impl(std::span<float> observation) override;
  StepResult step_impl(const Action& action, std::span<float> observation) override;
  void save_impl(StateWriter& out) const override { out.write(state_); }
  void load_impl(StateReader& in) override { state_ = in.read<State>(); }

 private:
  void write_observation(std::span<float> observation) const;
  CartPoleConfig config_;
  State state_{};
};

}  // namespace gammarl::classic
