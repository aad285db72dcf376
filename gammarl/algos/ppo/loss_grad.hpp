#pragma once
// The PPO objective of ppo/loss.hpp differentiated by hand, for the fast paths that train
// without autograd: the loss terms, and the gradient of the total with respect to the logits
// and the values. No LibTorch here; tests check it against ppo_loss and autograd.
#include <array>
#include <cstdint>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"

namespace gammarl::ppo {

// One minibatch as contiguous arrays (row r is sample r).
struct MinibatchArrays {
  const int64_t* actions = nullptr;       // (B) discrete actions
  const float* old_log_probs = nullptr;   // (B)
  const float* advantages = nullptr;      // (B), normalised already if configured
  const float* returns = nullptr;         // (B x H)
  const float* old_values = nullptr;      // (B x H)
  int64_t size = 0;                       // B
  // The number of samples the loss is the mean over: B, or in a data-parallel run the whole
  // minibatch's size over every rank (each rank then adds its rows' share). 0: B.
  int64_t denominator = 0;
  const float* continuous_actions = nullptr;  // (B x action_dim) the unclipped samples (Gaussian)
};

// The terms ppo_loss reports, as numbers.
struct LossStats {
  double policy = 0, value = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;

  // Sums (over minibatches, or ranks' shares) and means, term by term.
  std::array<double, 5> terms() const { return {policy, value, entropy, approx_kl, clip_fraction}; }
  static LossStats of(const std::array<double, 5>& t) { return {t[0], t[1], t[2], t[3], t[4]}; }
  LossStats& operator+=(const LossStats& o) {
    std::array<double, 5> t = terms();
    const std::array<double, 5> u = o.terms();
    for (size_t k = 0; k < t.size(); ++k) t[k] += u[k];
    return *this = of(t);
  }
  LossStats& operator/=(double n) {
    std::array<double, 5> t = terms();
    for (double& x : t) x /= n;
    return *this = of(t);
  }
};

// logits (B x A) and values (B x H) of the current network on the minibatch's states; writes
// d_logits (B x A) and d_values (B x H), the gradients of
// policy + value_coef * value - entropy_coef * entropy.
LossStats ppo_loss_gradient(const float* logits, int64_t num_actions, const float* values,
                            int64_t heads, const MinibatchArrays& batch, const PpoConfig& config,
                            float* d_logits, float* d_values);

// The same objective for a diagonal Gaussian policy (continuous actions; CleanRL's and SB3's
// default): means (B x D) from the policy head, one log-std per action dimension shared by
// every state (D), the actions the batch sampled (batch.continuous_actions, unclipped).
// log pi(a|s) = sum_j -(a_j - mu_j)^2 / (2 sigma_j^2) - log sigma_j - log(2 pi) / 2, entropy
// sum_j log sigma_j + (1 + log(2 pi)) / 2. Writes d_means (B x D), d_values (B x H) and adds
// the batch's gradient with respect to log_std into d_log_std (D).
LossStats ppo_gaussian_loss_gradient(const float* means, const float* log_std, int64_t action_dim,
                                     const float* values, int64_t heads,
                                     const MinibatchArrays& batch, const PpoConfig& config,
                                     float* d_means, float* d_log_std, float* d_values);

}  // namespace gammarl::ppo
