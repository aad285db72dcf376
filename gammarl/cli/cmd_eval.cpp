// `gammarl eval --run DIR`: play a trained agent for a few episodes and report.
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/train/policy.hpp"

namespace gammarl::cli {
namespace {

struct EvalArgs {
  std::string run;
  int64_t episodes = 10;
  uint64_t seed = 1000;
  bool greedy = true;  // eval, play and Policy.act share one default: deterministic
  bool json = false;  // one JSON object on stdout instead of the lines
};

int run_eval(const EvalArgs& args) {
  train::TrainedPolicy policy(args.run, args.seed);
  const auto& config = policy.config();
  auto env = make_env(config.env, config.env_options);
  std::vector<float> obs(static_cast<size_t>(env->observation_space().size()));
  std::vector<double> metrics(env->metric_names().size()), metric_sums(metrics.size(), 0.0);
  double return_sum = 0;
  nlohmann::json episodes = nlohmann::json::array();
  if (!args.json) fmt::print("evaluating {} ({})\n", args.run, policy.checkpoint());
  for (int64_t episode = 0; episode < args.episodes; ++episode) {
    const uint64_t seed = args.seed + static_cast<uint64_t>(episode);
    env->reset(seed, obs);
    while (!env->episode_over()) {
      env->step(policy.act(obs, args.greedy), obs);
    }
    env->write_metrics(metrics);
    nlohmann::json record = {{"episode", episode + 1},
                             {"seed", seed},
                             {"return", env->episode_return()},
                             {"steps", env->episode_steps()}};
    std::string extra;
    for (size_t m = 0; m < metrics.size(); ++m) {
      extra += fmt::format(", {} {}", env->metric_names()[m], metrics[m]);
      record[env->metric_names()[m]] = metrics[m];
      metric_sums[m] += metrics[m];
    }
    if (args.json)
      episodes.push_back(std::move(record));
    else
      fmt::print("episode {}: return {:.2f}, {} steps{}\n", episode + 1, env->episode_return(),
                 env->episode_steps(), extra);
    return_sum += env->episode_return();
  }
  const double n = static_cast<double>(args.episodes);
  if (args.json) {
    nlohmann::json mean = {{"return", return_sum / n}};
    for (size_t m = 0; m < metrics.size(); ++m) mean[env->metric_names()[m]] = metric_sums[m] / n;
    const nlohmann::json out = {{"run", args.run},         {"checkpoint", policy.checkpoint()},
                                {"env", config.env},        {"greedy", args.greedy},
                                {"episodes", args.episodes}, {"mean", mean},
                                {"per_episode", episodes}};
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print("mean over {} episodes: return {:.2f}", args.episodes, return_sum / n);
  for (size_t m = 0; m < metrics.size(); ++m)
    fmt::print(", {} {:.2f}", env->metric_names()[m], metric_sums[m] / n);
  fmt::print("\n");
  return 0;
}

}  // namespace

Command add_eval_command(CLI::App& parent) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* app = parent.add_subcommand("eval", summary_of("eval"));
  app->add_option("--run", args->run, "Run directory")->required()->check(CLI::ExistingDirectory);
  app->add_option("--episodes", args->episodes, "Episodes to play")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 30))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the first episode")
      ->check(seed_number())->capture_default_str();
  // Deterministic by default, as SB3 evaluates and as Policy.act (Python) and export act.
  app->add_flag("--greedy,!--stochastic", args->greedy,
                "--greedy (the default): the most likely action (the Gaussian's mean); "
                "--stochastic: sample from the policy");
  app->add_flag("--json", args->json,
                "Print one JSON object (the mean and every episode) instead of the lines");
  return {app, [args] { return run_eval(*args); }};
}

}  // namespace gammarl::cli
