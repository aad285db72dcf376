#include "gammarl/experiments/aggregate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gammarl::experiments {
namespace {

TEST(Aggregate, MeanAndIntervalByHand) {
  // {1, 2, 3, 4}: mean 2.5, sample std sqrt(5/3) = 1.2910, t(3) = 3.182,
  // half-width 3.182 x 1.2910 / 2 = 2.0540.
  const std::vector<double> v{1, 2, 3, 4};
  const MeanInterval m = mean_interval(v);
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std, 1.290994, 1e-6);
  EXPECT_NEAR(m.lo, 2.5 - 2.053972, 1e-5);
  EXPECT_NEAR(m.hi, 2.5 + 2.053972, 1e-5);
  const MeanInterval one = mean_interval(std::vector<double>{5});
  EXPECT_DOUBLE_EQ(one.mean, 5);
  EXPECT_DOUBLE_EQ(one.lo, 5);
  EXPECT_DOUBLE_EQ(one.hi, 5);
  EXPECT_EQ(mean_interval(std::vector<double>{}).n, 0);
}

TEST(Aggregate, StudentQuantiles) {
  EXPECT_DOUBLE_EQ(t_quantile_975(1), 12.706);
  EXPECT_DOUBLE_EQ(t_quantile_975(4), 2.776);
  EXPECT_DOUBLE_EQ(t_quantile_975(30), 2.042);
  EXPECT_DOUBLE_EQ(t_quantile_975(100), 1.96);
  EXPECT_THROW(t_quantile_975(0), std::invalid_argument);
}

TEST(Aggregate, TrailingMovingAverageByHand) {
  const std::vector<double> v{1, 2, 3, 4, 5};
  EXPECT_EQ(moving_average(v, 1), v);
  EXPECT_EQ(moving_average(v, 2), (std::vector<double>{1, 1.5, 2.5, 3.5, 4.5}));
  EXPECT_EQ(moving_average(v, 3), (std::vector<double>{1, 1.5, 2, 3, 4}));
  EXPECT_EQ(moving_average(v, 10), (std::vector<double>{1, 1.5, 2, 2.5, 3}));
  EXPECT_THROW(moving_average(v, 0), std::invalid_argument);
}

TEST(Aggregate, FinalValueIsTheMeanOfTheLastTenth) {
  std::vector<double> v;
  for (int i = 1; i <= 10; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(final_value(v, 0.1), 10);
  EXPECT_DOUBLE_EQ(final_value(v, 0.3), 9);
  EXPECT_DOUBLE_EQ(final_value(std::vector<double>{1, 2, 3}, 0.1), 3);  // at least one value
  EXPECT_DOUBLE_EQ(final_value(std::vector<double>{}, 0.1), 0);
}

}  // namespace
}  // namespace gammarl::experiments
