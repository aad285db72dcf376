#pragma once
// One interface over the learners (PPO, SAC), so that the training loop, the logs, the
// checkpoints, evaluation and play are written once.
//
// An iteration is the learner's natural unit of work: PPO collects one rollout and updates
// on it; SAC steps the environments adapt_every times, training as it goes. After each
// iteration the trainer lets the gamma controller observe what it measured, writes a row
// of updates.csv, and checkpoints every checkpoint_every iterations.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gammarl/core/rng.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/core/vector_env.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/train/run_config.hpp"

namespace gammarl::train {

// A learner's metric of one iteration, by name (a column of updates.csv).
struct Metric {
  std::string name;
  double value = 0;
};

struct IterationResult {
  std::vector<Metric> metrics;  // the columns of metric_names(), each once
  bool learned = true;          // false if no gradient step was taken (SAC before learning_starts)
  // What the controller observes: the discounts it asked for (Controller::measured()) from
  // the probe critics or the agent's heads, or, when it asked for none, the agent's learning
  // head. env_steps is the trainer's to fill.
  discount::Measurement measurement;
};

// What Learner::act can give besides the actions, count values per span (empty: not asked):
// the value head `head`'s estimate V(s) (PPO with ppo.normalize_rewards: of the scaled
// rewards' return) and log pi(a|s) of the action chosen (PPO, continuous: of the unclipped
// sample).
struct ActDetails {
  int64_t head = 0;
  std::span<float> values, log_probs;
  bool wanted() const { return !values.empty() || !log_probs.empty(); }
};

// on_episode(e, t): episode e ended in vector step t (0-based) of the iteration.
using EpisodeCallback = std::function<void(const EpisodeRecord&, int64_t)>;

class Learner {
 public:
  virtual ~Learner() = default;
  virtual int64_t num_envs() const = 0;
  // Vector-env steps per iteration (env steps = this x num_envs()).
  virtual int64_t vector_steps_per_iteration() const = 0;
  // Columns of updates.csv after update / env_steps / episodes.
  virtual std::vector<std::string> metric_names() const = 0;
  // progress: fraction of the run done before this iteration (for learning-rate annealing).
  virtual IterationResult iterate(VectorEnv& envs, const discount::Controller& controller,
                                  double progress, const EpisodeCallback& on_episode) = 0;

  // One action per observation: indices for a discrete action space, else count x
  // action_size floats in the environment's bounds. greedy: the most likely action.
  // details: where its spans are not empty, also each observation's value and the chosen
  // action's log-probability (PPO; SAC throws UsageError: its critics value actions).
  virtual void act(std::span<const float> observations, int64_t count, bool greedy,
                   std::span<int64_t> discrete, std::span<float> continuous,
                   const ActDetails& details) = 0;

  virtual void save(const std::string& dir) = 0;
  // with_replay = false loads only what acting needs (evaluation, play).
  virtual void load(const std::string& dir, bool with_replay = true) = 0;
  virtual Rng& rng() = 0;  // the learner's random stream (checkpointed by the trainer)
  // Everything a data-parallel run's ranks must agree on (parameters, optimiser states,
  // random streams), hashed; the trainer compares it across ranks.
  virtual uint64_t checksum() const { return 0; }
};

// layout: the agent critic's value heads and the probe critics a controller needs
// (discount::critic_layout). for_training = false builds the learner for acting only (SAC: no replay memory).
// goal: the environment's goal description (SAC with sac.her needs one).
// ranks: the processes of a data-parallel run (PPO only; docs/cluster.md).
std::unique_ptr<Learner> make_learner(const RunConfig& config, const Space& observation_space,
                                      const Space& action_space,
                                      const discount::CriticLayout& layout,
                                      bool for_training = true,
                                      const std::optional<GoalSpec>& goal = std::nullopt,
                                      dist::Collective& ranks = dist::solo_process());

// The agent's value head the policy learns from (0 unless the controller keeps several on
// the agent: its learning_head()).
int64_t learning_head(const discount::Controller& controller);

// The discounts of the agent critic's value heads for the next update: the learning
// discount alone, or with Critics::agent_heads the controller's measured discounts (the
// first is its gamma()). Throws std::logic_error when they do not match the `heads` built.
std::vector<double> head_discounts(const discount::Controller& controller, int64_t heads);

// The discounts the probe critics value next (none: they rest), for `probes` built.
std::vector<double> probe_discounts(const discount::Controller& controller, int64_t probes);

// Parallel environments the config asks for ([ppo] or [sac] num_envs).
int64_t num_envs(const RunConfig& config);

}  // namespace gammarl::train
