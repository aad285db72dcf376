#include "gammarl/nn/categorical.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gammarl::nn {
namespace {

// Logits log(1), log(2), log(3): probabilities 1/6, 2/6, 3/6.
torch::Tensor logits_123() {
  return torch::tensor({0.0, std::log(2.0), std::log(3.0)}, torch::kFloat32).unsqueeze(0);
}

TEST(Categorical, LogProbAndEntropyMatchTheAnalyticValues) {
  const torch::Tensor logits = logits_123().repeat({3, 1});
  const torch::Tensor actions = torch::tensor({0, 1, 2}, torch::kInt64);
  const torch::Tensor lp = categorical_log_prob(logits, actions);
  EXPECT_NEAR(lp[0].item<double>(), std::log(1.0 / 6), 1e-6);
  EXPECT_NEAR(lp[1].item<double>(), std::log(2.0 / 6), 1e-6);
  EXPECT_NEAR(lp[2].item<double>(), std::log(3.0 / 6), 1e-6);
  const double h =
      -(1.0 / 6 * std::log(1.0 / 6) + 2.0 / 6 * std::log(2.0 / 6) + 3.0 / 6 * std::log(3.0 / 6));
  EXPECT_NEAR(categorical_entropy(logits)[1].item<double>(), h, 1e-6);
  // Adding a constant to every logit changes nothing.
  EXPECT_NEAR(categorical_log_prob(logits + 5, actions)[2].item<double>(), std::log(0.5), 1e-6);
}

TEST(Categorical, SamplesFollowTheProbabilitiesAndLogProbsAreReturned) {
  const int n = 60000;
  const torch::Tensor logits = logits_123().repeat({n, 1});
  std::vector<int64_t> actions(n);
  std::vector<float> log_probs(n);
  Rng rng(3);
  categorical_sample(logits, rng, actions, log_probs);
  int counts[3] = {};
  for (int i = 0; i < n; ++i) {
    ++counts[actions[i]];
    ASSERT_NEAR(log_probs[i], std::log((actions[i] + 1) / 6.0), 1e-6);
  }
  double chi2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double expected = n * (a + 1) / 6.0;
    chi2 += (counts[a] - expected) * (counts[a] - expected) / expected;
  }
  EXPECT_LT(chi2, 13.8);  // 2 degrees of freedom, p = 0.001
}

TEST(Categorical, GreedyTakesTheMostLikelyAction) {
  std::vector<int64_t> actions(1);
  std::vector<float> log_probs(1);
  Rng rng(0);
  categorical_sample(logits_123(), rng, actions, log_probs, true);
  EXPECT_EQ(actions[0], 2);
}

}  // namespace
}  // namespace gammarl::nn
