#pragma once
// Actor-critic networks for PPO, built from a NetworkConfig: a categorical policy (logits)
// for discrete actions, or a diagonal Gaussian (the head gives the means, `log_std` one
// state-independent log standard deviation per action dimension, initially 0: CleanRL's and
// SB3's default) for continuous ones.
//
// The critic has one value head per discount the schedule needs (the adaptive schedule
// values states under gamma_lo and gamma_hi). Initialisation as is usual for PPO
// (CleanRL, SB3): orthogonal weights with gain sqrt(2) in the torso, 0.01 for the policy
// head, 1 for the value heads; zero biases.
#include <torch/torch.h>

#include <vector>

#include "gammarl/nn/network_config.hpp"

namespace gammarl::nn {

// Convolutions (cnn) then fully connected layers; maps (B x obs_shape) to (B x out_dim).
class TorsoImpl : public torch::nn::Module {
 public:
  TorsoImpl(const std::vector<int64_t>& obs_shape, const NetworkConfig& config);
  torch::Tensor forward(torch::Tensor x);
  int64_t out_dim() const { return out_dim_; }

 private:
  bool relu_;
  std::vector<torch::nn::Conv2d> convs_;
  std::vector<torch::nn::Linear> linears_;
  int64_t out_dim_ = 0;
};
TORCH_MODULE(Torso);

class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(const std::vector<int64_t>& obs_shape, int64_t num_actions, int64_t value_heads,
                  const NetworkConfig& config, bool gaussian = false);

  struct Output {
    torch::Tensor logits;  // (B x num_actions): logits, or the Gaussian's means
    torch::Tensor values;  // (B x value_heads)
  };
  Output forward(const torch::Tensor& observations);
  torch::Tensor values(const torch::Tensor& observations);  // (B x value_heads)
  int64_t value_heads() const { return value_heads_; }
  const torch::Tensor& log_std() const { return log_std_; }  // undefined for a discrete policy

 private:
  Torso actor_torso_{nullptr}, critic_torso_{nullptr};  // critic_torso_ is null when shared
  torch::nn::Linear policy_head_{nullptr}, value_head_{nullptr};
  torch::Tensor log_std_;
  int64_t value_heads_;
};
TORCH_MODULE(ActorCritic);

// Orthogonal weight with `gain`, zero bias (for Linear and Conv2d).
void orthogonal_init(torch::nn::Module& layer, double gain);

}  // namespace gammarl::nn
