#pragma once
// PPO's actor-critic evaluated and trained without LibTorch's per-operation dispatch:
// forward, the PPO loss gradient (ppo/loss_grad), backward, gradient clipping and Adam written
// out over the parameters' memory (nn/fast_torso, nn/bound_parameters), with cblas_sgemm for
// the products. Covers every network nn::ActorCritic builds: mlp or cnn torso, shared or
// separate, tanh or relu.
//
// Why: for the networks of RL one PPO gradient step is hundreds of LibTorch operations whose
// fixed cost (dispatch, autograd bookkeeping, allocation) is several times the arithmetic
// (docs/benchmarks.md). Same maths as ActorCritic + the PPO loss + clip_grad_norm_ +
// torch::optim::Adam, checked against them in tests/algos/ppo/fast_actor_critic_test.cpp.
//
// It works on an ActorCritic's own parameter tensors (no copy), so checkpoints and
// evaluation see the same weights. PPO's one training path (issue 35 removed the LibTorch
// one).
#include <cstdint>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/algos/ppo/loss_grad.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/bound_parameters.hpp"
#include "gammarl/nn/fast_torso.hpp"

namespace gammarl::ppo {

class FastActorCritic {
 public:
  FastActorCritic(nn::ActorCritic& network, const std::vector<int64_t>& obs_shape,
                  const nn::NetworkConfig& config, double adam_eps);

  // logits (B x A) and values (B x H) of B observations (B x obs_size); for a Gaussian
  // policy the "logits" are the means (B x D).
  void forward(const float* observations, int64_t batch);
  const float* logits() const { return policy_head_.output(); }
  bool gaussian() const { return log_std_.data != nullptr; }
  const float* log_std() const { return log_std_.data; }  // (D), Gaussian policies
  const float* values() const { return value_head_.output(); }

  // One PPO gradient step on a minibatch (observations B x obs): sets the gradients, clips
  // their global norm, applies Adam with `learning_rate`.
  LossStats ppo_step(const float* observations, const MinibatchArrays& batch,
                     const PpoConfig& config, double learning_rate);

  // The gradient of sum(d_logits . logits + d_values . values) over a batch (B x A and B x H)
  // with respect to every parameter, flat in parameter order; no step (the meta-gradient's
  // backward passes, ppo/meta_gradient.hpp). Runs its own forward pass. A Gaussian policy's
  // log-std gets d_log_std (D values; none: 0).
  std::span<const float> gradient(const float* observations, const float* d_logits,
                                  const float* d_values, int64_t batch,
                                  const float* d_log_std = nullptr);
  int64_t parameter_count() const { return params_.size(); }
  void preconditioner(std::span<float> out) const { params_.preconditioner(out); }

  // A data-parallel run: the gradients are summed over `ranks` before clipping (ppo_step on a
  // rank that holds no row of the minibatch adds zero gradients).
  void reduce_over(dist::Collective& ranks) { params_.reduce_over(ranks); }
  // Parameters and Adam's state, hashed (ranks compare them).
  uint64_t checksum() const { return params_.checksum(); }

  // Adam's moments and step count, for checkpoints.
  void save_optimizer(const std::string& path) const;
  void load_optimizer(const std::string& path);

 private:
  // Back-propagates d_logits_ and d_values_ (batch rows) through the last forward(), writing
  // every parameter's gradient.
  void backward(const float* observations, int64_t batch);

  nn::BoundParameters params_;
  bool shared_;
  nn::FastTorso actor_torso_, critic_torso_;  // critic_torso_ unused when shared
  nn::DenseStack policy_head_, value_head_;
  nn::ParamRef log_std_;  // the network's log_std parameter, when it has one
  std::vector<float> d_logits_, d_values_, d_actor_features_, d_critic_features_;
};

}  // namespace gammarl::ppo
