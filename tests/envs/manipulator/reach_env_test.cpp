#include "gammarl/envs/manipulator/reach_env.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"

namespace gammarl::manipulator {
namespace {

constexpr double kPi = std::numbers::pi;
const std::vector<double> kHorizontal{0, kPi / 2, 0, 0, 0, 0};  // collision-free, along +x

struct Fixture {
  ReachEnv env;
  std::vector<float> obs;
  std::vector<float> action = std::vector<float>(6, 0.0f);
  explicit Fixture(ReachConfig config)
      : env(config), obs(static_cast<size_t>(env.observation_space().size())) {
    env.reset(3, obs);
  }
  StepResult step() { return env.step(Action::continuous(action), obs); }
};

ReachConfig quiet(bool continuing = false) {
  ReachConfig c;
  c.continuing = continuing;
  c.noise_std = 0.0;
  c.max_steps = continuing ? 0 : 200;
  return c;
}

TEST(Reach, TransitionIsScaledActionPlusGaussianNoise) {
  ReachConfig c;
  c.noise_std = 0.01;
  c.goal_tolerance = 1e-4;
  Fixture f(c);
  const int n = 4000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    f.env.set_state(kHorizontal, {5, 5, 5});  // an unreachable goal: nothing else happens
    f.action.assign(6, 0.0f);
    f.action[0] = 0.5f;
    f.step();
    const double w = f.env.configuration()[0] - (0.0 + 0.05 * 0.5);  // q' - (q + c dq)
    sum += w;
    sum_sq += w * w;
    if (f.env.episode_over()) f.env.reset(std::nullopt, f.obs);
  }
  const double mean = sum / n, std = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std, 0.01, 0.001);
}

TEST(Reach, ActionsAreClippedToOneAndJointsToTheirLimits) {
  Fixture f(quiet());
  f.env.set_state({0, kPi / 2, 2.79, 0, 0, 0}, {5, 5, 5});
  f.action = {3.0f, 0, 1.0f, 0, 0, 0};  // 3 acts as 1
  f.step();
  EXPECT_NEAR(f.env.configuration()[0], 0.05, 1e-12);
  EXPECT_NEAR(f.env.configuration()[2], 2.8, 1e-12);  // elbow limit
}

TEST(Reach, ObservationLayout) {
  Fixture f(quiet());
  f.env.set_state(kHorizontal, {0.1, 0.2, 0.3});
  f.env.write_observation(f.obs);
  EXPECT_NEAR(f.obs[0], 0.0, 1e-6);                  // pan 0 is the middle of [-pi, pi]
  EXPECT_NEAR(f.obs[1], (kPi / 2) / 3.14159, 1e-5);  // normalised by the limits
  const auto ee = f.env.end_effector();
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(f.obs[6 + i], static_cast<float>(ee[i]));
    EXPECT_FLOAT_EQ(f.obs[12 + i], static_cast<float>(f.env.goal()[i] - ee[i]));
  }
  EXPECT_FLOAT_EQ(f.obs[9], 0.1f);
}

TEST(Reach, ReachingTheGoalEndsAnEpisodeWithARewardFromTheSet) {
  int fives = 0;
  const int trials = 400;
  for (int i = 0; i < trials; ++i) {
    Fixture f(quiet());
    f.env.reset(static_cast<uint64_t>(i), f.obs);
    f.env.set_state(kHorizontal, {0, 0, 0});
    const auto ee = f.env.end_effector();
    f.env.set_state(kHorizontal, {ee[0] - 0.01, ee[1], ee[2]});  // 1 cm away
    const StepResult r = f.step();
    ASSERT_TRUE(r.terminated);
    ASSERT_TRUE(r.reward == 1.0 || r.reward == 5.0) << r.reward;
    fives += r.reward == 5.0;
    std::vector<double> m(3);
    f.env.write_metrics(m);
    ASSERT_EQ(m, (std::vector<double>{1, 1, 0}));
  }
  EXPECT_NEAR(fives / double(trials), 0.5, 0.1);  // equal probability
}

