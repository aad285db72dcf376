#pragma once
// Observation and reward normalisation for PPO (CleanRL's ppo_continuous_action, through
// Gymnasium's NormalizeObservation and NormalizeReward wrappers; SB3's VecNormalize):
//
// - observations: x -> clip((x - mean) / sqrt(var + 1e-8), +-clip), with the running mean
//   and variance of every observation the rollouts saw (updated once per vector step with
//   that step's batch);
// - rewards: r -> clip(r / sqrt(var(G) + 1e-8), +-clip), var(G) the running variance of
//   each environment's discounted return G <- gamma G + r (reset when its episode ends).
//
// Running moments combine batches exactly as Gymnasium's RunningMeanStd (Chan et al.'s
// parallel formula, starting from count 1e-4, mean 0, variance 1). In a data-parallel run
// every rank adds the others' batches (count, sum, sum of squares over ranks), so all ranks
// hold the same statistics. Their state is saved in checkpoints and used by eval and play.
#include <cstdint>
#include <span>
#include <vector>

#include "gammarl/dist/collective.hpp"

namespace gammarl::ppo {

class RunningMoments {
 public:
  explicit RunningMoments(int64_t dims = 0);
  int64_t dims() const { return static_cast<int64_t>(mean_.size()); }
  // Adds `rows` rows of dims() values (row-major), and every other rank's rows.
  void update(const float* values, int64_t rows, dist::Collective& ranks);
  double count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& var() const { return var_; }
  // The whole state as count, mean..., var... (checkpoints).
  std::vector<double> state() const;
  void set_state(std::span<const double> state);  // throws std::invalid_argument on a bad size

 private:
  double count_ = 1e-4;
  std::vector<double> mean_, var_;
  std::vector<double> sums_;  // one update's count, sums and sums of squares
};

class Normalizer {
 public:
  Normalizer() = default;
  Normalizer(bool observations, bool rewards, int64_t obs_size, int64_t num_envs, double clip_obs,
             double clip_reward);
  bool observations() const { return observations_; }
  bool rewards() const { return rewards_; }

  // Updates the observation statistics with `rows` observations, then normalises them in
  // place (no-op when observation normalisation is off).
  void observe_and_normalize(std::span<float> observations, int64_t rows, dist::Collective& ranks);
  // Normalises with the current statistics only (evaluation, bootstrap observations).
  void normalize(std::span<float> observations) const;
  // One vector step's rewards (num_envs): updates each environment's discounted return and
  // its statistics, then scales them in place; `ended` resets the returns of environments
  // whose episode ended at this step.
  void scale_rewards(std::span<float> rewards, std::span<const uint8_t> ended, double gamma,
                     dist::Collective& ranks);

  const RunningMoments& observation_moments() const { return obs_; }

  // count, mean and var of both, and the environments' running returns.
  std::vector<double> state() const;
  void set_state(std::span<const double> state);

 private:
  bool observations_ = false, rewards_ = false;
  double clip_obs_ = 10.0, clip_reward_ = 10.0;
  RunningMoments obs_, returns_{1};
  std::vector<double> running_returns_;  // G of each of this rank's environments
  std::vector<float> scratch_;
};

}  // namespace gammarl::ppo
