#include "gammarl/experiments/slurm.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <regex>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

// Runs a shell command; returns its exit status and standard output.
std::pair<int, std::string> capture(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string output;
  char buffer[4096];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string trim(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string script(const SlurmSweep& sweep, const std::vector<int64_t>& indices,
                   const std::string& label, const SlurmOptions& options) {
  const fs::path logs = sweep.out_dir / "slurm";
  std::string array = array_ranges(indices);
  if (options.max_parallel > 0) array += fmt::format("%{}", options.max_parallel);
  std::string s = "#!/bin/bash\n";
  s += fmt::format(
      "# gammarl sweep {} ({} scale), {}: {} runs as one Slurm job array, one task per run.\n"
      "# Written by `gammarl sweep --slurm`; each task runs one run of the plan into the shared\n"
      "# folder {} and resumes it from its checkpoint when requeued.\n",
      sweep.name, sweep.scale, label, indices.size(), sweep.out_dir.string());
  s += fmt::format("#SBATCH --job-name=gammarl-{}-{}\n", sweep.name, label);
  s += fmt::format("#SBATCH --array={}\n", array);
  s += "#SBATCH --ntasks=1\n";
  s += fmt::format("#SBATCH --cpus-per-task={}\n", options.cpus_per_run);
  if (!options.time_limit.empty()) s += fmt::format("#SBATCH --time={}\n", options.time_limit);
  if (!options.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", options.partition);
  s += "#SBATCH --requeue\n";
  s += fmt::format("#SBATCH --signal=B:USR1@{}\n", options.signal_seconds);
  s += fmt::format("#SBATCH --output={}/%A_%a.out\n", logs.string());
  s += "#SBATCH --open-mode=append\n\n";
  s += fmt::format("cd {} || exit 1\n", shell_quote(sweep.working_dir.string()));
  std::string command = fmt::format(
      "{} sweep {} --scale {} --out {} --jobs 1 --run-index \"$SLURM_ARRAY_TASK_ID\"",
      shell_quote(sweep.executable.string()), shell_quote(sweep.sweep_file.string()),
      shell_quote(sweep.scale), shell_quote(sweep.out_dir.string()));
  if (!sweep.seeds.empty()) command += " --seeds " + shell_quote(sweep.seeds);
  s += command + " &\n";
  s += "pid=$!\n";
  s += "# USR1 (the time limit is near): checkpoint, then requeue this task; it resumes there.\n";
  s += "# TERM (scancel, scontrol requeue, preemption): checkpoint and end; Slurm requeues or not.\n";
  s += "requeue() { kill -INT \"$pid\" 2>/dev/null; wait \"$pid\"; "
       "scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"; exit 0; }\n";
  s += "stop() { kill -INT \"$pid\" 2>/dev/null; wait \"$pid\"; exit 143; }\n";
  s += "trap requeue USR1\ntrap stop TERM\n";
  s += "wait \"$pid\"\n";
  return s;
}

}  // namespace

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string array_ranges(const std::vector<int64_t>& indices) {
  std::vector<std::string> parts;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    parts.push_back(j == i ? std::to_string(indices[i])
                           : fmt::format("{}-{}", indices[i], indices[j]));
    i = j + 1;
  }
  return fmt::format("{}", fmt::join(parts, ","));
}

std::vector<SlurmArray> slurm_arrays(const SlurmSweep& sweep, const std::vector<RunPlan>& plan,
                                     const SlurmOptions& options) {
  if (options.cpus_per_run < 1)
    throw UsageError(fmt::format("--cpus-per-run = {} is invalid: expected at least 1",
                                 options.cpus_per_run));
  if (options.max_parallel < 0)
    throw UsageError(fmt::format("--max-parallel = {} is invalid: expected at least 1",
                                 options.max_parallel));
  // Slurm's own syntax: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
  static const std::regex time_syntax(R"(^(\d+-)?\d+(:\d+){0,2}$)");
  if (!options.time_limit.empty() && !std::regex_match(options.time_limit, time_syntax))
    throw UsageError(fmt::format(
        "--time '{}' is invalid: expected Slurm's syntax, e.g. 90 (minutes), 4:00:00 or 1-12:00:00",
        options.time_limit));
  std::vector<int64_t> runs, frozen;
  for (size_t i = 0; i < plan.size(); ++i) {
    if (fs::exists(sweep.out_dir / plan[i].dir / "summary.toml")) continue;
    (plan[i].gamma_from.empty() ? runs : frozen).push_back(static_cast<int64_t>(i));
  }
  std::vector<SlurmArray> arrays;
  if (!runs.empty()) arrays.push_back({"runs", runs, script(sweep, runs, "runs", options), false});
  if (!frozen.empty())
    arrays.push_back({"frozen-control", frozen,
                      script(sweep, frozen, "frozen-control", options), !runs.empty()});
  return arrays;
}

std::vector<std::string> submit_slurm_arrays(const std::vector<SlurmArray>& arrays,
                                             const fs::path& out_dir) {
  if (capture("command -v sbatch >/dev/null 2>&1").first != 0)
    throw UsageError(
        "sbatch is not on PATH: --slurm submits from a Slurm login node (--dry-run prints the "
        "scripts without submitting them)");
  const fs::path dir = out_dir / "slurm";
  fs::create_directories(dir);
  std::vector<std::string> ids;
  for (const SlurmArray& array : arrays) {
    const fs::path file = dir / fmt::format("{}.sbatch", array.label);
    write_file_atomically(file, array.script);
    std::string command = "sbatch --parsable";
    if (array.after_previous && !ids.empty())
      command += fmt::format(" --dependency=afterany:{}", ids.back());
    command += fmt::format(" {} 2>&1", shell_quote(file.string()));
    const auto [status, output] = capture(command);
    // --parsable prints "jobid" or "jobid;cluster".
    std::string id = trim(output);
    if (const auto semicolon = id.find(';'); semicolon != std::string::npos) id.resize(semicolon);
    if (status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error(
          fmt::format("`{}` failed (exit {}): {}", command, status, trim(output)));
    ids.push_back(id);
    std::ofstream jobs(dir / "jobs.txt", std::ios::app);
    jobs << id << ' ' << array.label << '\n';
    if (!jobs) throw IoError(fmt::format("cannot write '{}'", (dir / "jobs.txt").string()));
  }
  return ids;
}

std::vector<std::string> recorded_slurm_jobs(const fs::path& out_dir) {
  std::vector<std::string> ids;
  std::ifstream in(out_dir / "slurm" / "jobs.txt");
  std::string id, label;
  while (in >> id >> label) ids.push_back(id);
  return ids;
}

SlurmQueue query_slurm_queue(const std::vector<std::string>& job_ids) {
  SlurmQueue queue;
  if (job_ids.empty() || capture("command -v squeue >/dev/null 2>&1").first != 0) return queue;
  const auto [status, output] =
      capture(fmt::format("squeue -h -r -j {} -o %T 2>/dev/null", fmt::join(job_ids, ",")));
  if (status != 0) return queue;
  queue.pending = queue.running = 0;
  size_t start = 0;
  while (start < output.size()) {
    const size_t end = std::min(output.find('\n', start), output.size());
    const std::string state = output.substr(start, end - start);
    if (state == "PENDING" || state == "REQUEUED") ++queue.pending;
    if (state == "RUNNING" || state == "COMPLETING") ++queue.running;
    start = end + 1;
  }
  return queue;
}

}  // namespace gammarl::experiments
