#include "gammarl/algos/ppo/data_parallel.hpp"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "gammarl/core/error.hpp"

namespace gammarl::ppo {

void RolloutShard::local_rows(std::span<const int64_t> global, std::vector<int64_t>& out) const {
  out.clear();
  if (ranks == 1) {
    out.assign(global.begin(), global.end());
    return;
  }
  const int64_t n = global_envs(), first = env_offset();
  for (int64_t g : global) {
    const int64_t env = g % n - first;
    if (env >= 0 && env < local_envs) out.push_back(g / n * local_envs + env);
  }
}

void normalize_advantages(std::span<float> advantages, int64_t count, dist::Collective& ranks) {
  // As LibTorch's (a - mean) / (a.std() + 1e-8) on one process: two passes, in double.
  double mean = 0, var = 0;
  for (float a : advantages) mean += a;
  if (!ranks.solo()) mean = ranks.sum(mean);
  mean /= static_cast<double>(count);
  for (float a : advantages) var += (a - mean) * (a - mean);
  if (!ranks.solo()) var = ranks.sum(var);
  const double std = count > 1 ? std::sqrt(var / static_cast<double>(count - 1)) : 0.0;
  for (float& a : advantages) a = static_cast<float>((a - mean) / (std + 1e-8));
}

discount::AdvantageMoments pooled(const discount::AdvantageMoments& m, dist::Collective& ranks) {
  std::array<double, 6> v{m.n, m.sum_lo, m.sum_hi, m.sq_lo, m.sq_hi, m.cross};
  ranks.sum(std::span<double>(v));
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

}  // namespace gammarl::ppo
