#include "gammarl/algos/ppo/loss_grad.hpp"

#include <algorithm>
#include <cmath>

namespace gammarl::ppo {

LossStats ppo_loss_gradient(const float* logits, int64_t A, const float* values, int64_t H,
                            const MinibatchArrays& b, const PpoConfig& c, float* d_logits,
                            float* d_values) {
  LossStats stats;
  const double inv_b = 1.0 / static_cast<double>(b.denominator > 0 ? b.denominator : b.size);
  std::vector<double> log_p(static_cast<size_t>(A));
  for (int64_t i = 0; i < b.size; ++i) {
    // Policy and entropy terms.
    const float* l = logits + i * A;
    const double top = *std::max_element(l, l + A);
    double sum = 0;
    for (int64_t j = 0; j < A; ++j) sum += std::exp(l[j] - top);
    const double lse = top + std::log(sum);
    double entropy = 0;
    for (int64_t j = 0; j < A; ++j) {
      log_p[j] = l[j] - lse;
      entropy -= std::exp(log_p[j]) * log_p[j];
    }
    const int64_t a = b.actions[i];
    const double log_ratio = log_p[a] - b.old_log_probs[i];
    const double ratio = std::exp(log_ratio);
    const double adv = b.advantages[i];
    const double unclipped = ratio * adv;
    const double clipped = std::clamp(ratio, 1.0 - c.clip, 1.0 + c.clip) * adv;
    stats.policy -= std::min(unclipped, clipped) * inv_b;
    stats.entropy += entropy * inv_b;
    stats.approx_kl += ((ratio - 1.0) - log_ratio) * inv_b;
    stats.clip_fraction += (std::abs(ratio - 1.0) > c.clip ? 1.0 : 0.0) * inv_b;
    // d(policy loss)/d(log pi(a)): through the unclipped term when it is the minimum;
    // when the clipped term is smaller the ratio is outside the clip range: no gradient.
    const double g_log_p = unclipped <= clipped ? -adv * ratio * inv_b : 0.0;
    float* dl = d_logits + i * A;
    for (int64_t j = 0; j < A; ++j) {
      const double p = std::exp(log_p[j]);
      const double d_policy = g_log_p * ((j == a ? 1.0 : 0.0) - p);
      const double d_entropy = -p * (log_p[j] + entropy) * inv_b;  // d mean(H) / d logit
      dl[j] = static_cast<float>(d_policy - c.entropy_coef * d_entropy);
    }
    // Value term, per head: 0.5 mean(max((v - R)^2, (v_clipped - R)^2)), summed over heads.
    for (int64_t h = 0; h < H; ++h) {
      const int64_t k = i * H + h;
      const double v = values[k], target = b.returns[k], old = b.old_values[k];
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
      d_values[k] = static_cast<float>(c.value_coef * d * inv_b);
    }
  }
  return stats;
}

}  // namespace gammarl::ppo
