#include "reference_loss.hpp"

#include "gammarl/nn/categorical.hpp"

namespace gammarl::ppo {

LossTerms ppo_loss(const torch::Tensor& logits, const torch::Tensor& values, const Minibatch& batch,
                   const PpoConfig& config) {
  LossTerms terms;
  const torch::Tensor log_probs = nn::categorical_log_prob(logits, batch.actions);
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
  terms.entropy = nn::categorical_entropy(logits).mean();
  terms.total =
      terms.policy - config.entropy_coef * terms.entropy + config.value_coef * terms.value;
  return terms;
}

}  // namespace gammarl::ppo
