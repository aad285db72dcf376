// Goal rewards (core/goal) and Hindsight Experience Replay's bookkeeping (algos/sac/her):
// hand-made transitions whose episodes and goal changes are known.
#include "gammarl/algos/sac/her.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gammarl/algos/sac/replay_buffer.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/envs/manipulator/reach_env.hpp"

namespace gammarl::sac {
namespace {

// Observation [achieved (2), desired (2), desired - achieved (2)].
GoalSpec plane_goals(bool episodic) {
  GoalSpec g;
  g.dim = 2;
  g.achieved = 0;
  g.desired = 2;
  g.difference = 4;
  g.tolerance = 0.1;
  g.success_rewards = {1.0, 5.0};
  g.failure_reward = -1.0;
  g.step_reward = 0.0;
  g.success_terminates = episodic;
  return g;
}

TEST(GoalSpec, ComputeRewardByHand) {
  GoalSpec g = plane_goals(true);
  Rng rng(1);
  const std::vector<float> before{0, 0}, near{0.95f, 1.0f}, far{0.5f, 0.5f}, goal{1, 1};
  const GoalReward hit = g.compute_reward(before, near, goal, false, rng);  // 0.05 < 0.1
  EXPECT_TRUE(hit.success);
  EXPECT_TRUE(hit.terminated);
  EXPECT_TRUE(hit.reward == 1.0 || hit.reward == 5.0);
  const GoalReward miss = g.compute_reward(before, far, goal, false, rng);
  EXPECT_FALSE(miss.success);
  EXPECT_FALSE(miss.terminated);
  EXPECT_EQ(miss.reward, 0.0);
  const GoalReward crash = g.compute_reward(before, near, goal, true, rng);  // failure first
  EXPECT_EQ(crash.reward, -1.0);
  EXPECT_TRUE(crash.terminated);
  EXPECT_FALSE(crash.success);
  g.success_terminates = false;  // continuing: a reached goal does not end the MDP
  EXPECT_FALSE(g.compute_reward(before, near, goal, false, rng).terminated);
  g.shaping = 10.0;  // 10 x (|(0,0)-(1,1)| - |(0.5,0.5)-(1,1)|) = 10 x sqrt(2) / 2
  EXPECT_NEAR(g.compute_reward(before, far, goal, false, rng).reward, 10.0 * std::sqrt(0.5), 1e-6);
  int fives = 0;
  for (int k = 0; k < 1000; ++k) fives += g.compute_reward(before, near, goal, false, rng).reward == 5;
  EXPECT_GT(fives, 400);  // drawn uniformly from {1, 5}
  EXPECT_LT(fives, 600);
  std::vector<float> obs{0.2f, 0.3f, 9, 9, 9, 9};
  g.set_desired(obs, std::vector<float>{1.0f, 2.0f});
  EXPECT_EQ(obs, (std::vector<float>{0.2f, 0.3f, 1.0f, 2.0f, 0.8f, 1.7f}));
}

// The reach environments' goal_spec gives exactly the reward their step() gives.
TEST(GoalSpec, ReachEnvironmentsRewardAsTheirGoalSpecSays) {
  for (bool continuing : {false, true}) {
    manipulator::ReachConfig c;
    c.continuing = continuing;
    c.max_steps = continuing ? 0 : 200;
    c.goal_rewards = {5.0};
    c.shaping = 0.7;
    c.step_reward = -0.01;
    c.goal_tolerance = 0.3;  // reached now and then under random actions
    c.start = "random";      // near the table and obstacles: collisions happen
    manipulator::ReachEnv env(c);
    const GoalSpec g = *env.goal_spec();
    EXPECT_EQ(g.success_terminates, !continuing);
    const auto size = static_cast<size_t>(env.observation_space().size());
    std::vector<float> obs(size), next(size), action(6);
    Rng rng(7), unused(0);
    env.reset(11, obs);
    int checked = 0, successes = 0, failures = 0;
    for (int t = 0; t < 3000; ++t) {
      for (float& a : action) a = static_cast<float>(rng.uniform(-1, 1));
      const StepResult r = env.step(Action::continuous(action), next);
      const GoalReward expected =
          g.compute_reward(g.achieved_of(obs), g.achieved_of(next), g.desired_of(obs), r.failure,
                           unused);
      const double d = g.distance(g.achieved_of(next), g.desired_of(obs));
      if (std::abs(d - g.tolerance) > 1e-5) {  // float observations vs the env's doubles
        EXPECT_NEAR(r.reward, expected.reward, 1e-4) << "step " << t;
        EXPECT_EQ(r.terminated, expected.terminated) << "step " << t;
        ++checked;
      }
      successes += expected.success;
      failures += r.failure;
      if (r.terminated || r.truncated)
        env.reset(std::nullopt, obs);
      else
        obs = next;
    }
    EXPECT_GT(checked, 2900);
    EXPECT_GT(successes, 0) << "continuing " << continuing;
    EXPECT_GT(failures, 0) << "continuing " << continuing;
  }
}

// Two environments: env 0's episode ends at its third step (ended); env 1's goal changes
// after its second step (a goal reached in a continuing task), then stays.
struct Story {
  int64_t capacity;
  GoalSpec goal = plane_goals(false);
  ReplayBuffer buffer;
  Hindsight her;
  int64_t steps = 0;
  Story(int64_t capacity, HerStrategy strategy, int64_t k = 4)
      : capacity(capacity), buffer(capacity, 6, 1), her(goal, k, strategy, capacity, 2) {}

