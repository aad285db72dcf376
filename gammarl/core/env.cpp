#include "gammarl/core/env.hpp"

#include <stdexcept>

namespace gammarl {

Env::Env(Space observation_space, Space action_space, int64_t max_episode_steps)
    : observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      max_episode_steps_(max_episode_steps) {
  if (observation_space_.is_discrete())
    throw std::invalid_argument(
        "observations are float32 boxes; a discrete observation space is not supported");
}

void Env::reset(std::optional<uint64_t> seed, std::span<float> observation) {
  if (static_cast<int64_t>(observation.size()) != observation_space_.size())
    throw std::invalid_argument("reset: observation buffer has the wrong size");
  if (seed) {
    rng_.reseed(*seed);
    seed_impl(*seed);
  }
  episode_steps_ = 0;
  episode_return_ = 0.0;
  episode_over_ = false;
  reset_impl(observation);
}

StepResult Env::step(const Action& action, std::span<float> observation) {
  if (episode_over_)
    throw std::logic_error("step() called on an ended episode: call reset() first");
  StepResult result = step_impl(action, observation);
  ++episode_steps_;
  episode_return_ += result.reward;
  // A step that is both terminal and at the cap is terminal: there is nothing to bootstrap.
  // An environment may also truncate on its own (a cap per goal, say).
  const bool at_cap = max_episode_steps_ > 0 && episode_steps_ >= max_episode_steps_;
  result.truncated = !result.terminated && (result.truncated || at_cap);
  episode_over_ = result.terminated || result.truncated;
  return result;
}

void Env::save_state(StateWriter& out) const {
  out.write(rng_.state());
  out.write(episode_steps_);
  out.write(episode_return_);
  out.write(episode_over_);
  save_impl(out);
}

void Env::load_state(StateReader& in) {
  rng_.set_state(in.read<Rng::State>());
  episode_steps_ = in.read<int64_t>();
  episode_return_ = in.read<double>();
  episode_over_ = in.read<bool>();
  load_impl(in);
}

}  // namespace gammarl
