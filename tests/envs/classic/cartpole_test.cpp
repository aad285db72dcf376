#include "gammarl/envs/classic/cartpole.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gammarl/core/registry.hpp"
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

// The options at their defaults, given or not, are Gymnasium's CartPole: the same stream of
// random numbers (noise draws are made only when asked for) and the same trajectory.
TEST(CartPole, DefaultOptionsGiveGymnasiumsTrajectory) {
  CartPole reference;
  auto defaulted = EnvRegistry::builtin().make("CartPole-v1");
  auto explicit_defaults = EnvRegistry::builtin().make(
      "CartPole-v1",
      {{"tau", "0.02"}, {"force_noise", "0"}, {"action_noise", "0"}, {"max_steps", "500"}});
  std::vector<float> a(4), b(4), c(4);
  reference.reset(5, a);
  defaulted->reset(5, b);
  explicit_defaults->reset(5, c);
  for (int t = 0; t < 40; ++t) {
    const Action action = Action::discrete(t % 3 == 0 ? 0 : 1);
    const StepResult ra = reference.step(action, a);
    defaulted->step(action, b);
    explicit_defaults->step(action, c);
    ASSERT_EQ(a, b) << "step " << t;
    ASSERT_EQ(a, c) << "step " << t;
    if (ra.terminated) break;
  }
  // The next episode's start continues the stream: equal only if no draw was made in between.
  reference.reset(std::nullopt, a);
  defaulted->reset(std::nullopt, b);
  explicit_defaults->reset(std::nullopt, c);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

// From rest, upright: x_acc = 9.7561 m/s^2 and theta_acc = -14.6341 rad/s^2 for a push of
// +10 N (by hand from Gymnasium's equations), each taken for `tau` seconds.
TEST(CartPole, TauIsTheEulerStep) {
  CartPole env(CartPoleConfig{.tau = 0.04});
  std::vector<float> obs(4);
  env.reset(1, obs);
  env.set_state({0, 0, 0, 0});
  env.step(Action::discrete(1), obs);
  EXPECT_NEAR(env.state()[0], 0.0, 1e-12);
  EXPECT_NEAR(env.state()[1], 0.04 * 9.756098, 1e-5);
  EXPECT_NEAR(env.state()[2], 0.0, 1e-12);
  EXPECT_NEAR(env.state()[3], 0.04 * -14.634146, 1e-5);
}

// x_dot after one step from rest is tau x 0.97561 x force, so its spread is the force's.
TEST(CartPole, ForceNoiseHasItsStandardDeviation) {
  CartPole env(CartPoleConfig{.force_noise = 0.5, .max_steps = 1 << 30});
  std::vector<float> obs(4);
  env.reset(2, obs);
  const int n = 20000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    env.set_state({0, 0, 0, 0});
    env.step(Action::discrete(1), obs);
    const double force = env.state()[1] / (0.02 * 0.97560976);
    sum += force;
    sum_sq += force * force;
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 10.0, 0.15);  // sd of the mean 0.035
  EXPECT_NEAR(sd, 5.0, 0.15);     // 0.5 x 10 N
}

TEST(CartPole, ActionNoiseOnePushesEitherWayAtRandom) {
  CartPole env(CartPoleConfig{.action_noise = 1.0, .max_steps = 1 << 30});
  std::vector<float> obs(4);
  env.reset(3, obs);
  int right = 0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    env.set_state({0, 0, 0, 0});
    env.step(Action::discrete(0), obs);  // always "left": half go right
    right += env.state()[1] > 0;
  }
  EXPECT_NEAR(right / static_cast<double>(n), 0.5, 0.02);
}

TEST(CartPole, MaxStepsTruncates) {
  CartPole env(CartPoleConfig{.max_steps = 3});
  std::vector<float> obs(4);
  env.reset(4, obs);
  for (int t = 1; t <= 3; ++t) {
    env.set_state({0, 0, 0, 0});  // never falls
    EXPECT_EQ(env.step(Action::discrete(t % 2), obs).truncated, t == 3);
  }
}

}  // namespace
}  // namespace gammarl::classic
