// `gammarl eval --run DIR`: play a trained agent for a few episodes and report.
#include <fmt/core.h>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/train/policy.hpp"

namespace gammarl::cli {
namespace {

struct EvalArgs {
  std::string run;
  int64_t episodes = 10;
  uint64_t seed = 1000;
  bool greedy = false;
};

int run_eval(const EvalArgs& args) {
  train::TrainedPolicy policy(args.run, args.seed);
  const auto& config = policy.config();
  auto env = make_env(config.env, config.env_options);
  std::vector<float> obs(static_cast<size_t>(env->observation_space().size()));
  std::vector<double> metrics(env->metric_names().size()), metric_sums(metrics.size(), 0.0);
  double return_sum = 0;
  fmt::print("evaluating {} ({})\n", args.run, policy.checkpoint());
  for (int64_t episode = 0; episode < args.episodes; ++episode) {
    env->reset(args.seed + static_cast<uint64_t>(episode), obs);
    while (!env->episode_over()) {
      env->step(policy.act(obs, args.greedy), obs);
    }
    env->write_metrics(metrics);
    std::string extra;
    for (size_t m = 0; m < metrics.size(); ++m) {
      extra += fmt::format(", {} {}", env->metric_names()[m], metrics[m]);
      metric_sums[m] += metrics[m];
    }
    fmt::print("episode {}: return {:.2f}, {} steps{}\n", episode + 1, env->episode_return(),
               env->episode_steps(), extra);
    return_sum += env->episode_return();
  }
  fmt::print("mean over {} episodes: return {:.2f}", args.episodes, return_sum / args.episodes);
  for (size_t m = 0; m < metrics.size(); ++m)
    fmt::print(", {} {:.2f}", env->metric_names()[m], metric_sums[m] / args.episodes);
  fmt::print("\n");
  return 0;
}

}  // namespace

Command add_eval_command(CLI::App& parent) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* app = parent.add_subcommand("eval", "Evaluate a trained agent from its run directory");
  app->add_option("--run", args->run, "Run directory")->required()->check(CLI::ExistingDirectory);
  app->add_option("--episodes", args->episodes, "Episodes to play")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 30))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the first episode")
      ->check(seed_number())->capture_default_str();
  app->add_flag("--greedy", args->greedy, "Take the most likely action instead of sampling");
  return {app, [args] { return run_eval(*args); }};
}

}  // namespace gammarl::cli
