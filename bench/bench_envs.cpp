// Environment throughput. Figures and the command that produced them: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "gammarl/core/registry.hpp"
#include "gammarl/core/vector_env.hpp"
#include "gammarl/envs/manipulator/arm_model.hpp"
#include "gammarl/envs/tetris/heuristic.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"

namespace {

using namespace gammarl;

// One Tetris environment on one core: random compound actions, the 2 x 20 x 10 observation
// written every step, reset when a game ends. Counts placements (= env steps).
void BM_TetrisPlacements(benchmark::State& state) {
  tetris::TetrisEnv env;
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(0, obs);
  Rng rng(1);
  int64_t games = 0;
  for (auto _ : state) {
    env.step(Action::discrete(rng.uniform_int(env.action_space().n())), obs);
    if (env.episode_over()) {
      env.reset(std::nullopt, obs);
      ++games;
    }
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["games"] = static_cast<double>(games);
}
BENCHMARK(BM_TetrisPlacements);

// The vector environment: N Tetris games stepped together, 1 or 2 threads.
void BM_TetrisVectorEnv(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int kEnvs = static_cast<int>(state.range(1));
  VectorEnv vec([](int64_t) { return make_env("tetris"); }, kEnvs, threads);
  vec.reset(0);
  Rng rng(1);
  // Precomputed actions, so the single caller thread does not limit the parallel part.
  std::vector<int64_t> actions(kEnvs * 1024);
  for (auto& a : actions) a = rng.uniform_int(vec.action_space().n());
  size_t offset = 0;
  for (auto _ : state) {
    vec.step(std::span<const int64_t>(actions).subspan(offset, kEnvs));
    offset = (offset + kEnvs) % actions.size();
    benchmark::DoNotOptimize(vec.observations().data());
  }
  state.SetItemsProcessed(state.iterations() * kEnvs);
}
BENCHMARK(BM_TetrisVectorEnv)
    ->ArgsProduct({{1, 2}, {16, 64, 256}})
    ->ArgNames({"threads", "envs"})
    ->UseRealTime();

// The reference heuristic on the default rules (10 x 20, uniform pieces, cap 10 000 pieces):
// mean lines per game over 20 games, seeds 0..19.
void BM_TetrisHeuristicGames(benchmark::State& state) {
  constexpr int kGames = 20;
  double lines = 0, pieces = 0, capped = 0;
  for (auto _ : state) {
    lines = pieces = capped = 0;
    for (int game = 0; game < kGames; ++game) {
      tetris::TetrisEnv env;
      std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
      env.reset(static_cast<uint64_t>(game), obs);
      StepResult result;
      while (!env.episode_over())
        result = env.step(
            Action::discrete(tetris::heuristic_action(env.game().board(), env.game().current())),
            obs);
      lines += static_cast<double>(env.game().lines_cleared());
      pieces += static_cast<double>(env.game().pieces_placed());
      capped += result.truncated;
    }
  }
  state.counters["lines_per_game"] = lines / kGames;
  state.counters["pieces_per_game"] = pieces / kGames;
  state.counters["games_at_cap"] = capped;
  state.counters["placements_per_s"] = benchmark::Counter(
      pieces * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TetrisHeuristicGames)->Iterations(1)->Unit(benchmark::kSecond);

void BM_ClassicStep(benchmark::State& state, const char* name, bool discrete) {
  auto env = make_env(name);
  std::vector<float> obs(static_cast<size_t>(env->observation_space().size()));
  env->reset(0, obs);
  Rng rng(1);
  float torque = 0.0f;
  for (auto _ : state) {
    torque = static_cast<float>(rng.uniform(-2.0, 2.0));
    const Action action =
        discrete ? Action::discrete(rng.uniform_int(2)) : Action::continuous({&torque, 1});
    env->step(action, obs);
    if (env->episode_over()) env->reset(std::nullopt, obs);
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_ClassicStep, cartpole, "CartPole-v1", true);
BENCHMARK_CAPTURE(BM_ClassicStep, pendulum, "Pendulum-v1", false);

// The default 6-DOF arm: forward kinematics + collision detection for random
// configurations within the joint limits (what one manipulator step will cost, before noise).
void BM_ArmKinematicsCollision(benchmark::State& state) {
  manipulator::ArmModel arm;
  Rng rng(1);
  std::vector<double> q(6);
  int64_t collisions = 0;
  for (auto _ : state) {
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(arm.lower_limit(j), arm.upper_limit(j));
    arm.set_configuration(q);
    collisions += arm.in_collision();
    benchmark::DoNotOptimize(arm.end_effector());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["collision_share"] =
      static_cast<double>(collisions) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ArmKinematicsCollision);

// One reach environment on one core: random actions, the noisy transition, kinematics,
// collision, the goal test and the observation; reset (with its collision-free sampling)
// when an episode ends. The issue-4 target is 200 000 steps/s.
void BM_ReachStep(benchmark::State& state, const char* name) {
  auto env = make_env(name);
  std::vector<float> obs(static_cast<size_t>(env->observation_space().size())), action(6);
  env->reset(0, obs);
  Rng rng(1);
  for (auto _ : state) {
    for (float& a : action) a = static_cast<float>(rng.uniform(-1.0, 1.0));
    env->step(Action::continuous(action), obs);
    if (env->episode_over()) env->reset(std::nullopt, obs);
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_ReachStep, episodic, "reach-episodic");
BENCHMARK_CAPTURE(BM_ReachStep, continuing, "reach-continuing");

}  // namespace
