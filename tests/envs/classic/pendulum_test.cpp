#include "gammarl/envs/classic/pendulum.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include <cmath>

#include "gammarl/core/registry.hpp"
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

// The options at their defaults, given or not, are Gymnasium's Pendulum.
TEST(Pendulum, DefaultOptionsGiveGymnasiumsTrajectory) {
  Pendulum reference;
  auto defaulted = EnvRegistry::builtin().make(
      "Pendulum-v1", {{"dt", "0.05"}, {"max_torque", "2"}, {"torque_noise", "0"}, {"max_steps", "200"}});
  EXPECT_EQ(defaulted->action_space().high()[0], reference.action_space().high()[0]);
  std::vector<float> a(3), b(3);
  reference.reset(9, a);
  defaulted->reset(9, b);
  for (int t = 0; t < 50; ++t) {
    const float torque = static_cast<float>(std::sin(t)) * 2.5f;
    const StepResult ra = reference.step(Action::continuous({&torque, 1}), a);
    const StepResult rb = defaulted->step(Action::continuous({&torque, 1}), b);
    ASSERT_EQ(a, b) << "step " << t;
    ASSERT_EQ(ra.reward, rb.reward) << "step " << t;
  }
  // The next episode's start continues the stream: equal only if no draw was made in between.
  reference.reset(std::nullopt, a);
  defaulted->reset(std::nullopt, b);
  EXPECT_EQ(a, b);
}

// Upright at rest, torque u for dt: theta_dot = 3 u dt (m = l = 1), theta = theta_dot dt; the
// action's bound is max_torque.
TEST(Pendulum, DtAndMaxTorqueByHand) {
  Pendulum env(PendulumConfig{.dt = 0.1, .max_torque = 8.0});
  EXPECT_EQ(env.action_space().high()[0], 8.0f);
  EXPECT_EQ(env.action_space().low()[0], -8.0f);
  std::vector<float> obs(3);
  env.reset(1, obs);
  env.set_state(0.0, 0.0);
  const float torque = 5.0f;
  const StepResult r = env.step(Action::continuous({&torque, 1}), obs);
  EXPECT_NEAR(env.theta_dot(), 1.5, 1e-12);
  EXPECT_NEAR(env.theta(), 0.15, 1e-12);
  EXPECT_NEAR(r.reward, -0.001 * 25, 1e-12);  // the cost is of the chosen torque
  const float too_much = 20.0f;
  env.set_state(0.0, 0.0);
  env.step(Action::continuous({&too_much, 1}), obs);
  EXPECT_NEAR(env.theta_dot(), 3 * 8.0 * 0.1, 1e-12);  // clipped at max_torque
}

TEST(Pendulum, TorqueNoiseHasItsStandardDeviation) {
  Pendulum env(PendulumConfig{.torque_noise = 0.5, .max_steps = 1 << 30});
  std::vector<float> obs(3);
  env.reset(2, obs);
  const int n = 20000;
  double sum = 0, sum_sq = 0;
  const float zero = 0.0f;
  for (int i = 0; i < n; ++i) {
    env.set_state(0.0, 0.0);
    env.step(Action::continuous({&zero, 1}), obs);
    const double applied = env.theta_dot() / (3 * 0.05);
    sum += applied;
    sum_sq += applied * applied;
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.015);
  EXPECT_NEAR(sd, 0.5, 0.015);
}

}  // namespace
}  // namespace gammarl::classic
