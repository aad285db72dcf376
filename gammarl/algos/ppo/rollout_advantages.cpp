#include "gammarl/algos/ppo/rollout_advantages.hpp"

#include <fmt/format.h>

#include <numeric>
#include <stdexcept>

#include "gammarl/algos/ppo/gae.hpp"

namespace gammarl::ppo {

void assemble_next_values(const RolloutView& r, const CriticValues& critic,
                          std::span<float> next) {
  const int64_t N = r.envs, B = r.steps * r.envs;
  for (int64_t k = 0; k < B; ++k) {
    if (r.terminated[k]) next[k] = 0.0f;
    else if (!r.ended[k]) next[k] = k + N < B ? critic.values[k + N] : critic.last[k % N];
  }
  for (size_t j = 0; j < r.truncated_rows.size(); ++j) next[r.truncated_rows[j]] = critic.finals[j];
}

discount::Measurement measure_advantages(const RolloutView& r, std::span<const float> values,
                                         std::span<const float> next_values,
                                         const std::vector<double>& gammas, double gae_lambda,
                                         std::span<float> advantages, std::span<float> returns,
                                         dist::Collective& ranks) {
  // B: this rank's rows; BG: the whole rollout's over every rank (ppo/data_parallel.hpp).
  const int64_t B = r.steps * r.envs;
  const auto plane = static_cast<size_t>(B);
  const int64_t C = static_cast<int64_t>(gammas.size());
  if (values.size() != plane * gammas.size() || next_values.size() != values.size() ||
      advantages.size() != values.size() || returns.size() != values.size())
    throw std::invalid_argument(
        fmt::format("measure_advantages: {} discounts for {} values of a {}-step rollout",
                    gammas.size(), values.size(), B));
  const int64_t BG = RolloutShard{r.steps, r.envs, ranks.rank(), ranks.size()}.global_rows();
  discount::Measurement out;
  out.gammas = gammas;
  for (int64_t c = 0; c < C; ++c) {
    const GaeInput input{r.steps,
                         r.envs,
                         r.rewards,
                         values.subspan(c * plane, plane),
                         next_values.subspan(c * plane, plane),
                         r.terminated,
                         r.ended};
    const double td = compute_gae(input, gammas[static_cast<size_t>(c)], gae_lambda,
                                  advantages.subspan(c * plane, plane),
                                  returns.subspan(c * plane, plane));
    if (c == 0) out.td_error_sq = ranks.solo() ? td : ranks.sum(td * B) / BG;
    double sum = std::accumulate(advantages.begin() + c * B, advantages.begin() + (c + 1) * B, 0.0);
    if (!ranks.solo()) sum = ranks.sum(sum);
    out.advantage.push_back(sum / static_cast<double>(BG));
  }
  if (C >= 2) {
    out.moments.add(std::span<const float>(advantages).subspan(0, plane),
                    std::span<const float>(advantages).subspan(plane, plane));
    if (!ranks.solo()) out.moments = pooled(out.moments, ranks);
  }
  return out;
}

}  // namespace gammarl::ppo
