#pragma once
// The reference of the PPO objective in LibTorch, for the tests (PPO itself trains with
// ppo/loss_grad: the same terms and their gradient by hand, checked against this and
// autograd). The PPO objective on one minibatch (Schulman et al. 2017, eq. 7 and 9), as CleanRL
// computes it: clipped surrogate, (optionally clipped) value loss over every value head,
// entropy bonus; plus the diagnostics every PPO run should log.
#include <torch/torch.h>

#include "gammarl/algos/ppo/config.hpp"

namespace gammarl::ppo {

struct Minibatch {
  torch::Tensor actions;        // (B) int64
  torch::Tensor old_log_probs;  // (B)
  torch::Tensor advantages;     // (B) of the learning discount, normalised or not as configured
  torch::Tensor returns;        // (B x H) value targets, one column per value head
  torch::Tensor old_values;     // (B x H)
};

struct LossTerms {
  torch::Tensor total;      // what is minimised
  torch::Tensor policy;     // -E[min(r A, clip(r) A)]
  torch::Tensor value;      // 0.5 E[(V - R)^2] (clipped variant if configured), summed over heads
  torch::Tensor entropy;    // E[H(pi)]
  torch::Tensor approx_kl;  // E[(r - 1) - log r]  (Schulman's low-variance estimator)
  torch::Tensor clip_fraction;  // share of samples with |r - 1| > clip
};

// logits (B x A) and values (B x H) from the current network on the minibatch's states.
LossTerms ppo_loss(const torch::Tensor& logits, const torch::Tensor& values, const Minibatch& batch,
                   const PpoConfig& config);

// The same for a diagonal Gaussian policy: means (B x D), log_std (D), the sampled actions
// (B x D, float; batch.actions is unused). The entropy is the Gaussian's, the same in every
// state.
torch::Tensor gaussian_log_prob(const torch::Tensor& means, const torch::Tensor& log_std,
                                const torch::Tensor& actions);
LossTerms ppo_gaussian_loss(const torch::Tensor& means, const torch::Tensor& log_std,
                            const torch::Tensor& values, const torch::Tensor& actions,
                            const Minibatch& batch, const PpoConfig& config);

}  // namespace gammarl::ppo
