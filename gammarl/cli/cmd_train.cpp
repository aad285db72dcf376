// `gammarl train`: train an agent from a TOML config, or resume a run.
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/train/trainer.hpp"

namespace gammarl::cli {
namespace {
namespace fs = std::filesystem;

struct TrainArgs {
  std::string config;
  std::vector<std::string> set;
  std::optional<uint64_t> seed;
  std::string out;
  std::string resume;
  bool quiet = false;
  bool print_config = false;
  bool allow_config_change = false;
  bool without_replay = false;
  bool extend_anneal = false;
  int64_t stop_after_updates = -1;
};

// With --resume, --set may only lengthen the run: "run.total_steps=N". Returns N.
int64_t extension_steps(const std::vector<std::string>& set) {
  constexpr const char* kKey = "run.total_steps=";
  if (set.size() != 1 || !set[0].starts_with(kKey))
    throw UsageError(fmt::format(
        "--resume continues a run with its own config; the one --set it takes is "
        "run.total_steps=N, to extend it (got '{}'). Other fields cannot change within a run: "
        "start a new one",
        fmt::join(set, "' '")));
  const std::string value = set[0].substr(std::string(kKey).size());
  int64_t steps = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), steps);
  if (error != std::errc() || end != value.data() + value.size() || steps <= 0)
    throw UsageError(
        fmt::format("run.total_steps = '{}' is invalid: expected a positive integer", value));
  return steps;
}

// Mean of `column` over the first and the last tenth of the episodes in episodes.csv.
struct Trend {
  int64_t episodes = 0;
  double first = 0, last = 0;
};

Trend episode_trend(const fs::path& csv, const std::string& column) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
  const auto it = std::find(header.begin(), header.end(), column);
  if (it == header.end()) return {};
  const size_t index = static_cast<size_t>(it - header.begin());
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell;
    for (size_t i = 0; i <= index && std::getline(s, cell, ','); ++i) {
    }
    values.push_back(std::stod(cell));
  }
  Trend trend;
  trend.episodes = static_cast<int64_t>(values.size());
  if (values.empty()) return trend;
  const size_t tenth = std::max<size_t>(1, values.size() / 10);
  for (size_t i = 0; i < tenth; ++i) {
    trend.first += values[i] / static_cast<double>(tenth);
    trend.last += values[values.size() - tenth + i] / static_cast<double>(tenth);
  }
  return trend;
}

std::string default_out(const std::string& config_path, uint64_t seed) {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return fmt::format("runs/{}-seed{}-{}", fs::path(config_path).stem().string(), seed, stamp);
}

