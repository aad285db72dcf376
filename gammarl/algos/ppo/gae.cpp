#include "gammarl/algos/ppo/gae.hpp"

#include <stdexcept>

namespace gammarl::ppo {

double compute_gae(const GaeInput& in, double gamma, double lambda, std::span<float> advantages,
                   std::span<float> returns) {
  const int64_t T = in.steps, N = in.envs;
  const size_t size = static_cast<size_t>(T * N);
  if (in.rewards.size() != size || in.values.size() != size || in.next_values.size() != size ||
      in.terminated.size() != size || in.ended.size() != size || advantages.size() != size ||
      returns.size() != size)
    throw std::invalid_argument("compute_gae: every array must hold steps x envs values");
  double td_sq = 0.0;
  for (int64_t i = 0; i < N; ++i) {
    double next_advantage = 0.0;
    for (int64_t t = T - 1; t >= 0; --t) {
      const int64_t k = t * N + i;
      const double bootstrap = in.terminated[k] ? 0.0 : gamma * in.next_values[k];
      const double delta = in.rewards[k] + bootstrap - in.values[k];
      td_sq += delta * delta;
      const double carry = in.ended[k] ? 0.0 : gamma * lambda * next_advantage;
      const double advantage = delta + carry;
      advantages[k] = static_cast<float>(advantage);
      returns[k] = static_cast<float>(advantage + in.values[k]);
      next_advantage = advantage;
    }
  }
  return size ? td_sq / static_cast<double>(size) : 0.0;
}

}  // namespace gammarl::ppo
