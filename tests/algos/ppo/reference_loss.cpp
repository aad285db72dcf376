#include "reference_loss.hpp"

#include <cmath>
#include <numbers>

#include "gammarl/nn/categorical.hpp"

namespace gammarl::ppo {

namespace {

// Every term but the entropy, from the new policy's log-probabilities of the batch's actions.
LossTerms loss_terms(const torch::Tensor& log_probs, const torch::Tensor& values,
                     const Minibatch& batch, const PpoConfig& config) {
  LossTerms terms;
  const torch::Tensor log_ratio = log_probs - batch.old_log_probs;
  const torch::Tensor ratio = log_ratio.exp();
  {
    torch::NoGradGuard no_grad;
    terms.approx_kl = ((ratio - 1) - log_ratio).mean();
    terms.clip_fraction = ((ratio - 1.0).abs() > config.clip).to(torch::kFloat32).mean();
  }
  const torch::Tensor unclipped = ratio * batch.advantages;
  const torch::Tensor clipped =
      ratio.clamp(1.0 - config.clip, 1.0 + config.clip) * batch.advantages;
  terms.policy = -torch::min(unclipped, clipped).mean();

  const torch::Tensor value_error = (values - batch.returns).pow(2);
  if (config.clip_value) {
    const torch::Tensor values_clipped =
        batch.old_values + (values - batch.old_values).clamp(-config.clip, config.clip);
    const torch::Tensor clipped_error = (values_clipped - batch.returns).pow(2);
    terms.value = 0.5 * torch::max(value_error, clipped_error).mean(0).sum();
  } else {
    terms.value = 0.5 * value_error.mean(0).sum();
  }
  return terms;
}

LossTerms with_entropy(LossTerms terms, const torch::Tensor& entropy, const PpoConfig& config) {
  terms.entropy = entropy;
  terms.total =
      terms.policy - config.entropy_coef * terms.entropy + config.value_coef * terms.value;
  return terms;
}

}  // namespace

LossTerms ppo_loss(const torch::Tensor& logits, const torch::Tensor& values, const Minibatch& batch,
                   const PpoConfig& config) {
  return with_entropy(loss_terms(nn::categorical_log_prob(logits, batch.actions), values, batch, config),
                      nn::categorical_entropy(logits).mean(), config);
}

torch::Tensor gaussian_log_prob(const torch::Tensor& means, const torch::Tensor& log_std,
                                const torch::Tensor& actions) {
  const double log_2pi = std::log(2 * std::numbers::pi);
  const torch::Tensor z = (actions - means) / log_std.exp();
  return (-0.5 * z * z - log_std - 0.5 * log_2pi).sum(1);
}

LossTerms ppo_gaussian_loss(const torch::Tensor& means, const torch::Tensor& log_std,
                            const torch::Tensor& values, const torch::Tensor& actions,
                            const Minibatch& batch, const PpoConfig& config) {
  const double log_2pi = std::log(2 * std::numbers::pi);
  return with_entropy(loss_terms(gaussian_log_prob(means, log_std, actions), values, batch, config),
                      (log_std + 0.5 * (1 + log_2pi)).sum(), config);
}

}  // namespace gammarl::ppo
