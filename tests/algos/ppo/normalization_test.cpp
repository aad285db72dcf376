#include "gammarl/algos/ppo/normalization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gammarl::ppo {
namespace {

// Gymnasium's RunningMeanStd by hand: from count 1e-4, mean 0, var 1, one batch of 1, 2, 3
// (mean 2, population variance 2/3): count 3.0001, mean 2 * 3 / 3.0001, and
// var = (1 * 1e-4 + (2/3) * 3 + 4 * 1e-4 * 3 / 3.0001) / 3.0001.
TEST(RunningMoments, ChansFormulaByHand) {
  RunningMoments m(1);
  const float batch[] = {1, 2, 3};
  m.update(batch, 3, dist::solo_process());
  EXPECT_DOUBLE_EQ(m.count(), 3.0001);
  EXPECT_NEAR(m.mean()[0], 6.0 / 3.0001, 1e-12);
  EXPECT_NEAR(m.var()[0], (1e-4 + 2.0 + 4 * 1e-4 * 3 / 3.0001) / 3.0001, 1e-12);
  // Two batches equal one batch of both (the parallel formula is exact).
  RunningMoments a(2), b(2);
  const float x[] = {1, 10, 2, 20, 3, 30, 4, 40};
  a.update(x, 2, dist::solo_process());
  a.update(x + 4, 2, dist::solo_process());
  b.update(x, 4, dist::solo_process());
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(a.mean()[j], b.mean()[j], 1e-9);
    EXPECT_NEAR(a.var()[j], b.var()[j], 1e-9);
  }
  RunningMoments c(2);
  c.set_state(a.state());
  EXPECT_EQ(c.state(), a.state());
  EXPECT_THROW(c.set_state(std::vector<double>(4)), std::invalid_argument);
}

TEST(Normalizer, ObservationsAndRewardsByHand) {
  Normalizer n(true, true, 1, 2, 10.0, 10.0);
  std::vector<float> obs{1.0f, 3.0f};  // mean -> 4 / 2.0001, var from 1 and 3
  n.observe_and_normalize(obs, 2, dist::solo_process());
  RunningMoments expected(1);
  const float raw[] = {1.0f, 3.0f};
  expected.update(raw, 2, dist::solo_process());
  const double sd = std::sqrt(expected.var()[0] + 1e-8);
  EXPECT_NEAR(obs[0], (1.0 - expected.mean()[0]) / sd, 1e-6);
  EXPECT_NEAR(obs[1], (3.0 - expected.mean()[0]) / sd, 1e-6);
  // Rewards: returns G = r at the first step, G = gamma G + r after; the scale is the running
  // std of the returns; an ended episode resets its G.
  std::vector<float> r{2.0f, -2.0f};
  const std::vector<uint8_t> ended{0, 1};
  n.scale_rewards(r, ended, 0.5, dist::solo_process());
  RunningMoments g(1);
  const float g1[] = {2.0f, -2.0f};
  g.update(g1, 2, dist::solo_process());
  EXPECT_NEAR(r[0], 2.0 / std::sqrt(g.var()[0] + 1e-8), 1e-5);
  std::vector<float> r2{1.0f, 1.0f};
  const std::vector<uint8_t> none{0, 0};
  n.scale_rewards(r2, none, 0.5, dist::solo_process());
  const float g2[] = {0.5f * 2.0f + 1.0f, 1.0f};  // env 1 started over
  g.update(g2, 2, dist::solo_process());
  EXPECT_NEAR(r2[0], 1.0 / std::sqrt(g.var()[0] + 1e-8), 1e-5);
  // Clipping, and the state round trip.
  std::vector<float> far{1e6f, -1e6f};
  n.normalize(far);
  EXPECT_EQ(far[0], 10.0f);
  EXPECT_EQ(far[1], -10.0f);
  Normalizer copy(true, true, 1, 2, 10.0, 10.0);
  copy.set_state(n.state());
  EXPECT_EQ(copy.state(), n.state());
}

}  // namespace
}  // namespace gammarl::ppo
