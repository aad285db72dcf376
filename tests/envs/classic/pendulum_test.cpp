#include "gammarl/envs/classic/pendulum.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "trace.hpp"

namespace gammarl::classic {
namespace {

// Step for step against Gymnasium 1.0.0 from the row's float64 state: next state and reward
// to about 1e-6. Actions in the trace reach +-2.5, so torque clipping is exercised.
TEST(Pendulum, MatchesTheGymnasiumTrace) {
  const auto rows = testing::read_trace("pendulum_v1_trace.csv");
  ASSERT_EQ(rows.size(), 600u);
  Pendulum env;
  std::vector<float> obs(3);
  int truncations = 0, clipped = 0;
  for (const auto& row : rows) {
    if (row["t"] == 0) env.reset(static_cast<uint64_t>(row["episode"]), obs);
    env.set_state(row["theta"], row["theta_dot"]);
    const float torque = static_cast<float>(row["action"]);
    clipped += std::abs(torque) > 2.0f;
    const StepResult result = env.step(Action::continuous({&torque, 1}), obs);
    const std::string at =
        " at episode " + std::to_string(row["episode"]) + " t " + std::to_string(row["t"]);
    ASSERT_NEAR(env.theta(), row["next_theta"], 1e-6) << at;
    ASSERT_NEAR(env.theta_dot(), row["next_theta_dot"], 1e-6) << at;
    ASSERT_NEAR(obs[0], row["next_obs_cos"], 1e-6) << at;
    ASSERT_NEAR(obs[1], row["next_obs_sin"], 1e-6) << at;
    ASSERT_NEAR(obs[2], row["next_obs_thdot"], 1e-6) << at;
    ASSERT_NEAR(result.reward, row["reward"], 1e-6) << at;
    ASSERT_EQ(result.terminated, row["terminated"] == 1) << at;
    ASSERT_EQ(result.truncated, row["truncated"] == 1) << at;
    truncations += result.truncated;
  }
  EXPECT_EQ(truncations, 3);
  EXPECT_GT(clipped, 0);
}

TEST(Pendulum, AngleIsNormalisedInTheCost) {
  Pendulum env;
  std::vector<float> obs(3);
  const float zero = 0.0f;
  env.reset(0, obs);
  env.set_state(2 * std::numbers::pi, 0.0);  // upright, one turn around: no angle cost
  EXPECT_NEAR(env.step(Action::continuous({&zero, 1}), obs).reward, 0.0, 1e-12);
  env.set_state(std::numbers::pi, 0.0);  // hanging down: the largest angle cost
  EXPECT_NEAR(env.step(Action::continuous({&zero, 1}), obs).reward,
              -std::numbers::pi * std::numbers::pi, 1e-9);
}

}  // namespace
}  // namespace gammarl::classic
