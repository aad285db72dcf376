#pragma once
// A fully connected actor-critic evaluated and trained without LibTorch's per-operation
// dispatch: forward, the PPO loss gradient, backward, gradient clipping and Adam written
// out over the parameters' memory, with cblas_sgemm for the products.
//
// Why: for CleanRL-sized networks (64 x 64) one PPO gradient step is ~150 LibTorch
// operations whose fixed cost (dispatch, autograd bookkeeping: ~47% of a profile) is
// several times the arithmetic. Same maths as ActorCritic + ppo_loss + clip_grad_norm_ +
// torch::optim::Adam, checked against them in tests/nn/fast_mlp_test.cpp.
//
// It works on an ActorCritic's own parameter tensors (no copy), so checkpoints, the
// LibTorch path and evaluation all see the same weights. Supported: torso = mlp, not
// shared, tanh or relu.
#include <cstdint>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/dense.hpp"

namespace gammarl::nn {

class FastMlpActorCritic {
 public:
  static bool supports(const NetworkConfig& config);

  FastMlpActorCritic(ActorCritic& network, const NetworkConfig& config, double adam_eps);

  // logits (B x A) and values (B x H) of B observations (B x obs_size).
  void forward(const float* observations, int64_t batch);
  const float* logits() const { return actor_.output(); }
  const float* values() const { return critic_.output(); }

  struct StepStats {
    double policy = 0, value = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  };
  // One PPO gradient step on a minibatch: observations (B x obs), actions (B), old
  // log-probs (B), advantages (B, already normalised if configured), returns and old
  // values (B x H). Sets the gradients, clips their global norm, applies Adam with `lr`.
  StepStats ppo_step(const float* observations, const int64_t* actions, const float* old_log_probs,
                     const float* advantages, const float* returns, const float* old_values,
                     int64_t batch, const ppo::PpoConfig& config, double learning_rate);

  // Adam's moments and step count, for checkpoints.
  void save_optimizer(const std::string& path) const;
  void load_optimizer(const std::string& path);

 private:
  void adam(double learning_rate, double max_grad_norm);

  DenseStack actor_, critic_;
  int64_t actions_ = 0, heads_ = 0;
  std::vector<float*> params_;  // every parameter tensor's data
  std::vector<int64_t> sizes_;  // its element count
  std::vector<float> grads_;    // all gradients, flat, in parameter order
  std::vector<float> exp_avg_, exp_avg_sq_;
  int64_t adam_step_ = 0;
  double adam_eps_;
  std::vector<float> d_logits_, d_values_;
  std::vector<double> log_p_;
};

}  // namespace gammarl::nn