  // Observation of env i at step t: achieved (t, i), desired by segment.
  static std::vector<float> observation(int64_t i, int64_t t, float goal) {
    return {static_cast<float>(t), static_cast<float>(i), goal, goal, 0, 0};
  }
  void step(bool env0_ends, bool env1_goal_changes, float goal0, float goal1) {
    std::vector<float> obs, next;
    for (int64_t i = 0; i < 2; ++i) {
      const float g = i == 0 ? goal0 : goal1;
      const float g_next = (i == 1 && env1_goal_changes) ? g + 1 : g;
      const auto o = observation(i, steps, g), n = observation(i, steps + 1, g_next);
      obs.insert(obs.end(), o.begin(), o.end());
      next.insert(next.end(), n.begin(), n.end());
    }
    const std::vector<float> actions{0, 0}, rewards{0, 0};
    const std::vector<uint8_t> terminated{env0_ends, 0}, ended{env0_ends, 0}, failure{0, 0};
    buffer.add(obs, actions, rewards, next, terminated);
    her.record(obs, next, ended, failure);
    ++steps;
  }
  // Steps 0..5: env 0 ends after step 2; env 1's goal changes after step 1.
  void tell() {
    for (int t = 0; t < 6; ++t) step(t == 2, t == 1, t <= 2 ? 0.0f : 10.0f, t <= 1 ? 3.0f : 4.0f);
  }
};

TEST(Hindsight, FutureGoalsComeFromLaterStepsOfTheSameSegment) {
  Story s(64, HerStrategy::future);
  s.tell();
  // Transition numbers: env 0 at 0, 2, 4 (episode 1: steps 0-2), 6, 8, 10 (open episode);
  // env 1 at 1, 3 (goal 3: steps 0-1), 5, 7, 9, 11 (goal 4, open).
  const std::vector<std::pair<int64_t, int64_t>> segment = {
      {0, 4}, {1, 3}, {0, 4}, {1, 3}, {0, 4}, {5, 11}, {6, 10}, {5, 11}, {6, 10}, {5, 11},
      {6, 10}, {5, 11}};
  EXPECT_EQ(s.her.segment_end(0), 4);
  EXPECT_EQ(s.her.segment_end(3), 3);
  EXPECT_EQ(s.her.segment_end(6), -1);  // still open
  Rng rng(5);
  for (int64_t row = 0; row < 12; ++row)
    for (int draw = 0; draw < 200; ++draw) {
      const int64_t source = s.her.pick_source(row, rng);
      EXPECT_EQ(source % 2, row % 2) << "another environment's goal for row " << row;
      EXPECT_GE(source, row) << "an earlier goal for row " << row;
      EXPECT_LE(source, segment[static_cast<size_t>(row)].second) << "past the segment: " << row;
    }
}

TEST(Hindsight, FinalAndEpisodeStrategies) {
  Story final(64, HerStrategy::final), episode(64, HerStrategy::episode);
  final.tell();
  episode.tell();
  Rng rng(9);
  EXPECT_EQ(final.her.pick_source(2, rng), 4);
  EXPECT_EQ(final.her.pick_source(5, rng), 11);  // open: the latest so far
  std::set<int64_t> seen;
  for (int draw = 0; draw < 300; ++draw) seen.insert(episode.her.pick_source(4, rng));
  EXPECT_EQ(seen, (std::set<int64_t>{0, 2, 4}));  // the whole episode, earlier steps too
}

TEST(Hindsight, RelabelledTransitionsGetTheGoalAndTheRewardOfComputeReward) {
  Story s(64, HerStrategy::future, /*k=*/1000000);  // relabel (nearly) every transition
  s.tell();
  const int64_t B = 256;
  std::vector<float> obs(B * 6), next(B * 6), actions(B), rewards(B), terminated(B);
  std::vector<int64_t> rows(B);
  Rng rng(3);
  s.buffer.sample(B, rng, obs, actions, rewards, next, terminated, rows);
  s.her.relabel(s.buffer, {rows, obs, next, rewards, terminated}, rng);
  int successes = 0;
  for (int64_t b = 0; b < B; ++b) {
    const float gx = obs[b * 6 + 2], gy = obs[b * 6 + 3];
    // The new goal is the achieved goal (t + 1, env) of a later step of this segment.
    EXPECT_EQ(gy, static_cast<float>(rows[b] % 2));
    EXPECT_GE(gx, obs[b * 6 + 0] + 1.0f);
    EXPECT_FLOAT_EQ(obs[b * 6 + 4], gx - obs[b * 6 + 0]);  // the difference slot follows
    const bool reached = gx == next[b * 6 + 0];  // the very next state's achieved goal
    if (reached) {
      // Continuing: a reached goal is replaced at once by one the environment drew (the
      // goals of the story: 0, 3, 4, 10), so s' does not pay the reached goal again.
      const float drawn = next[b * 6 + 2];
      EXPECT_TRUE(drawn == 0 || drawn == 3 || drawn == 4 || drawn == 10) << drawn;
      EXPECT_EQ(next[b * 6 + 3], drawn);
      EXPECT_FLOAT_EQ(next[b * 6 + 4], drawn - next[b * 6 + 0]);
    } else {
      EXPECT_EQ(next[b * 6 + 2], gx);
      EXPECT_FLOAT_EQ(next[b * 6 + 4], gx - next[b * 6 + 0]);
    }
    EXPECT_EQ(rewards[b] != 0.0f, reached);
    if (reached) {
      EXPECT_TRUE(rewards[b] == 1.0f || rewards[b] == 5.0f);
    }
    EXPECT_EQ(terminated[b], 0.0f);  // continuing goals: success does not terminate
    successes += reached;
  }
  EXPECT_GT(successes, 20);
}

TEST(Hindsight, WrapAroundKeepsSourcesInTheBufferAndRoundTrips) {
  Story s(10, HerStrategy::episode);  // room for 5 vector steps
  for (int t = 0; t < 23; ++t) s.step(t % 7 == 6, t % 4 == 3, static_cast<float>(t / 7), t / 4);
  Rng rng(1);
  const int64_t oldest = s.her.transitions() - 10;
  for (int64_t row = 0; row < 10; ++row)
    for (int draw = 0; draw < 50; ++draw) {
      const int64_t source = s.her.pick_source(row, rng);
      EXPECT_GE(source, oldest);
      EXPECT_LT(source, s.her.transitions());
      EXPECT_EQ(source % 2, row % 2);
    }
  StateWriter out;
  s.her.save_state(out);
  Hindsight copy(s.goal, 4, HerStrategy::episode, 10, 2);
  StateReader in(out.data());
  copy.load_state(in);
  Rng a(4), b(4);
  for (int64_t row = 0; row < 10; ++row) EXPECT_EQ(s.her.pick_source(row, a), copy.pick_source(row, b));
  EXPECT_THROW(parse_her_strategy("past"), UsageError);
}

}  // namespace
}  // namespace gammarl::sac
