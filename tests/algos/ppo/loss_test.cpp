#include "reference_loss.hpp"

#include "gammarl/algos/ppo/loss_grad.hpp"
#include "gammarl/nn/gaussian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace gammarl::ppo {
namespace {

// Two samples, two actions. New policy: sample 0 has pi(a=0) = 0.8, sample 1 has
// pi(a=1) = 0.5; old log-probs give ratios 0.8 / 0.5 = 1.6 and 0.5 / 0.625 = 0.8.
struct HandBatch {
  torch::Tensor logits =
      torch::tensor({{std::log(0.8), std::log(0.2)}, {0.0, 0.0}}, torch::kFloat32);
  Minibatch batch{torch::tensor({0, 1}, torch::kInt64),
                  torch::tensor({std::log(0.5), std::log(0.625)}, torch::kFloat32),
                  torch::tensor({1.0, 2.0}, torch::kFloat32),       // advantages
                  torch::tensor({{1.0}, {0.0}}, torch::kFloat32),   // returns (one head)
                  torch::tensor({{0.0}, {0.5}}, torch::kFloat32)};  // old values
  torch::Tensor values = torch::tensor({{0.5}, {0.0}}, torch::kFloat32);
};

TEST(PpoLoss, HandComputedTerms) {
  HandBatch h;
  PpoConfig config;  // clip 0.2, value clipping on, value_coef 0.5, entropy_coef 0.01
  const LossTerms t = ppo_loss(h.logits, h.values, h.batch, config);
  // Policy: sample 0: min(1.6 * 1, 1.2 * 1) = 1.2; sample 1: min(0.8 * 2, 0.8 * 2) = 1.6.
  EXPECT_NEAR(t.policy.item<double>(), -(1.2 + 1.6) / 2, 1e-6);
  // Clip fraction: |1.6 - 1| > 0.2 and |0.8 - 1| = 0.2 is not > 0.2 -> 1 of 2.
  EXPECT_NEAR(t.clip_fraction.item<double>(), 0.5, 1e-6);
  // approx KL: mean((r - 1) - log r).
  EXPECT_NEAR(t.approx_kl.item<double>(), ((0.6 - std::log(1.6)) + (-0.2 - std::log(0.8))) / 2,
              1e-6);
  // Value, clipped: sample 0: V = 0.5, old 0 -> clipped 0.2; errors (0.5-1)^2 = 0.25 vs
  // (0.2-1)^2 = 0.64 -> 0.64. Sample 1: V = 0, old 0.5 -> clipped 0.3; 0 vs 0.09 -> 0.09.
  EXPECT_NEAR(t.value.item<double>(), 0.5 * (0.64 + 0.09) / 2, 1e-6);
  const double h0 = -(0.8 * std::log(0.8) + 0.2 * std::log(0.2)), h1 = std::log(2.0);
  EXPECT_NEAR(t.entropy.item<double>(), (h0 + h1) / 2, 1e-6);
  EXPECT_NEAR(
      t.total.item<double>(),
      t.policy.item<double>() - 0.01 * t.entropy.item<double>() + 0.5 * t.value.item<double>(),
      1e-6);
}

TEST(PpoLoss, UnclippedValueLossAndSeveralHeads) {
  HandBatch h;
  PpoConfig config;
  config.clip_value = false;
  EXPECT_NEAR(ppo_loss(h.logits, h.values, h.batch, config).value.item<double>(),
              0.5 * (0.25 + 0.0) / 2, 1e-6);
  // A second head with its own targets adds its own mean squared error.
  h.batch.returns = torch::cat({h.batch.returns, torch::tensor({{2.0}, {2.0}})}, 1);
  h.batch.old_values = torch::cat({h.batch.old_values, torch::tensor({{0.0}, {0.0}})}, 1);
  h.values = torch::cat({h.values, torch::tensor({{1.0}, {0.0}})}, 1);
  EXPECT_NEAR(ppo_loss(h.logits, h.values, h.batch, config).value.item<double>(),
              0.5 * (0.25 + 0.0) / 2 + 0.5 * (1.0 + 4.0) / 2, 1e-6);
}

TEST(PpoLoss, GradientFlowsToLogitsAndValues) {
  HandBatch h;
  h.logits.set_requires_grad(true);
  h.values.set_requires_grad(true);
  PpoConfig config;
  config.clip_value = false;
  ppo_loss(h.logits, h.values, h.batch, config).total.backward();
  EXPECT_GT(h.logits.grad().abs().sum().item<double>(), 0.0);
  // d/dV of 0.5 * 0.5 * mean((V - R)^2) = 0.5 * (V - R) / 2 per sample.
  EXPECT_NEAR(h.values.grad()[0][0].item<double>(), 0.5 * (0.5 - 1.0) / 2, 1e-6);
}

// With value clipping, a sample whose clipped error is the larger one gets no value
// gradient once the clip saturates: both samples of the hand batch are in that case.
TEST(PpoLoss, SaturatedValueClipStopsTheValueGradient) {
  HandBatch h;
  h.values.set_requires_grad(true);
  ppo_loss(h.logits, h.values, h.batch, PpoConfig{}).total.backward();
  EXPECT_EQ(h.values.grad().abs().sum().item<double>(), 0.0);
}

// Issue 38: the diagonal Gaussian policy. Log-density and entropy by hand: mean (0, 1),
// sigma (1, 2), action (1, 1): z = (1, 0).
TEST(PpoGaussian, LogProbAndEntropyByHand) {
  const float mean[] = {0.0f, 1.0f}, log_std[] = {0.0f, static_cast<float>(std::log(2.0))};
  const float action[] = {1.0f, 1.0f};
  const double log_2pi = std::log(2 * std::numbers::pi);
  EXPECT_NEAR(nn::gaussian_log_prob(mean, log_std, action, 2), -0.5 - std::log(2.0) - log_2pi, 1e-6);
  EXPECT_NEAR(nn::gaussian_entropy(log_std, 2), std::log(2.0) + 1.0 + log_2pi, 1e-6);
}

// The hand-written gradient of the Gaussian objective against LibTorch autograd of the same
// objective written with tensors (reference_loss), on a batch where some ratios fall outside
// the clip range.
TEST(PpoGaussian, LossGradientMatchesAutograd) {
  torch::manual_seed(3);
  const int64_t B = 6, D = 3, H = 2;
  PpoConfig config;
  config.entropy_coef = 0.05;
  const torch::Tensor means = torch::randn({B, D}).requires_grad_(true);
  const torch::Tensor log_std = (0.3 * torch::randn({D})).requires_grad_(true);
  const torch::Tensor values = torch::randn({B, H}).requires_grad_(true);
  const torch::Tensor actions = means.detach() + torch::randn({B, D});
  const torch::Tensor advantages = torch::randn({B});
  const torch::Tensor returns = torch::randn({B, H}), old_values = values.detach() + 0.3 * torch::randn({B, H});
  const torch::Tensor old_log_probs =
      (gaussian_log_prob(means, log_std, actions) + 0.4 * torch::randn({B})).detach();
  const Minibatch ref{torch::zeros({B}, torch::kInt64), old_log_probs, advantages, returns, old_values};
  const LossTerms terms = ppo_gaussian_loss(means, log_std, values, actions, ref, config);
  terms.total.backward();
  const torch::Tensor ratio = (gaussian_log_prob(means, log_std, actions) - old_log_probs).exp();
  const double clipped = (((ratio - 1).abs() > config.clip).to(torch::kFloat64).mean()).item<double>();
  ASSERT_GT(clipped, 0.0);  // the clip is exercised
  ASSERT_LT(clipped, 1.0);

  auto vec = [](const torch::Tensor& t) {
    const torch::Tensor c = t.detach().contiguous();
    return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  };
  const auto mu = vec(means), ls = vec(log_std), v = vec(values), a = vec(actions);
  const auto old_lp = vec(old_log_probs), adv = vec(advantages), ret = vec(returns), ov = vec(old_values);
  MinibatchArrays batch;
  batch.continuous_actions = a.data();
  batch.old_log_probs = old_lp.data();
  batch.advantages = adv.data();
  batch.returns = ret.data();
  batch.old_values = ov.data();
  batch.size = B;
  std::vector<float> d_means(B * D), d_log_std(D, 0.0f), d_values(B * H);
  const LossStats stats = ppo_gaussian_loss_gradient(mu.data(), ls.data(), D, v.data(), H, batch, config,
                                                     d_means.data(), d_log_std.data(), d_values.data());
  EXPECT_NEAR(stats.policy, terms.policy.item<double>(), 1e-5);
  EXPECT_NEAR(stats.entropy, terms.entropy.item<double>(), 1e-5);
  EXPECT_NEAR(stats.value, terms.value.item<double>(), 1e-5);
  EXPECT_NEAR(stats.approx_kl, terms.approx_kl.item<double>(), 1e-5);
  EXPECT_NEAR(stats.clip_fraction, clipped, 1e-9);
  const auto g_mu = vec(means.grad()), g_ls = vec(log_std.grad()), g_v = vec(values.grad());
  for (int64_t k = 0; k < B * D; ++k) EXPECT_NEAR(d_means[k], g_mu[k], 1e-5) << "mean " << k;
  for (int64_t j = 0; j < D; ++j) EXPECT_NEAR(d_log_std[j], g_ls[j], 1e-5) << "log_std " << j;
  for (int64_t k = 0; k < B * H; ++k) EXPECT_NEAR(d_values[k], g_v[k], 1e-5) << "value " << k;
}

}  // namespace
}  // namespace gammarl::ppo
