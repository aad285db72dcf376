#include "reference_loss.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace gammarl::ppo
