#pragma once
// Where a sweep stands, read from its output folder alone, so it works the same for a local
// sweep, one spread over machines with --shard, and a Slurm sweep (whose queue is added from
// squeue where it is available).
//
// Each run of the plan is, in this order of precedence:
//   done      - summary.toml exists (it reached total_steps)
//   running   - a training holds the run's lock (experiments/sweep.hpp, run_lock_path)
//   failed    - its last ending recorded in sweep_timing.csv is "failed" (or it was not
//               started because its adaptive run failed)
//   diverged  - likewise "diverged" (a non-finite loss or return)
//   stopped   - it has a checkpoint: the same sweep command resumes it
//   not started - none of the above (a folder without a checkpoint starts again)
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gammarl/experiments/slurm.hpp"
#include "gammarl/experiments/sweep_spec.hpp"

namespace gammarl::experiments {

enum class RunStatus { done, running, failed, diverged, stopped, not_started };
const char* to_string(RunStatus status);

struct StatusCounts {
  int64_t done = 0, running = 0, failed = 0, diverged = 0, stopped = 0, not_started = 0;
  void add(RunStatus status);
  int64_t total() const { return done + running + failed + diverged + stopped + not_started; }
};

struct SweepStatus {
  std::string name, out_dir;
  std::vector<std::pair<std::string, RunStatus>> runs;  // plan order: run folder, status
  std::map<std::string, StatusCounts> by_strategy;      // the spec's strategies
  StatusCounts all;
  std::vector<std::string> slurm_jobs;  // recorded by --slurm
  SlurmQueue queue;                     // -1 when unknown
};

SweepStatus sweep_status(const SweepSpec& spec, const std::vector<RunPlan>& plan,
                         const std::filesystem::path& out_dir);

// A table, one line per strategy and a total line.
std::string format_status(const SweepStatus& status, const std::vector<std::string>& strategies);
// One JSON object: name, out_dir, totals, by_strategy, runs, slurm.
std::string status_json(const SweepStatus& status);

}  // namespace gammarl::experiments
