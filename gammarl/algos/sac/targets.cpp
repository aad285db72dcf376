#include "gammarl/algos/sac/targets.hpp"

#include <stdexcept>

namespace gammarl::sac {

void soft_td_targets(std::span<const float> rewards, std::span<const float> terminated,
                     std::span<const float> min_next_q, std::span<const float> next_log_prob,
                     double alpha, std::span<const double> gammas, std::span<float> targets) {
  const size_t batch = rewards.size(), heads = gammas.size();
  if (terminated.size() != batch || next_log_prob.size() != batch ||
      min_next_q.size() != batch * heads || targets.size() != batch * heads)
    throw std::invalid_argument("soft_td_targets: inconsistent batch sizes");
  for (size_t b = 0; b < batch; ++b) {
    const double entropy_term = alpha * next_log_prob[b];
    const double live = 1.0 - terminated[b];
    for (size_t h = 0; h < heads; ++h) {
      const double soft_next = min_next_q[b * heads + h] - entropy_term;
      targets[b * heads + h] = static_cast<float>(rewards[b] + gammas[h] * live * soft_next);
    }
  }
}

std::vector<double> soft_advantages(std::span<const float> min_q_taken,
                                    std::span<const float> min_q_pi,
                                    std::span<const float> log_prob_pi, double alpha,
                                    int64_t heads) {
  const size_t batch = log_prob_pi.size(), h_count = static_cast<size_t>(heads);
  if (min_q_taken.size() != batch * h_count || min_q_pi.size() != batch * h_count || batch == 0)
    throw std::invalid_argument("soft_advantages: inconsistent batch sizes");
  std::vector<double> mean(h_count, 0.0);
  for (size_t b = 0; b < batch; ++b)
    for (size_t h = 0; h < h_count; ++h) {
      const double value = min_q_pi[b * h_count + h] - alpha * log_prob_pi[b];
      mean[h] += min_q_taken[b * h_count + h] - value;
    }
  for (double& m : mean) m /= static_cast<double>(batch);
  return mean;
}

}  // namespace gammarl::sac
