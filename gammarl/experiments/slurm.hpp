#pragma once
// A sweep as Slurm job arrays: one array task per run of the plan, each task running that one
// run (`gammarl sweep FILE --run-index $SLURM_ARRAY_TASK_ID`) into the shared output folder.
//
// Why job arrays and not a scheduler of our own: the cluster's scheduler already queues,
// limits (`%K`), requeues and accounts; gammarl only has to make one run per task resumable.
// A task checkpoints and exits on SIGTERM (scancel, `scontrol requeue`, preemption) and on
// SIGUSR1, which `--signal=B:USR1@S` sends S seconds before the time limit: the task then
// requeues itself and, started again, resumes its run exactly from the checkpoint.
//
// Frozen-control runs train at the gamma their seed's adaptive run ended at, so they go in a
// second array that starts after the first has ended (`--dependency=afterany:<first>`).
// Finished runs (summary.toml) are left out of both. docs/cluster.md shows a script.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gammarl/experiments/sweep_spec.hpp"

namespace gammarl::experiments {

struct SlurmOptions {
  std::string partition;      // empty: the cluster's default partition
  std::string time_limit;     // sbatch --time (e.g. "2:00:00"); empty: the partition's
  int cpus_per_run = 1;       // --cpus-per-task of every task
  int max_parallel = 0;       // array tasks running at once (%K); 0: as many as Slurm allows
  int signal_seconds = 120;   // SIGUSR1 this long before the time limit
};

// What every task runs: `executable sweep sweep_file --scale scale --out out_dir
// --run-index I [--seeds seeds]` from working_dir. Paths should be absolute (shared
// filesystem).
struct SlurmSweep {
  std::string name;  // the sweep's name: the job names
  std::filesystem::path executable, sweep_file, out_dir, working_dir;
  std::string scale;
  std::string seeds;  // the --seeds given to the sweep, if any (the plan's indices depend on it)
};

// One job array: the run indices of the plan it runs, and the script.
struct SlurmArray {
  std::string label;             // "runs" or "frozen-control"
  std::vector<int64_t> indices;  // into the plan
  std::string script;            // the sbatch script (the dependency is given to sbatch)
  bool after_previous = false;   // starts once the previous array has ended
};

// The arrays for the runs of the plan that have not finished (no summary.toml under out_dir);
// none when every run has finished. Throws UsageError on bad options.
std::vector<SlurmArray> slurm_arrays(const SlurmSweep& sweep, const std::vector<RunPlan>& plan,
                                     const SlurmOptions& options);

// "0-3,5,9-11": Slurm's --array list for sorted indices.
std::string array_ranges(const std::vector<int64_t>& indices);

// Quotes text for a POSIX shell.
std::string shell_quote(const std::string& text);

// Writes each script under out_dir/slurm/ and submits it with `sbatch --parsable` (the second
// with the first's job id as its dependency); records the job ids in out_dir/slurm/jobs.txt.
// Returns the job ids. Throws std::runtime_error naming the command when sbatch fails.
std::vector<std::string> submit_slurm_arrays(const std::vector<SlurmArray>& arrays,
                                             const std::filesystem::path& out_dir);

// The job ids recorded by submit_slurm_arrays (empty when none).
std::vector<std::string> recorded_slurm_jobs(const std::filesystem::path& out_dir);

// Array tasks of those jobs that Slurm still has queued (PENDING) and running, from
// `squeue`; -1 each when squeue is not available.
struct SlurmQueue {
  int64_t pending = -1, running = -1;
};
SlurmQueue query_slurm_queue(const std::vector<std::string>& job_ids);

}  // namespace gammarl::experiments
