#include "gammarl/envs/chain/chain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace gammarl::chain {

ChainConfig ChainConfig::from_options(const Options& options) {
  OptionReader reader(options, "chain");
  ChainConfig c;
  c.length = reader.get_int("length", c.length, 2, 100000, "states in the chain (Gym: 5)");
  c.slip = reader.get_double("slip", c.slip, 0.0, 1.0,
                             "probability that the other action is taken (Gym: 0.2)");
  c.small = reader.get_double("small", c.small, -1e9, 1e9, "reward for going back (Gym: 2)");
  c.large = reader.get_double("large", c.large, -1e9, 1e9,
                              "reward for going forward at the last state (Gym: 10)");
  c.max_steps = reader.get_int("max_steps", c.max_steps, 1, int64_t{1} << 40,
                               "steps per episode before it is truncated (Gym: 1000)");
  reader.finish();
  return c;
}

Chain::Chain(const ChainConfig& config)
    : Env(Space::box({config.length}, 0.0f, 1.0f), Space::discrete(2), config.max_steps),
      config_(config) {}

void Chain::write_observation(std::span<float> observation) const {
  std::fill(observation.begin(), observation.end(), 0.0f);
  observation[static_cast<size_t>(state_)] = 1.0f;
}

void Chain::reset_impl(std::span<float> observation) {
  state_ = 0;
  write_observation(observation);
}

StepResult Chain::step_impl(const Action& action, std::span<float> observation) {
  if (action.index != 0 && action.index != 1)
    throw std::out_of_range(fmt::format("chain: action {} is not 0 (forward) or 1 (back)", action.index));
  // One draw per step whatever the slip, so that a run's stream does not depend on it.
  const bool slipped = rng().uniform() < config_.slip;
  const bool forward = (action.index == 0) != slipped;
  StepResult result;
  if (!forward) {
    result.reward = config_.small;
    state_ = 0;
  } else if (state_ == config_.length - 1) {
    result.reward = config_.large;
  } else {
    ++state_;
  }
  write_observation(observation);
  return result;
}

}  // namespace gammarl::chain
