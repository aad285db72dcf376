// PPO training throughput: environment steps, batched inference and updates together, on
// one core (LibTorch and OpenBLAS at 1 thread, environments on the calling thread).
// Figures and the command: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "gemm_floor.hpp"
#include "gammarl/core/build_info.hpp"
#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/nn/blas.hpp"
#include "gammarl/nn/kernels.hpp"
#include "gammarl/nn/runtime.hpp"
#include "gammarl/train/run_config.hpp"

#ifndef GAMMARL_SOURCE_DIR
#error "GAMMARL_SOURCE_DIR must point at the repository (for configs/)"
#endif

namespace {

using namespace gammarl;

// Runs whole PPO iterations (collect num_envs x rollout_steps, then update) of a config.
// On the fast path the products go through nn/kernels, which counts their FLOPs: the
// iteration's FLOPs at the rate of a 256^3 sgemm measured in this process is its floor
// (floor_fraction). PPO has one training path since issue 35; docs/benchmarks.md keeps the
// LibTorch path's last figures for the record.
void ppo_iterations(benchmark::State& state, const char* config_file,
                    const std::vector<std::string>& overrides) {
  nn::configure_runtime(1);
  const train::RunConfig c =
      train::load_run_config(std::string(GAMMARL_SOURCE_DIR) + "/" + config_file, overrides);
  VectorEnv envs([&](int64_t) { return make_env(c.env, c.env_options); }, c.ppo.num_envs, 1);
  envs.reset(c.seed);
  ppo::Ppo learner(c.ppo, c.network, envs.observation_space(), envs.action_space(), 1, c.seed);
  const std::vector<double> gammas{c.discount.gamma};
  const double floor_rate = bench::sgemm_flops_per_cpu_second(256, 256, 256);
  const int64_t flops_before = nn::gemm_flops_issued();
  learner.collect(envs, [](const EpisodeRecord&, int64_t) {});  // untimed: counts the FLOPs
  learner.update(gammas, c.ppo.learning_rate);
  const int64_t flops = nn::gemm_flops_issued() - flops_before;
  for (auto _ : state) {
    learner.collect(envs, [](const EpisodeRecord&, int64_t) {});
    benchmark::DoNotOptimize(learner.update(gammas, c.ppo.learning_rate));
  }
  state.SetLabel("OpenBLAS " + gammarl::openblas_kernel());
  if (flops > 0) {
    state.counters["MFLOP_per_iteration"] = 1e-6 * static_cast<double>(flops);
    state.counters["floor_fraction"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * static_cast<double>(flops) / floor_rate,
        benchmark::Counter::kIsRate);
  }
  state.SetItemsProcessed(state.iterations() * c.ppo.num_envs * c.ppo.rollout_steps);
  state.counters["env_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * c.ppo.num_envs * c.ppo.rollout_steps),
      benchmark::Counter::kIsRate);
}

// CleanRL's ppo.py defaults on CartPole-v1: 4 envs x 128 steps, 4 epochs x 4 minibatches,
// 64x64 tanh actor and critic.
void BM_PpoCartPoleCleanRL(benchmark::State& state) {
  ppo_iterations(state, "configs/ppo/cartpole_cleanrl.toml", {});
}
BENCHMARK(BM_PpoCartPoleCleanRL)->Unit(benchmark::kMillisecond)->UseRealTime();

// The default Tetris config (configs/ppo/tetris.toml) with one value head (fixed gamma):
// shared CNN torso on the fast path (ppo/fast_actor_critic).
void BM_PpoTetrisDefault(benchmark::State& state) {
  ppo_iterations(state, "configs/ppo/tetris.toml", {"discount.kind=fixed"});
}
BENCHMARK(BM_PpoTetrisDefault)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
