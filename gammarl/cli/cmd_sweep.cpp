// `gammarl sweep FILE`: every discount strategy x seed of one experiment, in parallel.
#include <fmt/core.h>

#include <filesystem>
#include <thread>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/experiments/sweep.hpp"

namespace gammarl::cli {
namespace {

struct SweepArgs {
  std::string file;
  std::string scale = "quick";
  int jobs = 0;
  std::string out;
  int64_t stop_after_updates = -1;
  std::string shard;         // "I/N"
  std::string seeds;         // replaces the file's seeds: "1-10", "1,3,5", "1-4,8"
  bool seeds_given = false;  // so that `--seeds ""` is refused rather than ignored
};

int run_sweep_command(const SweepArgs& args) {
  experiments::SweepSpec spec = experiments::load_sweep(args.file);
  if (args.seeds_given) spec.seeds = experiments::parse_seed_list(args.seeds);
  experiments::SweepOptions options;
  options.executable = std::filesystem::read_symlink("/proc/self/exe").string();
  options.scale = args.scale;
  options.jobs = args.jobs > 0
                     ? args.jobs
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.out_dir =
      args.out.empty() ? fmt::format("runs/paper-{}/{}", args.scale, spec.name) : args.out;
  options.stop_after_updates = args.stop_after_updates;
  if (!args.shard.empty()) {
    const auto slash = args.shard.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("no slash");
      options.shard_index = std::stoi(args.shard.substr(0, slash)) - 1;
      options.shard_count = std::stoi(args.shard.substr(slash + 1));
    } catch (const std::exception&) {
      throw UsageError(fmt::format(
          "--shard '{}' is invalid: expected I/N, e.g. 1/2 and 2/2 on two machines", args.shard));
    }
  }
  const auto plan = experiments::shard_runs(experiments::plan_runs(spec, args.scale),
                                            options.shard_index, options.shard_count);
  fmt::print("sweep {} ({} scale): {} strategies x {} seeds, {} runs here{}, {} at a time -> {}\n",
             spec.name, args.scale, spec.strategies.size(), spec.seeds.size(), plan.size(),
             options.shard_count > 1
                 ? fmt::format(" (shard {}/{})", options.shard_index + 1, options.shard_count)
                 : "",
             options.jobs, options.out_dir);
  std::fflush(stdout);
  const experiments::SweepResult r = experiments::run_sweep(spec, options);
  fmt::print(
      "{} runs: {} finished now, {} finished before, {} stopped, {} failed, {} diverged ({:.1f} "
      "min)\n",
      r.runs, r.finished, r.skipped, r.stopped, r.failed, r.diverged, r.wall_seconds / 60.0);
  if (r.stopped > 0 || r.failed > 0 || r.interrupted)
    fmt::print("continue with the same command; finished runs are skipped\n");
  else
    fmt::print("report: gammarl report {}\n", options.out_dir);
  if (r.failed > 0) return 1;
  if (r.diverged > 0) return 3;  // a diverged run resumes into the same divergence: not retried
  return (r.interrupted || r.stopped > 0) ? 130 : 0;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* app = parent.add_subcommand(
      "sweep", "Run an experiment: every discount strategy x seed (configs/paper/*.toml)");
  app->add_option("file", args->file, "Sweep file")->required()->check(CLI::ExistingFile);
  app->add_option("--scale", args->scale, "Training length defined in the file: quick or paper")
      ->capture_default_str();
  app->add_option("--jobs", args->jobs, "Runs at a time (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  app->add_option("--out", args->out, "Output folder (default: runs/paper-<scale>/<name>)");
  app->add_option("--shard", args->shard,
                  "Run only shard I of N of the runs (I/N), to spread a sweep over machines");
  app->add_option("--seeds", args->seeds,
                  "Seeds to run instead of the file's: e.g. 1-10, 1,3,5 or 1-4,8")
      ->each([args](const std::string&) { args->seeds_given = true; });
  app->add_option("--stop-after-updates", args->stop_after_updates,
                  "Stop every run after this many updates (they resume on the next call)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  return {app, [args] { return run_sweep_command(*args); }};
}

}  // namespace gammarl::cli
