#include "gammarl/nn/actor_critic.hpp"

#include <fmt/format.h>

#include <cmath>

#include "gammarl/core/error.hpp"

namespace gammarl::nn {

void orthogonal_init(torch::nn::Module& layer, double gain) {
  torch::NoGradGuard no_grad;
  for (auto& item : layer.named_parameters(false)) {
    if (item.key() == "weight") torch::nn::init::orthogonal_(item.value(), gain);
    if (item.key() == "bias") item.value().zero_();
  }
}

TorsoImpl::TorsoImpl(const std::vector<int64_t>& obs_shape, const NetworkConfig& config)
    : relu_(config.activation == "relu") {
  validate(config);
  const double gain = std::sqrt(2.0);
  int64_t flat = 1;
  if (config.torso == "cnn") {
    if (obs_shape.size() != 3)
      throw UsageError(fmt::format(
          "network.torso = cnn needs a (channels, height, width) observation, got {} dims",
          obs_shape.size()));
    int64_t channels = obs_shape[0], height = obs_shape[1], width = obs_shape[2];
    for (size_t i = 0; i < config.conv_channels.size(); ++i) {
      auto conv = torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, config.conv_channels[i], 3)
                                        .stride(config.conv_strides[i])
                                        .padding(1));
      orthogonal_init(*conv, gain);
      convs_.push_back(register_module(fmt::format("conv{}", i), conv));
      channels = config.conv_channels[i];
      height = (height - 1) / config.conv_strides[i] + 1;  // 3x3, padding 1
      width = (width - 1) / config.conv_strides[i] + 1;
    }
    flat = channels * height * width;
  } else {
    for (int64_t dim : obs_shape) flat *= dim;
  }
  for (size_t i = 0; i < config.hidden.size(); ++i) {
    auto linear = torch::nn::Linear(flat, config.hidden[i]);
    orthogonal_init(*linear, gain);
    linears_.push_back(register_module(fmt::format("fc{}", i), linear));
    flat = config.hidden[i];
  }
  out_dim_ = flat;
}

torch::Tensor TorsoImpl::forward(torch::Tensor x) {
  auto act = [this](const torch::Tensor& t) { return relu_ ? torch::relu(t) : torch::tanh(t); };
  for (auto& conv : convs_) x = act(conv->forward(x));
  x = x.flatten(1);
  for (auto& linear : linears_) x = act(linear->forward(x));
  return x;
}

ActorCriticImpl::ActorCriticImpl(const std::vector<int64_t>& obs_shape, int64_t num_actions,
                                 int64_t value_heads, const NetworkConfig& config, bool gaussian)
    : value_heads_(value_heads) {
  actor_torso_ = register_module("actor_torso", Torso(obs_shape, config));
  if (!config.shared) critic_torso_ = register_module("critic_torso", Torso(obs_shape, config));
  policy_head_ =
      register_module("policy_head", torch::nn::Linear(actor_torso_->out_dim(), num_actions));
  value_head_ =
      register_module("value_head", torch::nn::Linear(actor_torso_->out_dim(), value_heads));
  orthogonal_init(*policy_head_, 0.01);
  orthogonal_init(*value_head_, 1.0);
  // Registered last: the other parameters are drawn exactly as for a discrete policy.
  if (gaussian) log_std_ = register_parameter("log_std", torch::zeros({num_actions}));
}

ActorCriticImpl::Output ActorCriticImpl::forward(const torch::Tensor& observations) {
  const torch::Tensor actor_features = actor_torso_->forward(observations);
  const torch::Tensor critic_features =
      critic_torso_ ? critic_torso_->forward(observations) : actor_features;
  return {policy_head_->forward(actor_features), value_head_->forward(critic_features)};
}

torch::Tensor ActorCriticImpl::values(const torch::Tensor& observations) {
  return value_head_->forward(critic_torso_ ? critic_torso_->forward(observations)
                                            : actor_torso_->forward(observations));
}

}  // namespace gammarl::nn
