#pragma once
// NChain (Strens, ICML 2000; Gym's NChain-v0, whose defaults these are): a chain of `length`
// states. Action 0 moves one state forward and pays nothing, except at the last state, where
// it stays and pays `large`; action 1 goes back to the first state and pays `small`. With
// probability `slip` the other action is taken instead. Episodes start at the first state and
// are truncated after `max_steps` (never terminal). Observation: the state, one-hot.
//
// Why it is here: the gamma benchmark (docs/gamma-benchmark.md) needs tasks whose best fixed
// discount is known to differ. In this chain the discounted-optimal policy flips from "go
// back" to "go forward" at a discount set by `length`, `slip`, `small` and `large`, while the
// score is the undiscounted return of an episode of `max_steps`: a short episode makes going
// back the better policy (the end is reached too late to pay), a long one going forward. So
// the episode's length and the chain's length and noise move the best discount.
#include "gammarl/core/env.hpp"
#include "gammarl/core/options.hpp"

namespace gammarl::chain {

struct ChainConfig {
  int64_t length = 5;
  double slip = 0.2;
  double small = 2.0;
  double large = 10.0;
  int64_t max_steps = 1000;

  static ChainConfig from_options(const Options& options);
};

class Chain final : public Env {
 public:
  explicit Chain(const ChainConfig& config = {});
  int64_t state() const { return state_; }
  void set_state(int64_t state) { state_ = state; }

 protected:
  void reset_impl(std::span<float> observation) override;
  StepResult step_impl(const Action& action, std::span<float> observation) override;
  void save_impl(StateWriter& out) const override { out.write(state_); }
  void load_impl(StateReader& in) override { state_ = in.read<int64_t>(); }

 private:
  void write_observation(std::span<float> observation) const;
  ChainConfig config_;
  int64_t state_ = 0;
};

}  // namespace gammarl::chain
