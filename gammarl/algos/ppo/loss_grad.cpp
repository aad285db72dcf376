#include "gammarl/algos/ppo/loss_grad.hpp"

#include "gammarl/nn/gaussian.hpp"

#include <algorithm>
#include <cmath>

namespace gammarl::ppo {

namespace {

// The clipped surrogate's share of sample i given log(pi_new(a) / pi_old(a)): adds its terms
// to `stats` and returns d(policy loss)/d(log pi(a)). Through the unclipped term when it is
// the minimum; when the clipped term is smaller the ratio is outside the clip range: zero.
double surrogate(double log_ratio, double adv, const PpoConfig& c, double inv_b, LossStats& stats) {
  const double ratio = std::exp(log_ratio);
  const double unclipped = ratio * adv;
  const double clipped = std::clamp(ratio, 1.0 - c.clip, 1.0 + c.clip) * adv;
  stats.policy -= std::min(unclipped, clipped) * inv_b;
  stats.approx_kl += ((ratio - 1.0) - log_ratio) * inv_b;
  stats.clip_fraction += (std::abs(ratio - 1.0) > c.clip ? 1.0 : 0.0) * inv_b;
  return unclipped <= clipped ? -adv * ratio * inv_b : 0.0;
}

// Value term of sample i, per head: 0.5 mean(max((v - R)^2, (v_clipped - R)^2)), summed over
// heads; writes d_values of its row.
void value_term(const float* values, int64_t H, int64_t i, const MinibatchArrays& b,
                const PpoConfig& c, double inv_b, LossStats& stats, float* d_values) {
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

double inverse_count(const MinibatchArrays& b) {
  return 1.0 / static_cast<double>(b.denominator > 0 ? b.denominator : b.size);
}

}  // namespace

LossStats ppo_loss_gradient(const float* logits, int64_t A, const float* values, int64_t H,
                            const MinibatchArrays& b, const PpoConfig& c, float* d_logits,
                            float* d_values) {
  LossStats stats;
  const double inv_b = inverse_count(b);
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
    stats.entropy += entropy * inv_b;
    const double g_log_p = surrogate(log_p[a] - b.old_log_probs[i], b.advantages[i], c, inv_b, stats);
    float* dl = d_logits + i * A;
    for (int64_t j = 0; j < A; ++j) {
      const double p = std::exp(log_p[j]);
      const double d_policy = g_log_p * ((j == a ? 1.0 : 0.0) - p);
      const double d_entropy = -p * (log_p[j] + entropy) * inv_b;  // d mean(H) / d logit
      dl[j] = static_cast<float>(d_policy - c.entropy_coef * d_entropy);
    }
    value_term(values, H, i, b, c, inv_b, stats, d_values);
  }
  return stats;
}

LossStats ppo_gaussian_loss_gradient(const float* means, const float* log_std, int64_t D,
                                     const float* values, int64_t H, const MinibatchArrays& b,
                                     const PpoConfig& c, float* d_means, float* d_log_std,
                                     float* d_values) {
  LossStats stats;
  const double inv_b = inverse_count(b);
  const double entropy = nn::gaussian_entropy(log_std, D);  // the same in every state
  std::vector<double> inv_var(static_cast<size_t>(D)), g_log_std(static_cast<size_t>(D), 0.0);
  for (int64_t j = 0; j < D; ++j) inv_var[j] = std::exp(-2.0 * log_std[j]);
  for (int64_t i = 0; i < b.size; ++i) {
    const float* mu = means + i * D;
    const float* a = b.continuous_actions + i * D;
    const double log_p = nn::gaussian_log_prob(mu, log_std, a, D);
    stats.entropy += entropy * inv_b;
    const double g_log_p = surrogate(log_p - b.old_log_probs[i], b.advantages[i], c, inv_b, stats);
    for (int64_t j = 0; j < D; ++j) {
      const double diff = a[j] - mu[j];
      // d log pi / d mu_j = (a_j - mu_j) / sigma_j^2; d log pi / d log sigma_j = z_j^2 - 1;
      // d mean(H) / d log sigma_j = 1 per sample.
      d_means[i * D + j] = static_cast<float>(g_log_p * diff * inv_var[j]);
      g_log_std[j] += g_log_p * (diff * diff * inv_var[j] - 1.0) - c.entropy_coef * inv_b;
    }
    value_term(values, H, i, b, c, inv_b, stats, d_values);
  }
  for (int64_t j = 0; j < D; ++j) d_log_std[j] += static_cast<float>(g_log_std[j]);
  return stats;
}

}  // namespace gammarl::ppo
