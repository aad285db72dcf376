// `gammarl sweep FILE`: every discount strategy x seed of one experiment, in parallel.
#include <fmt/core.h>

#include <filesystem>
#include <thread>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/experiments/slurm.hpp"
#include "gammarl/experiments/sweep.hpp"
#include "gammarl/experiments/sweep_status.hpp"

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
  int64_t run_index = -1;    // one run of the plan (a Slurm array task)
  bool status = false, json = false, dry_run = false;
  bool slurm = false;
  experiments::SlurmOptions slurm_options;
};

// The plan, without running anything: every run with its index, folder, state and overrides.
void print_plan(const experiments::SweepSpec& spec, const std::vector<experiments::RunPlan>& plan,
                const std::filesystem::path& out) {
  const experiments::SweepStatus status = experiments::sweep_status(spec, plan, out);
  for (size_t i = 0; i < plan.size(); ++i) {
    const auto s = status.runs[i].second;
    const char* state = s == experiments::RunStatus::done          ? "done (skipped)"
                        : s == experiments::RunStatus::running     ? "running elsewhere"
                        : s == experiments::RunStatus::not_started ? "new"
                                                                   : "resumable";
    if ((s == experiments::RunStatus::failed || s == experiments::RunStatus::diverged) &&
        !std::filesystem::exists(out / plan[i].dir / "checkpoints" / "latest"))
      state = "new (it failed before)";
    std::string overrides;
    for (const auto& o : plan[i].overrides) overrides += " --set " + o;
    if (!plan[i].gamma_from.empty())
      overrides += fmt::format(" --set discount.gamma=<where {} ends>", plan[i].gamma_from);
    fmt::print("{:>4}  {:<28} {:<22}{}\n", i, (out / plan[i].dir).string(), state, overrides);
  }
  fmt::print("{} runs: {} done, {} to run; nothing was run (--dry-run)\n", plan.size(),
             status.all.done, plan.size() - static_cast<size_t>(status.all.done));
}

std::filesystem::path absolute_path(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal();
}

int submit_to_slurm(const SweepArgs& args, const experiments::SweepSpec& spec,
                    const std::vector<experiments::RunPlan>& plan, const std::string& out_dir) {
  experiments::SlurmSweep sweep;
  sweep.name = spec.name;
  sweep.executable = std::filesystem::read_symlink("/proc/self/exe");
  sweep.sweep_file = absolute_path(args.file);
  sweep.out_dir = absolute_path(out_dir);
  sweep.working_dir = std::filesystem::current_path();
  sweep.scale = args.scale;
  if (args.seeds_given) sweep.seeds = args.seeds;
  const auto arrays = experiments::slurm_arrays(sweep, plan, args.slurm_options);
  if (arrays.empty()) {
    fmt::print("every run of {} has finished: nothing to submit\n", spec.name);
    return 0;
  }
  if (args.dry_run) {
    for (const auto& array : arrays) {
      fmt::print("# --- {} ({} tasks){} ---\n{}\n", array.label, array.indices.size(),
                 array.after_previous ? ", submitted with --dependency=afterany:<the job above>"
                                      : "",
                 array.script);
    }
    fmt::print("nothing was submitted (--dry-run)\n");
    return 0;
  }
  const auto ids = experiments::submit_slurm_arrays(arrays, sweep.out_dir);
  for (size_t i = 0; i < arrays.size(); ++i)
    fmt::print("submitted {} ({} array tasks) as Slurm job {}{}\n", arrays[i].label,
               arrays[i].indices.size(), ids[i],
               arrays[i].after_previous ? fmt::format(", after job {}", ids[i - 1]) : "");
  fmt::print("scripts and task logs: {}/slurm/; progress: gammarl sweep {} --scale {} --out {} --status\n",
             sweep.out_dir.string(), args.file, args.scale, sweep.out_dir.string());
  return 0;
}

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
  const auto all_runs = experiments::plan_runs(spec, args.scale);
  experiments::check_plan(spec, all_runs);  // a bad value stops every mode, --dry-run included
  if (args.status) {
    const auto status = experiments::sweep_status(spec, all_runs, options.out_dir);
    if (args.json) {
      fmt::print("{}\n", experiments::status_json(status));
    } else {
      std::vector<std::string> names;
      for (const auto& s : spec.strategies) names.push_back(s.name);
      fmt::print("{}", experiments::format_status(status, names));
    }
    return 0;
  }
  if (args.slurm) return submit_to_slurm(args, spec, all_runs, options.out_dir);
  options.run_index = args.run_index;
  const auto plan = args.run_index >= 0
                        ? all_runs
                        : experiments::shard_runs(all_runs, options.shard_index, options.shard_count);
  if (args.dry_run) {
    print_plan(spec, plan, options.out_dir);
    return 0;
  }
  fmt::print("sweep {} ({} scale): {} strategies x {} seeds, {} runs here{}, {} at a time -> {}\n",
             spec.name, args.scale, spec.strategies.size(), spec.seeds.size(), plan.size(),
             options.shard_count > 1
                 ? fmt::format(" (shard {}/{})", options.shard_index + 1, options.shard_count)
                 : "",
             options.jobs, options.out_dir);
  std::fflush(stdout);
  if (args.run_index >= 0) fmt::print("run index {} only (one array task)\n", args.run_index);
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
  if (r.diverged > 0) return exit_code::diverged;  // a diverged run resumes into the same divergence: not retried
  return (r.interrupted || r.stopped > 0) ? exit_code::interrupted : exit_code::ok;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* app = parent.add_subcommand("sweep", summary_of("sweep"));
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
  app->add_option("--run-index", args->run_index,
                  "Run only run I of the plan (0-based, as --dry-run numbers them): one task of "
                  "a Slurm job array")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  app->add_flag("--dry-run", args->dry_run,
                "Print the plan (each run's index, folder, state and overrides), or with "
                "--slurm the job scripts, and run nothing");
  app->add_flag("--status", args->status,
                "Print where the sweep stands (done, running, failed, diverged, stopped, not "
                "started per strategy; Slurm's queue where squeue is available)");
  app->add_flag("--json", args->json, "With --status: one JSON object instead of the table");
  auto* slurm = app->add_flag("--slurm", args->slurm,
                              "Submit the sweep to Slurm as job arrays, one task per run "
                              "(docs/cluster.md)");
  app->add_option("--partition", args->slurm_options.partition, "With --slurm: the partition")
      ->needs(slurm);
  app->add_option("--time", args->slurm_options.time_limit,
                  "With --slurm: each task's time limit (Slurm syntax, e.g. 4:00:00); the run "
                  "checkpoints and requeues before it")
      ->needs(slurm);
  app->add_option("--cpus-per-run", args->slurm_options.cpus_per_run,
                  "With --slurm: CPUs per task")
      ->needs(slurm)
      ->check(CLI::Range(1, 1024));
  app->add_option("--max-parallel", args->slurm_options.max_parallel,
                  "With --slurm: array tasks running at once")
      ->needs(slurm)
      ->check(CLI::Range(1, 100000));
  app->callback([args] {
    if (args->json && !args->status) throw CLI::ValidationError("--json", "needs --status");
    if (args->run_index >= 0 && (args->slurm || !args->shard.empty()))
      throw CLI::ValidationError("--run-index", "cannot be combined with --slurm or --shard");
  });
  return {app, [args] { return run_sweep_command(*args); }};
}

}  // namespace gammarl::cli
