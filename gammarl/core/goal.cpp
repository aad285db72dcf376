#include "gammarl/core/goal.hpp"

#include <cmath>

namespace gammarl {

double GoalSpec::distance(std::span<const float> a, std::span<const float> b) const {
  double sum = 0.0;
  for (int64_t i = 0; i < dim; ++i) {
    const double d = static_cast<double>(a[static_cast<size_t>(i)]) - b[static_cast<size_t>(i)];
    sum += d * d;
  }
  return std::sqrt(sum);
}

GoalReward GoalSpec::compute_reward(std::span<const float> achieved_before,
                                    std::span<const float> achieved_now,
                                    std::span<const float> desired_goal, bool failure,
                                    Rng& rng) const {
  GoalReward out;
  if (failure) {
    out.reward = failure_reward;
    out.terminated = true;
    return out;
  }
  const double after = distance(achieved_now, desired_goal);
  if (after < tolerance) {
    out.success = true;
    out.terminated = success_terminates;
    out.reward = success_rewards.size() == 1
                     ? success_rewards[0]
                     : success_rewards[rng.uniform_int(static_cast<uint32_t>(success_rewards.size()))];
    return out;
  }
  out.reward = step_reward;
  if (shaping != 0.0) out.reward += shaping * (distance(achieved_before, desired_goal) - after);
  return out;
}

void GoalSpec::set_desired(std::span<float> observation, std::span<const float> goal) const {
  for (int64_t i = 0; i < dim; ++i) {
    const auto k = static_cast<size_t>(i);
    observation[static_cast<size_t>(desired) + k] = goal[k];
    if (difference >= 0)
      observation[static_cast<size_t>(difference) + k] =
          goal[k] - observation[static_cast<size_t>(achieved) + k];
  }
}

}  // namespace gammarl
