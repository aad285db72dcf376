#pragma once
// A trained agent loaded from a run directory (its config.toml and latest checkpoint), for
// `gammarl eval` and `gammarl play --run`. Keeps LibTorch out of the CLI's headers.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gammarl/core/env.hpp"
#include "gammarl/train/run_config.hpp"

namespace gammarl::train {

class Learner;

class TrainedPolicy {
 public:
  // Throws UsageError if the folder holds no run or no checkpoint.
  explicit TrainedPolicy(const std::string& run_dir, uint64_t seed = 0);
  ~TrainedPolicy();

  const RunConfig& config() const { return config_; }
  const std::string& checkpoint() const { return checkpoint_; }
  // The action for one observation: sampled, or the most likely one when greedy. A
  // continuous action's values stay valid until the next call. Throws UsageError for an
  // observation of another size than the run's environment's.
  Action act(std::span<const float> observation, bool greedy);
  // The same for `count` observations at once: indices (discrete) or count x action_size
  // values (continuous), and where `values` / `log_probs` are not empty (count each) the
  // agent's value of each observation at the discount it learned with last and the log-
  // probability of its action (PPO only: UsageError for SAC; Learner::act says what each is).
  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<int64_t> discrete, std::span<float> continuous, std::span<float> values = {},
           std::span<float> log_probs = {});
  int64_t observation_size() const { return observation_size_; }
  bool discrete() const { return discrete_; }
  int64_t action_size() const { return action_size_; }  // actions (discrete) or dimensions
  double gamma() const { return gamma_; }  // the schedule's learning discount at the checkpoint

 private:
  RunConfig config_;
  std::string checkpoint_;
  std::unique_ptr<Learner> learner_;
  bool discrete_ = true;
  int64_t observation_size_ = 0, action_size_ = 0;
  int64_t head_ = 0;    // the value head the policy learned from last
  double gamma_ = 0;
  std::vector<int64_t> index_{0};
  std::vector<float> values_;
};

}  // namespace gammarl::train
