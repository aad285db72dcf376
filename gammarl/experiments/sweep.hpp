#pragma once
// Runs a sweep: every run of the plan as its own `gammarl train` process, `jobs` at a time,
// each in its own folder under the output folder (config, metrics, checkpoints, train.log).
//
// Resumable: a run with summary.toml (it reached total_steps) is skipped; a run with a
// checkpoint is continued with `train --resume` (exactly, see docs/ppo.md); a run that
// left no checkpoint starts again. Ctrl-C (SIGINT) or SIGTERM stops launching, passes the
// signal on to the running trainings (each writes a checkpoint) and waits for them, so the
// same command continues the sweep later. A sweep killed outright (kill -9) takes its
// trainings with it (each gets SIGTERM and checkpoints), and leaves no lock behind.
//
// Frozen-control runs start only once the same seed's adaptive run has written its
// summary.toml in the same output folder (they wait for it with jobs > 1); their gamma is read
// from it at launch, added as discount.gamma (so config.toml shows it) and recorded in the
// run's frozen_from.toml. If that adaptive run fails, is stopped, or is absent (another shard
// that has not run here), the frozen-control run is not started, with a message saying why:
// it is never trained at a gamma other than the one its adaptive run ended at.
#include <cstdint>
#include <filesystem>
#include <string>

#include "gammarl/experiments/sweep_spec.hpp"

namespace gammarl::experiments {

// Set in every training a sweep starts, to the sweep's pid: the training then dies with
// the sweep (see die_with_parent_if_asked).
inline constexpr const char* kParentPidVariable = "GAMMARL_PARENT_PID";

// In a process started by a sweep: ask the kernel to send SIGTERM (a checkpoint, then exit)
// when the sweep dies, and stop at once if it is already gone. Elsewhere: nothing.
void die_with_parent_if_asked();

struct SweepOptions {
  std::string executable;  // the gammarl program (its `train` subcommand runs each run)
  std::string out_dir;
  std::string scale = "quick";
  int jobs = 2;
  bool progress = true;
  int64_t stop_after_updates = -1;  // passed to every training (tests: an interrupted sweep)
  // Past one machine: run only the runs i with i % shard_count == shard_index (the plan's
  // order); copy the run folders together afterwards and `gammarl report` reads them all.
  int shard_index = 0, shard_count = 1;
  // One run only: index run_index (0-based) of the whole plan, as one task of a Slurm job
  // array does (docs/cluster.md). Other tasks run the other runs into the same folder at the
  // same time, so the folder is not locked as a whole: each run's own lock guards it.
  int64_t run_index = -1;
};

struct SweepResult {
  int64_t runs = 0;
  int64_t skipped = 0;      // already finished before this call
  int64_t finished = 0;     // finished in this call
  int64_t stopped = 0;      // stopped early (Ctrl-C or stop_after_updates): resumable; also
                            // frozen-control runs not started because adaptive was stopped
  int64_t failed = 0;       // exited with an error (see the run's train.log)
  int64_t diverged = 0;     // stopped on a non-finite loss or return (exit 3), or a
                            // frozen-control run not started: its adaptive run failed or is absent
  double wall_seconds = 0;  // this call
  bool interrupted = false;
};

SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options);

// Every run's resolved config (the sweep's config file with its set lists: validated as
// `gammarl train` would), and the metric against the environment's episodes.csv columns: a
// UsageError naming the sweep file, the run and the field, before anything is written.
// `gammarl sweep` calls it for every plan, --dry-run and --slurm included.
void check_plan(const SweepSpec& spec, const std::vector<RunPlan>& plan);

// The runs of this shard, in plan order.
std::vector<RunPlan> shard_runs(const std::vector<RunPlan>& plan, int shard_index, int shard_count);

// The lock file of one run of a sweep folder. The training holds it (inherited from the sweep
// that started it) for as long as it runs, so `gammarl sweep --status` and a second sweep or
// array task see a run that is running, wherever it was started from.
std::filesystem::path run_lock_path(const std::filesystem::path& out_dir, const RunPlan& run);
// Whether some process holds that lock now.
bool run_is_running(const std::filesystem::path& out_dir, const RunPlan& run);

}  // namespace gammarl::experiments
