#pragma once
// The diagonal Gaussian policy (PPO on continuous actions): its density and its sampler. No
// LibTorch (it is in gammarl_core, beside ppo/loss_grad, which differentiates it). Like the categorical
// one it draws from gammarl's Rng, and it draws a fixed number of values per row
// (gaussian_draws_per_row), so the ranks of a data-parallel run can skip one another's rows
// of the run's one stream (ppo/data_parallel.hpp).
#include <cstdint>

#include "gammarl/core/rng.hpp"

namespace gammarl::nn {

// The diagonal Gaussian's log-density of `action` (D values): sum_j -z_j^2 / 2 - log sigma_j
// - log(2 pi) / 2 with z_j = (a_j - mu_j) / sigma_j; and its entropy, sum_j log sigma_j +
// (1 + log(2 pi)) / 2.
double gaussian_log_prob(const float* mean, const float* log_std, const float* action,
                         int64_t action_dim);
double gaussian_entropy(const float* log_std, int64_t action_dim);

// 64-bit draws one row of `action_dim` values takes: two per pair of normals (Box-Muller).
inline uint64_t gaussian_draws_per_row(int64_t action_dim) {
  return 2 * static_cast<uint64_t>((action_dim + 1) / 2);
}

// actions[r] = means[r] + exp(log_std) * z (rows x D, row-major), z standard normal; writes
// each row's log-density. `greedy`: the means themselves (no draw), their log-density.
void gaussian_sample(const float* means, const float* log_std, int64_t rows, int64_t action_dim,
                     Rng& rng, float* actions, float* log_probs, bool greedy = false);

}  // namespace gammarl::nn
