#pragma once
// A trained agent loaded from a run directory (its config.toml and latest checkpoint), for
// `gammarl eval` and `gammarl play --run`. Keeps LibTorch out of the CLI's headers.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "gammarl/train/run_config.hpp"

namespace gammarl::train {

class TrainedPolicy {
 public:
  // Throws UsageError if the folder holds no run or no checkpoint.
  explicit TrainedPolicy(const std::string& run_dir, uint64_t seed = 0);
  ~TrainedPolicy();

  const RunConfig& config() const { return config_; }
  const std::string& checkpoint() const { return checkpoint_; }
  // One action per observation (count x obs_size floats); greedy takes the most likely.
  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<int64_t> actions);

 private:
  struct Impl;
  RunConfig config_;
  std::string checkpoint_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gammarl::train
