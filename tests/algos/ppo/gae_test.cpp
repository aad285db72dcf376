#include "gammarl/algos/ppo/gae.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace gammarl::ppo {
namespace {

struct Case {
  std::vector<float> rewards, values, next_values;
  std::vector<uint8_t> terminated, ended;
};

// One env, 3 steps, no episode end: hand-computed for gamma 0.9, lambda 0.8.
//   V = [1, 2, 3], V(s_3) = 4, r = [1, 1, 1]
//   delta = [1 + 1.8 - 1, 1 + 2.7 - 2, 1 + 3.6 - 3] = [1.8, 1.7, 1.6]
//   A_2 = 1.6; A_1 = 1.7 + 0.72 * 1.6 = 2.852; A_0 = 1.8 + 0.72 * 2.852 = 3.85344
TEST(Gae, HandComputedWithoutEpisodeEnds) {
  Case c{{1, 1, 1}, {1, 2, 3}, {2, 3, 4}, {0, 0, 0}, {0, 0, 0}};
  std::vector<float> adv(3), ret(3);
  const double td = compute_gae({3, 1, c.rewards, c.values, c.next_values, c.terminated, c.ended},
                                0.9, 0.8, adv, ret);
  EXPECT_NEAR(adv[2], 1.6, 1e-6);
  EXPECT_NEAR(adv[1], 2.852, 1e-6);
  EXPECT_NEAR(adv[0], 3.85344, 1e-6);
  EXPECT_NEAR(ret[0], 4.85344, 1e-6);
  EXPECT_NEAR(td, (1.8 * 1.8 + 1.7 * 1.7 + 1.6 * 1.6) / 3, 1e-6);
}

// Termination at t = 1: no bootstrap there, and no advantage flows back across it.
//   delta_1 = r_1 - V_1 = 1 - 2 = -1 (V(s_2) ignored); A_1 = -1
//   t = 2 starts a new episode: delta_2 = 1 + 0.9 * 4 - 3 = 1.6, A_2 = 1.6
//   A_0 = 1.8 + 0.72 * (-1) = 1.08
TEST(Gae, TerminationCutsBootstrapAndTrace) {
  Case c{{1, 1, 1}, {1, 2, 3}, {2, 99, 4}, {0, 1, 0}, {0, 1, 0}};
  std::vector<float> adv(3), ret(3);
  compute_gae({3, 1, c.rewards, c.values, c.next_values, c.terminated, c.ended}, 0.9, 0.8, adv,
              ret);
  EXPECT_NEAR(adv[1], -1.0, 1e-6);
  EXPECT_NEAR(adv[2], 1.6, 1e-6);
  EXPECT_NEAR(adv[0], 1.08, 1e-6);
}

// Truncation at t = 1: bootstrap from V(final observation) = 5, but no trace across.
//   delta_1 = 1 + 0.9 * 5 - 2 = 3.5; A_1 = 3.5;  A_0 = 1.8 + 0.72 * 3.5 = 4.32
TEST(Gae, TruncationBootstrapsFromTheFinalObservation) {
  Case c{{1, 1, 1}, {1, 2, 3}, {2, 5, 4}, {0, 0, 0}, {0, 1, 0}};
  std::vector<float> adv(3), ret(3);
  compute_gae({3, 1, c.rewards, c.values, c.next_values, c.terminated, c.ended}, 0.9, 0.8, adv,
              ret);
  EXPECT_NEAR(adv[1], 3.5, 1e-6);
  EXPECT_NEAR(adv[0], 4.32, 1e-6);
}

// lambda = 1 gives discounted return minus value; lambda = 0 gives the one-step TD error.
TEST(Gae, LambdaExtremesAndSeveralGammas) {
  Case c{{1, 2, 3}, {0.5f, 0.25f, 0.125f}, {0.25f, 0.125f, 2}, {0, 0, 0}, {0, 0, 0}};
  for (double gamma : {0.0, 0.5, 0.99}) {
    std::vector<float> adv(3), ret(3);
    compute_gae({3, 1, c.rewards, c.values, c.next_values, c.terminated, c.ended}, gamma, 1.0, adv,
                ret);
    const double mc0 = 1 + gamma * 2 + gamma * gamma * 3 + gamma * gamma * gamma * 2;
    EXPECT_NEAR(ret[0], mc0, 1e-5) << gamma;
    EXPECT_NEAR(adv[0], mc0 - 0.5, 1e-5) << gamma;
    compute_gae({3, 1, c.rewards, c.values, c.next_values, c.terminated, c.ended}, gamma, 0.0, adv,
                ret);
    EXPECT_NEAR(adv[1], 2 + gamma * 0.125 - 0.25, 1e-6) << gamma;
  }
}

// Two envs interleaved time-major: each column is computed on its own.
TEST(Gae, EnvironmentsAreIndependent) {
  // env 0: r = 1, 1; env 1: r = 0, 10 with termination at t = 0.
  std::vector<float> rewards{1, 0, 1, 10}, values{0, 0, 0, 0}, next_values{0, 7, 0, 0};
  std::vector<uint8_t> terminated{0, 1, 0, 0}, ended{0, 1, 0, 0};
  std::vector<float> adv(4), ret(4);
  compute_gae({2, 2, rewards, values, next_values, terminated, ended}, 0.5, 1.0, adv, ret);
  EXPECT_NEAR(adv[0], 1 + 0.5 * 1, 1e-6);  // env 0, t 0
  EXPECT_NEAR(adv[1], 0, 1e-6);            // env 1, t 0: terminal, ignores next value 7
  EXPECT_NEAR(adv[3], 10, 1e-6);           // env 1, t 1
}

TEST(Gae, RejectsMismatchedSizes) {
  std::vector<float> r(3), v(2);
  std::vector<uint8_t> d(3);
  std::vector<float> adv(3), ret(3);
  EXPECT_THROW(compute_gae({3, 1, r, v, r, d, d}, 0.9, 0.9, adv, ret), std::invalid_argument);
}

}  // namespace
}  // namespace gammarl::ppo
