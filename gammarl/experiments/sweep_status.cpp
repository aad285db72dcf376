#include "gammarl/experiments/sweep_status.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gammarl/experiments/sweep.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

// The last ending sweep_timing.csv records for each run ("finished", "stopped", "failed",
// "diverged", "not-started").
std::map<std::string, std::string> last_endings(const fs::path& out_dir) {
  std::map<std::string, std::string> endings;
  std::ifstream in(out_dir / "sweep_timing.csv");
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find(',');
    const auto second = first == std::string::npos ? first : line.find(',', first + 1);
    if (second == std::string::npos) continue;
    endings[line.substr(0, first)] = line.substr(first + 1, second - first - 1);
  }
  return endings;
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::done: return "done";
    case RunStatus::running: return "running";
    case RunStatus::failed: return "failed";
    case RunStatus::diverged: return "diverged";
    case RunStatus::stopped: return "stopped";
    case RunStatus::not_started: return "not started";
  }
  return "?";
}

void StatusCounts::add(RunStatus status) {
  switch (status) {
    case RunStatus::done: ++done; break;
    case RunStatus::running: ++running; break;
    case RunStatus::failed: ++failed; break;
    case RunStatus::diverged: ++diverged; break;
    case RunStatus::stopped: ++stopped; break;
    case RunStatus::not_started: ++not_started; break;
  }
}

SweepStatus sweep_status(const SweepSpec& spec, const std::vector<RunPlan>& plan,
                         const fs::path& out_dir) {
  SweepStatus status;
  status.name = spec.name;
  status.out_dir = out_dir.string();
  const auto endings = last_endings(out_dir);
  for (const RunPlan& run : plan) {
    const fs::path dir = out_dir / run.dir;
    RunStatus s = RunStatus::not_started;
    const auto ending = endings.find(run.dir);
    if (fs::exists(dir / "summary.toml")) {
      s = RunStatus::done;
    } else if (run_is_running(out_dir, run)) {
      s = RunStatus::running;
    } else if (ending != endings.end() && ending->second == "failed") {
      s = RunStatus::failed;
    } else if (ending != endings.end() && ending->second == "diverged") {
      s = RunStatus::diverged;
    } else if (fs::exists(dir / "checkpoints" / "latest")) {
      s = RunStatus::stopped;
    }
    status.runs.emplace_back(run.dir, s);
    status.by_strategy[run.strategy].add(s);
    status.all.add(s);
  }
  status.slurm_jobs = recorded_slurm_jobs(out_dir);
  status.queue = query_slurm_queue(status.slurm_jobs);
  return status;
}

std::string format_status(const SweepStatus& status, const std::vector<std::string>& strategies) {
  std::string out = fmt::format("sweep {} in {}\n", status.name, status.out_dir);
  out += fmt::format("{:<18} {:>5} {:>8} {:>7} {:>8} {:>8} {:>12}\n", "strategy", "done",
                     "running", "failed", "diverged", "stopped", "not started");
  auto row = [&](const std::string& name, const StatusCounts& c) {
    out += fmt::format("{:<18} {:>5} {:>8} {:>7} {:>8} {:>8} {:>12}\n", name, c.done, c.running,
                       c.failed, c.diverged, c.stopped, c.not_started);
  };
  for (const std::string& name : strategies)
    if (const auto it = status.by_strategy.find(name); it != status.by_strategy.end())
      row(name, it->second);
  row("all", status.all);
  if (!status.slurm_jobs.empty()) {
    std::string jobs;
    for (const auto& id : status.slurm_jobs) jobs += (jobs.empty() ? "" : ", ") + id;
    out += status.queue.pending < 0
               ? fmt::format("slurm jobs {}: squeue is not available here\n", jobs)
               : fmt::format("slurm jobs {}: {} array tasks queued, {} running\n", jobs,
                             status.queue.pending, status.queue.running);
  }
  return out;
}

std::string status_json(const SweepStatus& status) {
  auto counts = [](const StatusCounts& c) {
    return nlohmann::json{{"done", c.done},         {"running", c.running},
                          {"failed", c.failed},     {"diverged", c.diverged},
                          {"stopped", c.stopped},   {"not_started", c.not_started},
                          {"total", c.total()}};
  };
  nlohmann::json j;
  j["name"] = status.name;
  j["out_dir"] = status.out_dir;
  j["totals"] = counts(status.all);
  j["by_strategy"] = nlohmann::json::object();
  for (const auto& [name, c] : status.by_strategy) j["by_strategy"][name] = counts(c);
  j["runs"] = nlohmann::json::array();
  for (const auto& [dir, s] : status.runs) {
    std::string name = to_string(s);
    std::replace(name.begin(), name.end(), ' ', '_');  // "not_started", as in the totals
    j["runs"].push_back({{"run", dir}, {"status", name}});
  }
  j["slurm"] = {{"jobs", status.slurm_jobs},
                {"queued", status.queue.pending < 0 ? nlohmann::json() : nlohmann::json(status.queue.pending)},
                {"running", status.queue.running < 0 ? nlohmann::json() : nlohmann::json(status.queue.running)}};
  return j.dump(2);
}

}  // namespace gammarl::experiments
