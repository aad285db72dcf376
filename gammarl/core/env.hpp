#pragma once
// The environment interface (EnvPool / Gymnasium semantics).
//
// step() reports `terminated` (the MDP reached a terminal state: do not bootstrap) and
// `truncated` (the episode was cut by a time limit: bootstrap from the final observation)
// separately, never a bare `done`. The base class owns what every environment shares:
// the RNG and its seeding, step counting, the time limit, the episode return.
// Observations are float32, written into a buffer the caller owns (no allocation per step).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gammarl/core/goal.hpp"
#include "gammarl/core/image.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/core/serialize.hpp"
#include "gammarl/core/space.hpp"

namespace gammarl {

// An action for either kind of space: discrete environments read `index`, box
// environments read `values` (action_space().size() floats).
struct Action {
  int64_t index = 0;
  std::span<const float> values;

  static Action discrete(int64_t index) { return Action{index, {}}; }
  static Action continuous(std::span<const float> values) { return Action{0, values}; }
};

struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // terminal state of the MDP
  bool truncated = false;   // cut by the episode cap; the state is not terminal
  bool failure = false;     // goal environments: a failure whatever the goal (a collision)
};

class Env {
 public:
  virtual ~Env() = default;
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  const Space& observation_space() const { return observation_space_; }
  const Space& action_space() const { return action_space_; }
  // Steps after which an episode is truncated (0: never).
  int64_t max_episode_steps() const { return max_episode_steps_; }

  // Starts an episode and writes its first observation. With a seed the environment's RNG
  // is reseeded first (as Gymnasium's reset(seed=...)); without one its stream continues,
  // so a sequence of episodes is reproducible from the first seed.
  void reset(std::optional<uint64_t> seed, std::span<float> observation);

  // Applies `action`, writes the next observation. Calling it after the episode ended,
  // before reset(), is a logic error and throws.
  StepResult step(const Action& action, std::span<float> observation);

  int64_t episode_steps() const { return episode_steps_; }
  double episode_return() const { return episode_return_; }
  bool episode_over() const { return episode_over_; }

  // Environment-specific per-episode metrics (e.g. Tetris's lines_cleared): fixed names,
  // values of the current episode written in the same order.
  virtual std::vector<std::string> metric_names() const { return {}; }
  // Goal-conditioned environments describe their goals (core/goal.hpp); others: none.
  virtual std::optional<GoalSpec> goal_spec() const { return std::nullopt; }
  virtual void write_metrics(std::span<double> /*values*/) const {}
  // The current state as an RGB image (Gymnasium's "rgb_array"); environments without a
  // picture return an empty image (width 0).
  virtual Image render_rgb() const { return {}; }

  // The whole state (RNG, counters, the episode in progress), so a checkpointed run
  // resumes exactly. Environments add their own part in save_impl / load_impl.
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 protected:
  Env(Space observation_space, Space action_space, int64_t max_episode_steps);

  Rng& rng() { return rng_; }
  // Called by reset(seed) with the seed, after the base's RNG is reseeded and before
  // reset_impl: for an environment with a generator of its own (a Python one, say).
  virtual void seed_impl(uint64_t /*seed*/) {}
  virtual void reset_impl(std::span<float> observation) = 0;
  // Returns the reward and `terminated` (and `truncated` for an environment-specific cut);
  // the base adds truncation at max_episode_steps.
  virtual StepResult step_impl(const Action& action, std::span<float> observation) = 0;
  virtual void save_impl(StateWriter& out) const = 0;
  virtual void load_impl(StateReader& in) = 0;

 private:
  Space observation_space_;
  Space action_space_;
  int64_t max_episode_steps_;
  Rng rng_;
  int64_t episode_steps_ = 0;
  double episode_return_ = 0.0;
  bool episode_over_ = true;  // true until the first reset
};

}  // namespace gammarl
