#include "gammarl/algos/sac/targets.hpp"

#include <gtest/gtest.h>

namespace gammarl::sac {
namespace {

// Two transitions, two heads (gamma_lo 0.9, gamma_hi 0.99), alpha 0.2; the second transition
// ends its episode (terminated), so its targets are the reward alone.
TEST(SacTargets, SoftTdTargetsOnAHandMadeBatch) {
  const std::vector<float> rewards{1.0f, -0.5f}, terminated{0.0f, 1.0f};
  const std::vector<float> min_next_q{2.0f, 3.0f, 4.0f, 5.0f};  // (B x H)
  const std::vector<float> next_log_prob{0.5f, -1.0f};
  const std::vector<double> gammas{0.9, 0.99};
  std::vector<float> y(4);
  soft_td_targets(rewards, terminated, min_next_q, next_log_prob, 0.2, gammas, y);
  // y = r + gamma (1 - d) (Q' - alpha log pi'): 1 + 0.9 (2 - 0.1), 1 + 0.99 (3 - 0.1).
  EXPECT_NEAR(y[0], 2.71, 1e-6);
  EXPECT_NEAR(y[1], 3.871, 1e-6);
  EXPECT_NEAR(y[2], -0.5, 1e-6);
  EXPECT_NEAR(y[3], -0.5, 1e-6);
}

// A truncated transition is stored with terminated = 0, so it bootstraps like any other.
TEST(SacTargets, TruncationBootstraps) {
  const std::vector<float> rewards{0.0f}, terminated{0.0f}, min_next_q{10.0f}, log_prob{0.0f};
  const std::vector<double> gammas{0.5};
  std::vector<float> y(1);
  soft_td_targets(rewards, terminated, min_next_q, log_prob, 0.1, gammas, y);
  EXPECT_NEAR(y[0], 5.0, 1e-6);
}

// A(g) = mean_b [Q(s, a) - (Q(s, a_pi) - alpha log pi(a_pi|s))] per head:
// row 0: 1 - (0.5 - 0.1) = 0.6 and 2 - (1 - 0.1) = 1.1; row 1: 3 - (2 + 0.2) = 0.8 and
// 4 - (5 + 0.2) = -1.2; means 0.7 and -0.05.
TEST(SacTargets, BatchMeanAdvantagePerDiscount) {
  const std::vector<float> q_taken{1.0f, 2.0f, 3.0f, 4.0f}, q_pi{0.5f, 1.0f, 2.0f, 5.0f};
  const std::vector<float> log_prob{0.5f, -1.0f};
  const std::vector<double> a = soft_advantages(q_taken, q_pi, log_prob, 0.2, 2);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_NEAR(a[0], 0.7, 1e-6);
  EXPECT_NEAR(a[1], -0.05, 1e-6);
}

TEST(SacTargets, RejectsInconsistentSizes) {
  std::vector<float> y(2);
  const std::vector<double> gammas{0.9};
  EXPECT_THROW(
      soft_td_targets(std::vector<float>{1.0f}, std::vector<float>{0.0f},
                      std::vector<float>{1.0f, 2.0f}, std::vector<float>{0.0f}, 0.1, gammas, y),
      std::invalid_argument);
  EXPECT_THROW(soft_advantages(std::vector<float>{1.0f}, std::vector<float>{1.0f, 2.0f},
                               std::vector<float>{0.0f}, 0.1, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace gammarl::sac
