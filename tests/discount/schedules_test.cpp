#include <gtest/gtest.h>

#include "gammarl/core/error.hpp"
#include "gammarl/discount/adaptive.hpp"
#include "gammarl/discount/fixed.hpp"
#include "gammarl/discount/progressive.hpp"

namespace gammarl::discount {
namespace {

UpdateStats stats(double a_lo, double a_hi, double td, int64_t steps = 0) {
  return {steps, a_lo, a_hi, td};
}

TEST(FixedSchedule, NeverMoves) {
  FixedSchedule s(0.75);
  s.observe(stats(1, 100, 3));
  EXPECT_EQ(s.gamma(), 0.75);
  EXPECT_TRUE(s.frozen());
  EXPECT_EQ(s.gammas(), std::vector<double>{0.75});
}

TEST(ProgressiveSchedule, RisesOncePerEpochToTheCap) {
  ProgressiveSchedule s(0.9, 0.98, 0.99, 1000, 1.0);
  s.observe(stats(0, 0, 0, 999));
  EXPECT_DOUBLE_EQ(s.gamma(), 0.9);
  s.observe(stats(0, 0, 0, 1000));
  EXPECT_DOUBLE_EQ(s.gamma(), 1 - 0.1 * 0.98);  // 0.902
  s.observe(stats(0, 0, 0, 3500));              // epochs 2 and 3 end inside this update
  EXPECT_DOUBLE_EQ(s.gamma(), 1 - 0.1 * 0.98 * 0.98 * 0.98);
  EXPECT_FALSE(s.frozen());
  s.observe(stats(0, 0, 0, 1000 * 200));  // 0.1 * 0.98^n < 0.01 after 114 epochs
  EXPECT_DOUBLE_EQ(s.gamma(), 0.99);
  EXPECT_TRUE(s.frozen());
}

TEST(ProgressiveSchedule, OptionalLearningRateDecay) {
  ProgressiveSchedule s(0.9, 0.98, 0.99, 10, 0.5);
  s.observe(stats(0, 0, 0, 25));
  EXPECT_DOUBLE_EQ(s.learning_rate_scale(), 0.25);
}

// Hand-computed: c = 0.01, gamma_lo = 0.5, gamma_hi = 0.99.
TEST(AdaptiveSchedule, BothBranchesScaledBySigma) {
  AdaptiveSchedule s(0.5, 0.99, 0.01, false);
  EXPECT_EQ(s.gammas(), (std::vector<double>{0.5, 0.99}));
  s.observe(stats(1, 2, 4));  // A_lo < A_hi, sigma_1 = 1: gamma_lo + 0.01
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  EXPECT_DOUBLE_EQ(s.sigma(), 1.0);
  s.observe(stats(3, 1, 2));  // sigma = 1 + |4 - 2| / 2 = 2; A_lo > A_hi: gamma_hi - 0.005
  EXPECT_DOUBLE_EQ(s.sigma(), 2.0);
  EXPECT_DOUBLE_EQ(s.gamma_hi(), 0.985);
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  s.observe(stats(1, 1, 2));  // equal advantages: no change; sigma = 1
  EXPECT_DOUBLE_EQ(s.sigma(), 1.0);
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  EXPECT_DOUBLE_EQ(s.gamma_hi(), 0.985);
  s.observe(stats(0, 1, 1));  // sigma = 1 + |2 - 1| / 1 = 2: gamma_lo + 0.005
  EXPECT_DOUBLE_EQ(s.gamma(), 0.515);
  EXPECT_FALSE(s.frozen());
}

TEST(AdaptiveSchedule, FreezesWhenTheBoundsMeetFromBelow) {
  AdaptiveSchedule s(0.5, 0.515, 0.01, false);
  s.observe(stats(0, 1, 1));
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  s.observe(stats(0, 1, 1));  // 0.52 >= 0.515: clamp to gamma_hi and freeze
  EXPECT_TRUE(s.frozen());
  EXPECT_DOUBLE_EQ(s.gamma(), 0.515);
  s.observe(stats(0, 100, 1));
  EXPECT_DOUBLE_EQ(s.gamma(), 0.515);
}

TEST(AdaptiveSchedule, FreezesWhenTheBoundsMeetFromAbove) {
  AdaptiveSchedule s(0.9, 0.905, 0.01, false);
  s.observe(stats(2, 1, 1));  // gamma_hi 0.895 < gamma_lo: gamma = 0.895
  EXPECT_TRUE(s.frozen());
  EXPECT_DOUBLE_EQ(s.gamma(), 0.895);
}

TEST(AdaptiveSchedule, HorizonNormalisedComparisonCanFlipTheBranch) {
  AdaptiveSchedule raw(0.5, 0.9, 0.01, false), scaled(0.5, 0.9, 0.01, true);
  raw.observe(stats(1, 4, 1));     // 1 < 4: gamma_lo rises
  scaled.observe(stats(1, 4, 1));  // 0.5 * 1 > 0.1 * 4: gamma_hi falls
  EXPECT_DOUBLE_EQ(raw.gamma(), 0.51);
  EXPECT_DOUBLE_EQ(scaled.gamma(), 0.5);
  EXPECT_DOUBLE_EQ(scaled.gamma_hi(), 0.89);
}

TEST(Schedules, StateRoundTripContinuesIdentically) {
  for (const char* kind : {"fixed", "progressive", "adaptive"}) {
    ScheduleConfig config;
    config.kind = kind;
    config.epoch_steps = 10;
    auto a = make_schedule(config);
    auto b = make_schedule(config);
    for (int k = 1; k <= 5; ++k) a->observe(stats(k % 2, 1, 1.0 + k, 10 * k));
    b->load_state(a->state());
    for (int k = 6; k <= 12; ++k) {
      a->observe(stats(k % 3, 1, 1.0 / k, 10 * k));
      b->observe(stats(k % 3, 1, 1.0 / k, 10 * k));
      ASSERT_EQ(a->gamma(), b->gamma()) << kind;
      ASSERT_EQ(a->log_values(), b->log_values()) << kind;
    }
  }
}

TEST(Schedules, BadConfigNamesTheField) {
  ScheduleConfig config;
  config.kind = "adaptve";
  EXPECT_THROW(make_schedule(config), UsageError);
  config.kind = "fixed";
  config.gamma = 1.0;
  try {
    make_schedule(config);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "discount.gamma = 1 is invalid: expected a discount in [0, 1)");
  }
}

}  // namespace
}  // namespace gammarl::discount
