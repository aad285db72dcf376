#include "gammarl/envs/classic/cartpole.hpp"

#include <gtest/gtest.h>

#include "trace.hpp"

namespace gammarl::classic {
namespace {

// Step for step against Gymnasium 1.0.0: each step starts from the row's (float32)
// observation, so the next observation agrees to about 1e-5 (the trace's README).
TEST(CartPole, MatchesTheGymnasiumTrace) {
  const auto rows = testing::read_trace("cartpole_v1_trace.csv");
  ASSERT_EQ(rows.size(), 569u);
  CartPole env;
  std::vector<float> obs(4);
  int episodes = 0, truncations = 0, terminations = 0;
  for (const auto& row : rows) {
    if (row["t"] == 0) {
      env.reset(static_cast<uint64_t>(row["episode"]), obs);
      ++episodes;
    }
    env.set_state({row["x"], row["x_dot"], row["theta"], row["theta_dot"]});
    const StepResult result = env.step(Action::discrete(static_cast<int64_t>(row["action"])), obs);
    const char* names[] = {"next_x", "next_x_dot", "next_theta", "next_theta_dot"};
    for (size_t i = 0; i < 4; ++i)
      ASSERT_NEAR(obs[i], row[names[i]], 2e-5)
          << names[i] << " at episode " << row["episode"] << " t " << row["t"];
    ASSERT_EQ(result.reward, row["reward"]);
    ASSERT_EQ(result.terminated, row["terminated"] == 1)
        << "episode " << row["episode"] << " t " << row["t"];
    ASSERT_EQ(result.truncated, row["truncated"] == 1)
        << "episode " << row["episode"] << " t " << row["t"];
    terminations += result.terminated;
    truncations += result.truncated;
  }
  EXPECT_EQ(episodes, 6);
  EXPECT_EQ(terminations, 5);
  EXPECT_EQ(truncations, 1);  // the balancing episode, at step 500
}

TEST(CartPole, ResetStateIsUniformInPlusMinus005) {
  CartPole env;
  std::vector<float> obs(4);
  for (uint64_t seed = 0; seed < 200; ++seed) {
    env.reset(seed, obs);
    for (float v : obs) ASSERT_LE(std::abs(v), 0.05f);
  }
}

}  // namespace
}  // namespace gammarl::classic