int run_train(const TrainArgs& args) {
  // A data-parallel run (mpirun -np R): rank 0 speaks for the run; the others print only
  // their errors.
  dist::Collective& ranks = dist::world();
  if (ranks.rank() != 0 && std::freopen("/dev/null", "w", stdout) == nullptr)
    throw std::runtime_error("cannot silence the standard output of a rank other than 0");
  train::TrainOptions options;
  options.progress = !args.quiet;
  options.stop_after_updates = args.stop_after_updates;
  options.allow_config_change = args.allow_config_change;
  options.without_replay = args.without_replay;
  if ((args.allow_config_change || args.without_replay || args.extend_anneal) &&
      args.resume.empty())
    throw UsageError(
        "--allow-config-change, --without-replay and --extend-anneal go with --resume DIR");
  train::TrainSummary summary;
  if (!args.resume.empty()) {
    if (!args.config.empty() || args.seed)
      throw UsageError("--resume continues a run with its own config: drop --config and --seed");
    if (!args.set.empty()) options.extend_to_steps = extension_steps(args.set);
    if (args.extend_anneal && options.extend_to_steps < 0)
      throw UsageError("--extend-anneal goes with --set run.total_steps=N (extending a run)");
    options.extend_anneal = args.extend_anneal;
    options.run_dir = args.resume;
    if (options.extend_to_steps >= 0)
      fmt::print("extending {} to {} steps, from its last checkpoint\n", args.resume,
                 options.extend_to_steps);
    else
      fmt::print("resuming {} from its last checkpoint\n", args.resume);
    std::fflush(stdout);
    summary = train::resume(args.resume, options);
  } else {
    if (args.config.empty()) throw UsageError("train needs --config FILE (or --resume DIR)");
    std::vector<std::string> overrides = args.set;
    if (args.seed) overrides.push_back(fmt::format("run.seed={}", *args.seed));
    const train::RunConfig config = train::load_run_config(args.config, overrides);
    if (args.print_config) {
      fmt::print("{}", train::to_toml(config));
      return 0;
    }
    // Rank 0's clock names a default folder for every rank.
    options.run_dir =
        ranks.broadcast(args.out.empty() ? default_out(args.config, config.seed) : args.out);
    fmt::print("training {} on {} ({} discount), {} steps -> {}\n", config.algo, config.env,
               config.discount.kind, config.total_steps, options.run_dir);
    std::fflush(stdout);
    summary = train::train(config, options);
  }
  const fs::path run(options.run_dir);
  fmt::print("{} after {} updates, {} env steps, {} episodes\n",
             summary.finished ? "finished" : "stopped", summary.updates, summary.env_steps,
             summary.episodes);
  for (const char* column : {"lines_cleared", "success", "paths_created", "return"}) {
    const Trend trend = episode_trend(run / "episodes.csv", column);
    if (trend.episodes > 0)
      fmt::print(
          "{} per episode: {:.2f} in the first tenth of episodes, {:.2f} in the last tenth\n",
          column, trend.first, trend.last);
  }
  if (summary.schedule == "fixed")
    fmt::print("gamma: {:.4f} (fixed)\n", summary.gamma);
  else if (summary.frozen_at_update >= 0)
    fmt::print("gamma: {:.4f} ({}, stopped adapting at update {})\n", summary.gamma,
               summary.schedule, summary.frozen_at_update);
  else
    fmt::print("gamma: {:.4f} ({}, still adapting)\n", summary.gamma, summary.schedule);
  fmt::print(
      "run files: {}/ (config.toml, episodes.csv, updates.csv, timing.csv, summary.toml, "
      "checkpoints/)\n",
      run.string());
  if (!summary.finished) fmt::print("continue with: gammarl train --resume {}\n", run.string());
  return summary.finished ? exit_code::ok : exit_code::interrupted;
}

}  // namespace

Command add_train_command(CLI::App& parent) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* app =
      parent.add_subcommand("train", summary_of("train"));
  app->add_option("--config", args->config,
                  "Run configuration (TOML), e.g. configs/ppo/tetris.toml")
      ->check(CLI::ExistingFile);
  app->add_option("--set", args->set,
                  "Override a config field: section.key=value (repeatable); with --resume only "
                  "run.total_steps=N, to extend the run");
  app->add_option("--seed", args->seed, "Shorthand for --set run.seed=N")
      ->check(seed_number());
  app->add_option("--out", args->out, "Run directory (default: runs/<config>-seed<N>-<time>)");
  app->add_option("--resume", args->resume,
                  "Continue the run in this directory from its latest checkpoint")
      ->check(CLI::ExistingDirectory);
  app->add_flag("--quiet", args->quiet, "No live progress line");
  app->add_flag("--allow-config-change", args->allow_config_change,
                "With --resume: accept a config.toml edited since the run started (what "
                "changed is printed)");
  app->add_flag("--without-replay", args->without_replay,
                "With --resume: accept a SAC checkpoint whose replay.bin is missing (the resumed "
                "run is then not exact)");
  app->add_flag("--extend-anneal", args->extend_anneal,
                "With --resume --set run.total_steps=N: extend a PPO run whose learning rate "
                "anneals (the decay is recomputed over the new length)");
  app->add_option("--stop-after-updates", args->stop_after_updates,
                  "Stop with a checkpoint after this many updates in this call (continue later "
                  "with --resume)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  app->add_flag(
      "--print-config", args->print_config,
      "Print the fully resolved config (every field, with its doc) and exit without training");
  return {app, [args] { return run_train(*args); }};
}

}  // namespace gammarl::cli
