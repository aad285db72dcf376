#include "gammarl/algos/ppo/normalization.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gammarl::ppo {

RunningMoments::RunningMoments(int64_t dims)
    : mean_(static_cast<size_t>(dims), 0.0), var_(static_cast<size_t>(dims), 1.0) {}

void RunningMoments::update(const float* values, int64_t rows, dist::Collective& ranks) {
  const size_t D = mean_.size();
  // count, then the sums, then the sums of squares: one collective for all of them.
  std::vector<double>& sums = sums_;
  sums.assign(1 + 2 * D, 0.0);
  sums[0] = static_cast<double>(rows);
  for (int64_t r = 0; r < rows; ++r)
    for (size_t j = 0; j < D; ++j) {
      const double x = values[static_cast<size_t>(r) * D + j];
      sums[1 + j] += x;
      sums[1 + D + j] += x * x;
    }
  if (!ranks.solo()) ranks.sum(std::span<double>(sums));
  const double n = sums[0];
  if (n <= 0) return;
  const double total = count_ + n;
  for (size_t j = 0; j < D; ++j) {
    const double batch_mean = sums[1 + j] / n;
    const double batch_var = std::max(0.0, sums[1 + D + j] / n - batch_mean * batch_mean);
    const double delta = batch_mean - mean_[j];
    const double m2 = var_[j] * count_ + batch_var * n + delta * delta * count_ * n / total;
    mean_[j] += delta * n / total;
    var_[j] = m2 / total;
  }
  count_ = total;
}

std::vector<double> RunningMoments::state() const {
  std::vector<double> s{count_};
  s.insert(s.end(), mean_.begin(), mean_.end());
  s.insert(s.end(), var_.begin(), var_.end());
  return s;
}

void RunningMoments::set_state(std::span<const double> s) {
  const size_t D = mean_.size();
  if (s.size() != 1 + 2 * D)
    throw std::invalid_argument("normalisation statistics of another size than this run's");
  count_ = s[0];
  std::copy_n(s.begin() + 1, D, mean_.begin());
  std::copy_n(s.begin() + 1 + static_cast<std::ptrdiff_t>(D), D, var_.begin());
}

Normalizer::Normalizer(bool observations, bool rewards, int64_t obs_size, int64_t num_envs,
                       double clip_obs, double clip_reward)
    : observations_(observations),
      rewards_(rewards),
      clip_obs_(clip_obs),
      clip_reward_(clip_reward),
      obs_(obs_size),
      running_returns_(static_cast<size_t>(num_envs), 0.0) {}

void Normalizer::observe_and_normalize(std::span<float> observations, int64_t rows,
                                       dist::Collective& ranks) {
  if (!observations_) return;
  obs_.update(observations.data(), rows, ranks);
  normalize(observations);
}

void Normalizer::normalize(std::span<float> observations) const {
  if (!observations_) return;
  const size_t D = obs_.mean().size();
  for (size_t k = 0; k < observations.size(); ++k) {
    const size_t j = k % D;
    const double z = (observations[k] - obs_.mean()[j]) / std::sqrt(obs_.var()[j] + 1e-8);
    observations[k] = static_cast<float>(std::clamp(z, -clip_obs_, clip_obs_));
  }
}

void Normalizer::scale_rewards(std::span<float> rewards, std::span<const uint8_t> ended,
                               double gamma, dist::Collective& ranks) {
  if (!rewards_) return;
  scratch_.resize(rewards.size());
  for (size_t i = 0; i < rewards.size(); ++i) {
    running_returns_[i] = running_returns_[i] * gamma + rewards[i];
    scratch_[i] = static_cast<float>(running_returns_[i]);
    if (ended[i]) running_returns_[i] = 0.0;
  }
  returns_.update(scratch_.data(), static_cast<int64_t>(scratch_.size()), ranks);
  const double scale = 1.0 / std::sqrt(returns_.var()[0] + 1e-8);
  for (float& r : rewards)
    r = static_cast<float>(std::clamp(r * scale, -clip_reward_, clip_reward_));
}

std::vector<double> Normalizer::state() const {
  std::vector<double> s = obs_.state();
  const std::vector<double> r = returns_.state();
  s.insert(s.end(), r.begin(), r.end());
  s.insert(s.end(), running_returns_.begin(), running_returns_.end());
  return s;
}

void Normalizer::set_state(std::span<const double> s) {
  const size_t obs = static_cast<size_t>(1 + 2 * obs_.dims()), ret = 3;
  if (s.size() != obs + ret + running_returns_.size())
    throw std::invalid_argument("normalisation state of another size than this run's");
  obs_.set_state(s.subspan(0, obs));
  returns_.set_state(s.subspan(obs, ret));
  std::copy(s.begin() + static_cast<std::ptrdiff_t>(obs + ret), s.end(), running_returns_.begin());
}

}  // namespace gammarl::ppo
