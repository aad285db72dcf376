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
  int64_t observation_size() const { return observation_size_; }

 private:
  RunConfig config_;
  std::string checkpoint_;
  std::unique_ptr<Learner> learner_;
  bool discrete_ = true;
  int64_t observation_size_ = 0;
  std::vector<int64_t> index_{0};
  std::vector<float> values_;
};

}  // namespace gammarl::train
