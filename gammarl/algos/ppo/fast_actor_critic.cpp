#include "gammarl/nn/torch_io.hpp"
#include "gammarl/algos/ppo/fast_actor_critic.hpp"

#include <algorithm>
#include <stdexcept>

namespace gammarl::ppo {

FastActorCritic::FastActorCritic(nn::ActorCritic& network, const std::vector<int64_t>& obs_shape,
                                 const nn::NetworkConfig& config, double adam_eps)
    : params_(network->named_parameters(), adam_eps), shared_(config.shared) {
  const nn::ParamTable& table = params_.table();
  actor_torso_ = nn::FastTorso(table, "actor_torso.", obs_shape, config);
  if (!shared_) critic_torso_ = nn::FastTorso(table, "critic_torso.", obs_shape, config);
  const nn::Activation none = nn::Activation::relu;  // one layer: no activation is applied
  policy_head_ = nn::DenseStack({nn::dense_layer(table, "policy_head")}, none);
  value_head_ = nn::DenseStack({nn::dense_layer(table, "value_head")}, none);
  if (const auto it = table.find("log_std"); it != table.end()) log_std_ = it->second;
}

void FastActorCritic::forward(const float* observations, int64_t batch) {
  actor_torso_.forward(observations, batch);
  policy_head_.forward(actor_torso_.output(), batch);
  if (!shared_) critic_torso_.forward(observations, batch);
  value_head_.forward(shared_ ? actor_torso_.output() : critic_torso_.output(), batch);
}

LossStats FastActorCritic::ppo_step(const float* observations, const MinibatchArrays& batch,
                                    const PpoConfig& config, double learning_rate) {
  const int64_t B = batch.size, A = policy_head_.out(), H = value_head_.out();
  if (B == 0) {  // a rank with no row of this minibatch: it still takes part in the step
    params_.zero_gradients();
    params_.clip_and_step(learning_rate, config.max_grad_norm);
    return {};
  }
  forward(observations, B);
  d_logits_.resize(static_cast<size_t>(B * A));
  d_values_.resize(static_cast<size_t>(B * H));
  LossStats stats;
  if (gaussian()) {
    std::fill_n(log_std_.grad, A, 0.0f);  // backward writes every other gradient
    stats = ppo_gaussian_loss_gradient(logits(), log_std_.data, A, values(), H, batch, config,
                                       d_logits_.data(), log_std_.grad, d_values_.data());
  } else {
    stats = ppo_loss_gradient(logits(), A, values(), H, batch, config, d_logits_.data(),
                              d_values_.data());
  }
  backward(observations, B);
  params_.clip_and_step(learning_rate, config.max_grad_norm);
  return stats;
}

void FastActorCritic::backward(const float* observations, int64_t B) {
  const int64_t F = actor_torso_.out_dim();
  d_actor_features_.resize(static_cast<size_t>(B * F));
  d_critic_features_.resize(static_cast<size_t>(B * F));
  policy_head_.backward(actor_torso_.output(), d_logits_.data(), B, true,
                        d_actor_features_.data());
  const float* critic_features = shared_ ? actor_torso_.output() : critic_torso_.output();
  value_head_.backward(critic_features, d_values_.data(), B, true, d_critic_features_.data());
  if (shared_) {
    for (size_t k = 0; k < d_actor_features_.size(); ++k)
      d_actor_features_[k] += d_critic_features_[k];
  } else {
    critic_torso_.backward(observations, d_critic_features_.data(), B);
  }
  actor_torso_.backward(observations, d_actor_features_.data(), B);
}

std::span<const float> FastActorCritic::gradient(const float* observations, const float* d_logits,
                                                 const float* d_values, int64_t B,
                                                 const float* d_log_std) {
  const int64_t A = policy_head_.out(), H = value_head_.out();
  forward(observations, B);
  d_logits_.assign(d_logits, d_logits + B * A);
  d_values_.assign(d_values, d_values + B * H);
  if (gaussian()) {  // backward writes every gradient but the log-std's
    if (d_log_std)
      std::copy_n(d_log_std, A, log_std_.grad);
    else
      std::fill_n(log_std_.grad, A, 0.0f);
  }
  backward(observations, B);
  return params_.gradients();
}

void FastActorCritic::save_optimizer(const std::string& path) const {
  nn::save_torch(params_.optimizer_state(), path);
}

void FastActorCritic::load_optimizer(const std::string& path) {
  std::vector<torch::Tensor> state;
  nn::load_torch(state, path);
  params_.load_optimizer_state(state, path);
}

}  // namespace gammarl::ppo
