#include "gammarl/nn/torch_io.hpp"
#include "gammarl/nn/fast_mlp.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace gammarl::nn {

bool FastMlpActorCritic::supports(const NetworkConfig& config) {
  return config.torso == "mlp" && !config.shared &&
         (config.activation == "tanh" || config.activation == "relu");
}

FastMlpActorCritic::FastMlpActorCritic(ActorCritic& network, const NetworkConfig& config,
                                       double adam_eps)
    : adam_eps_(adam_eps) {
  if (!supports(config))
    throw std::invalid_argument("FastMlpActorCritic: needs a non-shared mlp network");
  // Flat gradient storage in parameter order; layers point into it.
  std::map<std::string, std::pair<float*, float*>> by_name;  // name -> (data, grad)
  std::map<std::string, std::vector<int64_t>> shapes;
  int64_t total = 0;
  for (const auto& item : network->named_parameters()) total += item.value().numel();
  grads_.assign(static_cast<size_t>(total), 0.0f);
  int64_t offset = 0;
  for (const auto& item : network->named_parameters()) {
    torch::Tensor p = item.value();
    if (!p.is_contiguous() || p.scalar_type() != torch::kFloat32)
      throw std::invalid_argument("FastMlpActorCritic: parameters must be contiguous float32");
    params_.push_back(p.data_ptr<float>());
    sizes_.push_back(p.numel());
    by_name[item.key()] = {p.data_ptr<float>(), grads_.data() + offset};
    shapes[item.key()] = p.sizes().vec();
    offset += p.numel();
  }
  exp_avg_.assign(grads_.size(), 0.0f);
  exp_avg_sq_.assign(grads_.size(), 0.0f);
  auto layer = [&](const std::string& name) {
    const auto& w = by_name.at(name + ".weight");
    const auto& b = by_name.at(name + ".bias");
    const auto& shape = shapes.at(name + ".weight");
    return DenseLayer{w.first, b.first, w.second, b.second, shape[1], shape[0]};
  };
  std::vector<DenseLayer> actor, critic;
  for (size_t i = 0; i < config.hidden.size(); ++i) {
    actor.push_back(layer(fmt::format("actor_torso.fc{}", i)));
    critic.push_back(layer(fmt::format("critic_torso.fc{}", i)));
  }
  actor.push_back(layer("policy_head"));
  critic.push_back(layer("value_head"));
  const Activation activation = config.activation == "relu" ? Activation::relu : Activation::tanh;
  actor_ = DenseStack(std::move(actor), activation);
  critic_ = DenseStack(std::move(critic), activation);
  actions_ = actor_.out();
  heads_ = critic_.out();
}

void FastMlpActorCritic::forward(const float* observations, int64_t batch) {
  actor_.forward(observations, batch);
  critic_.forward(observations, batch);
}

FastMlpActorCritic::StepStats FastMlpActorCritic::ppo_step(
    const float* observations, const int64_t* actions, const float* old_log_probs,
    const float* advantages, const float* returns, const float* old_values, int64_t batch,
    const ppo::PpoConfig& c, double learning_rate) {
  forward(observations, batch);
  StepStats stats;
  const double inv_b = 1.0 / static_cast<double>(batch);
  const int64_t A = actions_, H = heads_;
  d_logits_.resize(static_cast<size_t>(batch * A));
  d_values_.resize(static_cast<size_t>(batch * H));
  log_p_.resize(static_cast<size_t>(A));
  std::vector<double>& log_p = log_p_;
  for (int64_t i = 0; i < batch; ++i) {
    // Policy and entropy terms (ppo/loss.cpp, differentiated by hand).
    const float* l = logits() + i * A;
    const double top = *std::max_element(l, l + A);
    double sum = 0;
    for (int64_t j = 0; j < A; ++j) sum += std::exp(l[j] - top);
    const double lse = top + std::log(sum);
    double entropy = 0;
    for (int64_t j = 0; j < A; ++j) {
      log_p[j] = l[j] - lse;
      entropy -= std::exp(log_p[j]) * log_p[j];
    }
    const int64_t a = actions[i];
    const double log_ratio = log_p[a] - old_log_probs[i];
    const double ratio = std::exp(log_ratio);
    const double adv = advantages[i];
    const double unclipped = ratio * adv;
    const double clipped = std::clamp(ratio, 1.0 - c.clip, 1.0 + c.clip) * adv;
    stats.policy -= std::min(unclipped, clipped) * inv_b;
    stats.entropy += entropy * inv_b;
    stats.approx_kl += ((ratio - 1.0) - log_ratio) * inv_b;
    stats.clip_fraction += (std::abs(ratio - 1.0) > c.clip ? 1.0 : 0.0) * inv_b;
    // d(policy loss)/d(log pi(a)): through the unclipped term when it is the minimum;
    // when the clipped term is smaller the ratio is outside the clip range: no gradient.
    const double g_log_p = unclipped <= clipped ? -adv * ratio * inv_b : 0.0;
    float* dl = d_logits_.data() + i * A;
    for (int64_t j = 0; j < A; ++j) {
      const double p = std::exp(log_p[j]);
      const double d_policy = g_log_p * ((j == a ? 1.0 : 0.0) - p);
      const double d_entropy = -p * (log_p[j] + entropy) * inv_b;  // d mean(H) / d logit
      dl[j] = static_cast<float>(d_policy - c.entropy_coef * d_entropy);
    }
    // Value term, per head: 0.5 mean(max((v - R)^2, (v_clipped - R)^2)), summed over heads.
    for (int64_t h = 0; h < H; ++h) {
      const size_t k = static_cast<size_t>(i * H + h);
      const double v = values()[k], target = returns[k], old = old_values[k];
      const double e1 = (v - target) * (v - target);
      double d = v - target;  // d(0.5 e1)/dv
      double loss = e1;
      if (c.clip_value) {
        const double vc = old + std::clamp(v - old, -c.clip, c.clip);
        const double e2 = (vc - target) * (vc - target);
        if (e2 > e1) {
          loss = e2;
          d = std::abs(v - old) <= c.clip ? vc - target : 0.0;
        }
      }
      stats.value += 0.5 * loss * inv_b;
      d_values_[k] = static_cast<float>(c.value_coef * d * inv_b);
    }
  }
  actor_.backward(observations, d_logits_.data(), batch, true);
  critic_.backward(observations, d_values_.data(), batch, true);
  adam(learning_rate, c.max_grad_norm);
  return stats;
}

