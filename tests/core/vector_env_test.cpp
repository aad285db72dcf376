#include "gammarl/core/vector_env.hpp"

#include <gtest/gtest.h>

#include "gammarl/core/env_checker.hpp"
#include "gammarl/core/registry.hpp"

namespace gammarl {
namespace {

std::vector<std::unique_ptr<Env>> make_envs(const std::string& name, int n) {
  std::vector<std::unique_ptr<Env>> envs;
  for (int i = 0; i < n; ++i) envs.push_back(make_env(name));
  return envs;
}

std::vector<float> row(std::span<const float> data, int64_t index, int64_t size) {
  return {data.begin() + index * size, data.begin() + (index + 1) * size};
}

TEST(VectorEnv, EnvIndexIsSeededWithSeedPlusIndex) {
  VectorEnv vec(make_envs("CartPole-v1", 3), 1);
  vec.reset(100);
  for (int i = 0; i < 3; ++i) {
    auto env = make_env("CartPole-v1");
    std::vector<float> obs(4);
    env->reset(100 + i, obs);
    EXPECT_EQ(row(vec.observations(), i, 4), obs) << "env " << i;
  }
  EXPECT_NE(row(vec.observations(), 0, 4), row(vec.observations(), 1, 4));
}

// Drives CartPole with "always push right" until it falls, alone and inside a VectorEnv:
// the vector env must hand back the final observation and auto-reset from the env's stream.
TEST(VectorEnv, AutoResetsAndKeepsTheFinalObservation) {
  auto alone = make_env("CartPole-v1");
  std::vector<float> obs(4);
  alone->reset(7, obs);
  StepResult result;
  int steps = 0;
  while (!result.terminated) {
    result = alone->step(Action::discrete(1), obs);
    ++steps;
  }
  const std::vector<float> final_obs = obs;
  alone->reset(std::nullopt, obs);
  const std::vector<float> next_first_obs = obs;

  VectorEnv vec(make_envs("CartPole-v1", 1), 1);
  vec.reset(7);
  const std::vector<int64_t> right{1};
  for (int t = 0; t < steps - 1; ++t) {
    vec.step(right);
    ASSERT_EQ(vec.terminated()[0], 0);
    ASSERT_TRUE(vec.finished_episodes().empty());
  }
  vec.step(right);
  EXPECT_EQ(vec.terminated()[0], 1);
  EXPECT_EQ(vec.truncated()[0], 0);
  EXPECT_EQ(row(vec.final_observations(), 0, 4), final_obs);
  EXPECT_EQ(row(vec.observations(), 0, 4), next_first_obs);
  ASSERT_EQ(vec.finished_episodes().size(), 1u);
  const EpisodeRecord& record = vec.finished_episodes()[0];
  EXPECT_EQ(record.env_index, 0);
  EXPECT_EQ(record.length, steps);
  EXPECT_DOUBLE_EQ(record.episode_return, steps);
  EXPECT_TRUE(record.terminated);
}

TEST(VectorEnv, ReportsEpisodeMetricsInEnvOrder) {
  VectorEnv vec(make_envs("tetris", 4), 2);
  ASSERT_EQ(vec.metric_names(), (std::vector<std::string>{"lines_cleared", "pieces_placed"}));
  vec.reset(3);
  Rng rng(1);
  std::vector<int64_t> actions(4);
  int64_t episodes = 0;
  for (int t = 0; t < 2000; ++t) {
    for (auto& a : actions) a = rng.uniform_int(36);
    vec.step(actions);
    int64_t previous = -1;
    for (const EpisodeRecord& record : vec.finished_episodes()) {
      EXPECT_GT(record.env_index, previous);
      previous = record.env_index;
      EXPECT_EQ(record.metrics[1], static_cast<double>(record.length));  // one piece per step
      EXPECT_TRUE(vec.terminated()[record.env_index]);
      ++episodes;
    }
  }
  EXPECT_GT(episodes, 20);  // random play tops out within a few dozen pieces
}

// Everything the vector env produces over a run, to compare thread counts.
struct VecRun {
  std::vector<float> observations, rewards;
  std::vector<double> returns;
};

VecRun run_tetris(int threads) {
  VectorEnv vec([](int64_t) { return make_env("tetris"); }, 6, threads);
  vec.reset(42);
  Rng rng(9);
  std::vector<int64_t> actions(6);
  VecRun run;
  for (int t = 0; t < 300; ++t) {
    for (auto& a : actions) a = rng.uniform_int(36);
    vec.step(actions);
    run.observations.insert(run.observations.end(), vec.observations().begin(),
                            vec.observations().end());
    run.rewards.insert(run.rewards.end(), vec.rewards().begin(), vec.rewards().end());
    for (const auto& record : vec.finished_episodes()) run.returns.push_back(record.episode_return);
  }
  return run;
}

TEST(VectorEnv, SameResultsWithOneAndTwoThreads) {
  const VecRun one = run_tetris(1);
  const VecRun two = run_tetris(2);
  EXPECT_EQ(one.observations, two.observations);
  EXPECT_EQ(one.rewards, two.rewards);
  EXPECT_EQ(one.returns, two.returns);
  EXPECT_FALSE(one.returns.empty());
}

TEST(VectorEnv, RejectsWrongActionCountsAndKinds) {
  VectorEnv vec(make_envs("CartPole-v1", 2), 1);
  vec.reset(0);
  EXPECT_THROW(vec.step(std::vector<int64_t>{1}), std::invalid_argument);
  EXPECT_THROW(vec.step(std::vector<float>{1.0f, 1.0f}), std::invalid_argument);
}

TEST(ThreadPool, CoversEveryIndexOnceAndRethrows) {
  ThreadPool pool(2);
  std::vector<int> hits(1001, 0);
  for (int repeat = 0; repeat < 50; ++repeat)
    pool.parallel_for(1001, [&](int64_t begin, int64_t end) {
      for (int64_t i = begin; i < end; ++i) ++hits[i];
    });
  for (int h : hits) ASSERT_EQ(h, 50);
  EXPECT_THROW(pool.parallel_for(10,
                                 [](int64_t begin, int64_t) {
                                   if (begin > 0) throw std::runtime_error("worker failed");
                                 }),
               std::runtime_error);
  pool.parallel_for(4, [](int64_t, int64_t) {});  // still usable afterwards
}

}  // namespace
}  // namespace gammarl
