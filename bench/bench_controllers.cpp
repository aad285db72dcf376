// What each gamma controller costs per policy update, against a fixed gamma in the same run:
// whole learner iterations (data collection and update, as the trainer runs them) with the
// controller observing after each, on the gamma benchmark's two settings (docs/gamma-benchmark.md):
// PPO CartPole (configs/ppo/cartpole.toml) and SAC Pendulum (64 x 64, a schedule step per 100
// environment steps). One core. Figures and the command: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "gammarl/core/registry.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/nn/runtime.hpp"
#include "gammarl/train/learner.hpp"
#include "gammarl/train/run_config.hpp"

namespace {

using namespace gammarl;

void controller_updates(benchmark::State& state, const char* config_file,
                        std::vector<std::string> overrides) {
  nn::configure_runtime(1);
  overrides.push_back("run.env_threads=1");
  const train::RunConfig c =
      train::load_run_config(std::string(GAMMARL_SOURCE_DIR) + "/" + config_file, overrides);
  const std::unique_ptr<discount::Controller> controller = discount::make_controller(c.discount, c.seed);
  VectorEnv envs([&](int64_t) { return make_env(c.env, c.env_options); }, train::num_envs(c), 1);
  envs.reset(c.seed);
  const auto learner = train::make_learner(c, envs.observation_space(), envs.action_space(),
                                           discount::critic_layout(*controller));
  int64_t episodes = 0, env_steps = 0;
  double returns = 0;
  const train::EpisodeCallback count = [&](const EpisodeRecord& e, int64_t) {
    ++episodes;
    returns += e.episode_return;
  };
  auto iterate = [&] {
    episodes = 0;
    returns = 0;
    train::IterationResult r = learner->iterate(envs, *controller, 0.0, count);
    env_steps += learner->vector_steps_per_iteration() * learner->num_envs();
    r.measurement.env_steps = env_steps;
    r.measurement.episodes = episodes;
    r.measurement.episode_return_sum = returns;
    if (r.learned) controller->observe(r.measurement);
  };
  // Untimed: SAC past learning_starts, every controller past its first updates (the bandit's
  // first round, the meta-gradient's first trace, the adaptive rule's warm-up).
  for (int k = 0; k < 12; ++k) iterate();
  for (auto _ : state) iterate();
  state.counters["env_steps_per_iteration"] =
      static_cast<double>(learner->vector_steps_per_iteration() * learner->num_envs());
  state.counters["gamma"] = controller->gamma();
}

// Registered in a loop: every controller kind on both settings, in this order, so that each
// kind's row sits next to its setting's fixed row in one run.
const bool kRegistered = [] {
  const std::vector<std::pair<std::string, std::vector<std::string>>> kinds = {
      {"fixed", {"discount.kind=fixed"}},
      {"progressive", {"discount.kind=progressive"}},
      {"adaptive", {"discount.kind=adaptive", "discount.warmup=0"}},
      {"bandit", {"discount.kind=bandit"}},
      {"meta", {"discount.kind=meta"}},
  };
  struct Setting {
    std::string name, file;
    std::vector<std::string> overrides;
  };
  const std::vector<Setting> settings = {
      {"PpoCartPole", "configs/ppo/cartpole.toml", {}},
      {"SacPendulum64", "configs/sac/pendulum.toml",
       {"sac.hidden=[64,64]", "sac.adapt_every=100", "sac.learning_starts=1000"}},
  };
  for (const Setting& s : settings)
    for (const auto& [kind, sets] : kinds) {
      std::vector<std::string> overrides = s.overrides;
      overrides.insert(overrides.end(), sets.begin(), sets.end());
      benchmark::RegisterBenchmark(("BM_Controller/" + s.name + "/" + kind).c_str(),
                                   [file = s.file, overrides](benchmark::State& state) {
                                     controller_updates(state, file.c_str(), overrides);
                                   })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  return true;
}();

}  // namespace