void FastMlpActorCritic::adam(double learning_rate, double max_grad_norm) {
  // torch::nn::utils::clip_grad_norm_: scale by max / (norm + 1e-6) when that is < 1.
  double norm_sq = 0;
  for (float g : grads_) norm_sq += static_cast<double>(g) * g;
  const double clip = max_grad_norm / (std::sqrt(norm_sq) + 1e-6);
  if (clip < 1.0)
    for (float& g : grads_) g = static_cast<float>(g * clip);
  // torch::optim::Adam (beta1 0.9, beta2 0.999, no weight decay, no amsgrad).
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999;
  ++adam_step_;
  const double bias1 = 1.0 - std::pow(kBeta1, static_cast<double>(adam_step_));
  const double bias2 = 1.0 - std::pow(kBeta2, static_cast<double>(adam_step_));
  const float step_size = static_cast<float>(learning_rate / bias1);
  const float sqrt_bias2 = static_cast<float>(std::sqrt(bias2));
  const float eps = static_cast<float>(adam_eps_);
  size_t k = 0;
  for (size_t p = 0; p < params_.size(); ++p) {
    float* w = params_[p];
    for (int64_t i = 0; i < sizes_[p]; ++i, ++k) {
      const float g = grads_[k];
      exp_avg_[k] = static_cast<float>(kBeta1) * exp_avg_[k] + static_cast<float>(1.0 - kBeta1) * g;
      exp_avg_sq_[k] =
          static_cast<float>(kBeta2) * exp_avg_sq_[k] + static_cast<float>(1.0 - kBeta2) * g * g;
      const float denom = std::sqrt(exp_avg_sq_[k]) / sqrt_bias2 + eps;
      w[i] -= step_size * exp_avg_[k] / denom;
    }
  }
}

void FastMlpActorCritic::save_optimizer(const std::string& path) const {
  const auto n = static_cast<int64_t>(exp_avg_.size());
  std::vector<torch::Tensor> state = {
      torch::from_blob(const_cast<float*>(exp_avg_.data()), {n}, torch::kFloat32).clone(),
      torch::from_blob(const_cast<float*>(exp_avg_sq_.data()), {n}, torch::kFloat32).clone(),
      torch::tensor({adam_step_}, torch::kInt64)};
  save_torch(state, path);
}

void FastMlpActorCritic::load_optimizer(const std::string& path) {
  std::vector<torch::Tensor> state;
  load_torch(state, path);
  if (state.size() != 3 || state[0].numel() != static_cast<int64_t>(exp_avg_.size()))
    throw std::runtime_error(fmt::format("'{}' does not match this network", path));
  std::copy_n(state[0].contiguous().data_ptr<float>(), exp_avg_.size(), exp_avg_.begin());
  std::copy_n(state[1].contiguous().data_ptr<float>(), exp_avg_sq_.size(), exp_avg_sq_.begin());
  adam_step_ = state[2].item<int64_t>();
}

}  // namespace gammarl::nn
