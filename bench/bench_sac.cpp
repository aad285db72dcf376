// SAC gradient steps at Stable-Baselines3's default sizes (actor and twin critics 256 x 256,
// batch 256) on Pendulum-v1's shapes (observation 3, action 1), one core, replay buffer
// filled with 20 000 Pendulum transitions. One step = batch sampling, TD targets, both critic
// updates, the actor and temperature updates and the Polyak update.
// Figures and the command: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "gemm_floor.hpp"

#include "gammarl/core/build_info.hpp"
#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/nn/blas.hpp"
#include "gammarl/nn/dense.hpp"
#include "gammarl/nn/runtime.hpp"

namespace {

using namespace gammarl;

// updates_per_s (per CPU-second), the FLOPs one update issues to BLAS, and the fraction of
// the floor: those FLOPs at the rate of a 256^3 sgemm measured in this same process.
void report(benchmark::State& state, int64_t flops_per_update) {
  state.SetLabel("OpenBLAS " + gammarl::openblas_kernel());
  const double iterations = static_cast<double>(state.iterations());
  state.counters["updates_per_s"] = benchmark::Counter(iterations, benchmark::Counter::kIsRate);
  state.counters["MFLOP_per_update"] = 1e-6 * static_cast<double>(flops_per_update);
  state.counters["floor_fraction"] = benchmark::Counter(
      iterations * static_cast<double>(flops_per_update) /
          bench::sgemm_flops_per_cpu_second(256, 256, 256),
      benchmark::Counter::kIsRate);
}

// FLOPs of one gradient step (counted at the BLAS calls).
template <class Step>
int64_t flops_of(Step&& step) {
  const int64_t before = nn::gemm_flops_issued();
  step();
  return nn::gemm_flops_issued() - before;
}

void sac_updates(benchmark::State& state, int64_t width, int64_t heads) {
  nn::configure_runtime(1);
  sac::SacConfig config;
  config.hidden = {width, width};
  config.buffer_size = 20000;
  VectorEnv envs([](int64_t) { return make_env("Pendulum-v1", {}); }, 1, 1);
  envs.reset(1);
  sac::Sac learner(config, envs.observation_space(), envs.action_space(), heads, 1);
  const std::vector<double> gammas(static_cast<size_t>(heads), 0.99);
  // Fill the buffer with random-action transitions (learning_starts covers them all).
  sac::SacConfig filling = config;
  filling.learning_starts = config.buffer_size;
  sac::Sac filler(filling, envs.observation_space(), envs.action_space(), heads, 2);
  filler.run(envs, config.buffer_size, gammas, config.learning_rate,
             [](const EpisodeRecord&, int64_t) {});
  StateWriter copy;
  filler.buffer().save_state(copy);
  StateReader in(copy.data());
  learner.buffer().load_state(in);
  bench::sgemm_flops_per_cpu_second(256, 256, 256);  // measured before the timed loop
  const int64_t flops = flops_of([&] { learner.gradient_step(gammas, 3e-4); });
  for (auto _ : state) benchmark::DoNotOptimize(learner.gradient_step(gammas, 3e-4));
  report(state, flops);
}

// The reach task's shapes (observation 15, action 6) at the reach configs' sizes, with
// Hindsight Experience Replay on or off: relabelling is index work and must cost little
// next to the gradient step (k = 4: 80% of each batch relabelled). The buffer is filled by
// the learner itself with random actions, so HER's bookkeeping is the learner's own.
void sac_reach_updates(benchmark::State& state, int64_t width, bool her) {
  nn::configure_runtime(1);
  sac::SacConfig config;
  config.hidden = {width, width};
  config.buffer_size = 20000;
  config.learning_starts = config.buffer_size;  // filling takes no gradient step
  config.her = her;
  VectorEnv envs([](int64_t) { return make_env("reach-episodic", {}); }, 1, 1);
  envs.reset(1);
  const auto goal = envs.env(0).goal_spec();
  sac::Sac learner(config, envs.observation_space(), envs.action_space(), 1, 1, 0, goal);
  const std::vector<double> gammas{0.99};
  learner.run(envs, config.buffer_size, gammas, config.learning_rate,
              [](const EpisodeRecord&, int64_t) {});
  bench::sgemm_flops_per_cpu_second(256, 256, 256);  // measured before the timed loop
  const int64_t flops = flops_of([&] { learner.gradient_step(gammas, 3e-4); });
  for (auto _ : state) benchmark::DoNotOptimize(learner.gradient_step(gammas, 3e-4));
  report(state, flops);
}
BENCHMARK_CAPTURE(sac_reach_updates, Reach_256x256_her_off, 256, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(sac_reach_updates, Reach_256x256_her_on, 256, true)->Unit(benchmark::kMillisecond);
// The reach sweeps' own update: 64 x 64 networks, HER on (configs/sac/reach_*.toml).
BENCHMARK_CAPTURE(sac_reach_updates, Reach_64x64_her_on, 64, true)->Unit(benchmark::kMillisecond);

// SB3's defaults; one critic head (a fixed or progressive discount).
BENCHMARK_CAPTURE(sac_updates, Pendulum_256x256, 256, 1)->Unit(benchmark::kMillisecond);
// The adaptive schedule's two heads per critic (gamma_lo and gamma_hi).
BENCHMARK_CAPTURE(sac_updates, Pendulum_256x256_two_heads, 256, 2)->Unit(benchmark::kMillisecond);
// The reach experiments' network width on Pendulum's shapes.
BENCHMARK_CAPTURE(sac_updates, Pendulum_64x64, 64, 1)->Unit(benchmark::kMillisecond);

}  // namespace