TEST(Reach, ContinuingGivesANewGoalAndGoesOn) {
  Fixture f(quiet(true));
  f.env.set_state(kHorizontal, {0, 0, 0});
  const auto ee = f.env.end_effector();
  f.env.set_state(kHorizontal, {ee[0], ee[1], ee[2] + 0.02});
  const StepResult r = f.step();
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_GE(r.reward, 1.0);
  const auto goal = f.env.goal();
  EXPECT_GE(std::hypot(goal[0] - ee[0], goal[1] - ee[1], goal[2] - ee[2]),
            0.2);  // the minimum distance
  std::vector<double> m(3);
  f.env.write_metrics(m);
  EXPECT_EQ(m[1], 1.0);  // paths created
}

TEST(Reach, CollisionEndsBothTasks) {
  for (bool continuing : {false, true}) {
    Fixture f(quiet(continuing));
    f.env.set_state({0, 1.95, 0, 0, 0, 0}, {5, 5, 5});  // leaning toward the table
    f.action = {0, 1.0f, 0, 0, 0, 0};                   // ... and into it
    StepResult r;
    for (int t = 0; t < 20 && !r.terminated; ++t) r = f.step();
    EXPECT_TRUE(r.terminated);
    EXPECT_DOUBLE_EQ(r.reward, -1.0);
    std::vector<double> m(3);
    f.env.write_metrics(m);
    EXPECT_EQ(m[2], 1.0);
  }
}

TEST(Reach, CapsAreTruncationNotTermination) {
  ReachConfig episodic = quiet();
  episodic.max_steps = 3;
  Fixture e(episodic);
  e.env.set_state(kHorizontal, {5, 5, 5});
  StepResult r;
  for (int t = 0; t < 3; ++t) r = e.step();
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  ReachConfig continuing = quiet(true);
  continuing.steps_per_goal = 4;
  Fixture c(continuing);
  c.env.set_state(kHorizontal, {5, 5, 5});
  for (int t = 0; t < 4; ++t) r = c.step();
  EXPECT_TRUE(r.truncated);
}

// "home" starts near the upright arm (within start_noise of 0 on every joint), "random"
// anywhere collision-free; both start free of collisions.
TEST(Reach, EpisodesStartAtHomeOrAtRandom) {
  ReachConfig home = quiet();
  home.start_noise = 0.1;
  ReachConfig anywhere = quiet();
  anywhere.start = "random";
  Fixture h(home), r(anywhere);
  double widest = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    h.env.reset(seed, h.obs);
    r.env.reset(seed, r.obs);
    for (double q : h.env.configuration()) EXPECT_LE(std::abs(q), 0.1);
    for (double q : r.env.configuration()) widest = std::max(widest, std::abs(q));
  }
  EXPECT_GT(widest, 1.0);
  EXPECT_THROW(make_env("reach-episodic", {{"start", "somewhere"}}), UsageError);
}

TEST(Reach, RegisteredWithCheckedOptions) {
  const auto env = make_env("reach-continuing", {{"noise_std", "0.02"}, {"goal_rewards", "1,2,5"}});
  EXPECT_EQ(env->max_episode_steps(), 0);
  EXPECT_EQ(make_env("reach-episodic")->max_episode_steps(), 200);
  EXPECT_THROW(make_env("reach-episodic", {{"noise_std", "-1"}}), UsageError);
  EXPECT_THROW(make_env("reach-episodic", {{"goal_rewards", "1,x"}}), UsageError);
  EXPECT_THROW(make_env("reach-episodic", {{"model", "/nonexistent.xml"}}), UsageError);
  EXPECT_THROW(make_env("reach-episodic", {{"end_effector_site", "hand"}}), UsageError);
}

}  // namespace
}  // namespace gammarl::manipulator
