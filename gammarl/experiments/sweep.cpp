#include "gammarl/experiments/sweep.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "gammarl/core/duration.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/core/stop_signal.hpp"
#include "gammarl/core/toml_parse.hpp"
#include "gammarl/experiments/process.hpp"
#include "gammarl/experiments/sweep_files.hpp"
#include "gammarl/train/run_config.hpp"

extern char** environ;

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {


// Environment steps a run has logged: the env_steps cell of timing.csv's last line.
int64_t logged_steps(const fs::path& run_dir) {
  std::ifstream in(run_dir / "timing.csv", std::ios::ate);
  if (!in) return 0;
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - 200));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const auto comma = last.find(',');
  if (comma == std::string::npos) return 0;
  try {
    return std::stoll(last.substr(comma + 1));
  } catch (const std::exception&) {
    return 0;  // the header, or a line being written
  }
}

struct RunState {
  RunPlan plan;
  fs::path dir;
  int64_t total_steps = 0;
  int64_t steps_at_start = 0;  // logged before this call
  pid_t pid = -1;
  std::chrono::steady_clock::time_point started;
};

// Whether a pending run can start. Only frozen-control runs wait, for the summary.toml of
// their seed's adaptive run; the rest say why it will not come in this call.
enum class Readiness { kReady, kWaiting, kAdaptiveStopped, kAdaptiveFailed, kAdaptiveAbsent };

Readiness readiness(const RunState& run, const fs::path& out, const std::deque<RunState>& pending,
                    const std::map<pid_t, RunState>& running,
                    const std::map<std::string, std::string>& ended) {
  const std::string& source = run.plan.gamma_from;
  // A run with a checkpoint resumes with the gamma in its own config.toml.
  if (source.empty() || fs::exists(run.dir / "checkpoints" / "latest")) return Readiness::kReady;
  if (fs::exists(out / source / "summary.toml")) return Readiness::kReady;
  if (const auto it = ended.find(source); it != ended.end())
    return it->second == "stopped" ? Readiness::kAdaptiveStopped : Readiness::kAdaptiveFailed;
  const auto is_source = [&](const RunState& r) { return r.plan.dir == source; };
  if (std::any_of(pending.begin(), pending.end(), is_source) ||
      std::any_of(running.begin(), running.end(),
                  [&](const auto& r) { return is_source(r.second); }))
    return Readiness::kWaiting;
  return Readiness::kAdaptiveAbsent;
}

std::string not_started_message(const RunState& run, Readiness why, const fs::path& out) {
  const std::string& source = run.plan.gamma_from;
  switch (why) {
    case Readiness::kAdaptiveStopped:
      return fmt::format(
          "run {} not started yet: it trains at the gamma where {} ends, and that run was "
          "stopped before it finished; the same command continues both",
          run.plan.dir, source);
    case Readiness::kAdaptiveFailed:
      return fmt::format(
          "run {} not started: it trains at the gamma where {} ended, and that run failed (see "
          "{})",
          run.plan.dir, source, (out / source / "train.log").string());
    default:
      return fmt::format(
          "run {} not started: it trains at the gamma where {} ended, and {} does not exist (the "
          "adaptive run is not in this shard: run its shard into the same --out first, or copy "
          "its folder here, then run this one again)",
          run.plan.dir, source, (out / source / "summary.toml").string());
  }
}

}  // namespace

void die_with_parent_if_asked() {
  const char* parent = std::getenv(kParentPidVariable);
  if (parent == nullptr) return;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (std::to_string(getppid()) != parent) std::raise(SIGTERM);  // it died before prctl
}

namespace {

// Takes the run's lock (not close-on-exec: the training started next inherits it and holds
// it while it runs). Returns the descriptor, or -1 when another process holds it.
int lock_run(const fs::path& out, const RunPlan& run) {
  const fs::path path = run_lock_path(out, run);
  fs::create_directories(path.parent_path());
  const int fd = open(path.c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0) throw IoError(fmt::format("cannot open '{}': {}", path.string(), std::strerror(errno)));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

void check_plan(const SweepSpec& spec, const std::vector<RunPlan>& plan) {
  std::error_code ec;
  if (!fs::is_regular_file(spec.config, ec))
    throw UsageError(fmt::format("{}: [sweep] config = '{}' is not a readable file", spec.source,
                                 spec.config));
  for (const RunPlan& run : plan) {
    train::RunConfig config;
    try {
      config = train::load_run_config(spec.config, run.overrides, "set");
    } catch (const UsageError& e) {
      throw UsageError(fmt::format("{}: run {}: {}", spec.source, run.dir, e.what()));
    }
    if (&run != &plan.front()) continue;
    // The report draws this column of episodes.csv (the trainer's, then the environment's).
    std::vector<std::string> columns = {"return", "length"};
    for (const auto& name : make_env(config.env, config.env_options)->metric_names())
      columns.push_back(name);
    if (std::find(columns.begin(), columns.end(), spec.metric) == columns.end())
      throw UsageError(fmt::format(
          "{}: [sweep] metric = '{}' is invalid: {} episodes have {}", spec.source, spec.metric,
          config.env, fmt::join(columns, ", ")));
  }
}

std::vector<RunPlan> shard_runs(const std::vector<RunPlan>& plan, int shard_index,
                                int shard_count) {
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    throw UsageError(fmt::format("--shard {}/{} is invalid: expected I/N with 1 <= I <= N",
                                 shard_index + 1, shard_count));
  std::vector<RunPlan> mine;
  for (size_t i = 0; i < plan.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(shard_count)) == shard_index)
      mine.push_back(plan[i]);
  return mine;
}

fs::path run_lock_path(const fs::path& out_dir, const RunPlan& run) {
  std::string name = run.dir;
  std::replace(name.begin(), name.end(), '/', '_');
  return out_dir / ".locks" / (name + ".lock");
}

bool run_is_running(const fs::path& out_dir, const RunPlan& run) {
  const fs::path path = run_lock_path(out_dir, run);
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0;
  close(fd);
  return held;
}

SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  if (options.jobs < 1)
    throw UsageError(fmt::format("--jobs = {} is invalid: expected at least 1", options.jobs));
  const std::vector<RunPlan> all_runs = plan_runs(spec, options.scale);
  std::vector<RunPlan> plan;
  if (options.run_index >= 0) {
    if (options.run_index >= static_cast<int64_t>(all_runs.size()))
      throw UsageError(fmt::format("--run-index {} is invalid: the plan has {} runs (0 to {})",
                                   options.run_index, all_runs.size(), all_runs.size() - 1));
    plan = {all_runs[static_cast<size_t>(options.run_index)]};
  } else {
    plan = shard_runs(all_runs, options.shard_index, options.shard_count);
  }
  const fs::path out(options.out_dir);
  fs::create_directories(out);
  // One sweep per folder at a time: a second one would start the same runs again (a single
  // run of an array task locks only that run, below). The lock is not inherited (O_CLOEXEC):
  // it dies with this process, so a sweep killed with -9 leaves no stale lock behind, even
  // while its trainings finish their last update.
  int lock = -1;
  if (options.run_index < 0) {
    lock = open((out / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock < 0 || flock(lock, LOCK_EX | LOCK_NB) != 0)
      throw UsageError(fmt::format("'{}' is in use by another sweep (wait for it, or stop it)",
                                   options.out_dir));
  }
  struct Unlock {
    int fd;
    ~Unlock() {
      if (fd >= 0) close(fd);
    }
  } unlock{lock};

  // Resolve every run's config first: a bad override stops the sweep before anything runs.
  std::deque<RunState> pending;
  SweepResult result;
  result.runs = static_cast<int64_t>(plan.size());
  int64_t steps_to_do = 0;
  for (const RunPlan& run : plan) {
    RunState state;
    state.plan = run;
    state.dir = out / run.dir;
    state.total_steps = train::load_run_config(spec.config, run.overrides).total_steps;
    if (fs::exists(state.dir / "summary.toml")) {
      ++result.skipped;
      continue;
    }
    state.steps_at_start =
        fs::exists(state.dir / "checkpoints" / "latest") ? logged_steps(state.dir) : 0;
    steps_to_do += state.total_steps - state.steps_at_start;
    pending.push_back(std::move(state));
  }
  write_sweep_record(spec, options);

  StopSignals signals;  // Ctrl-C and SIGTERM: stop launching, pass the stop on, wait
  std::map<pid_t, RunState> running;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start - std::chrono::hours(1);
  const bool tty = isatty(STDERR_FILENO);
  std::ofstream timing(out / "sweep_timing.csv", std::ios::app);
  if (timing.tellp() == 0) timing << "run,status,wall_s\n";
  bool signalled = false;

  std::map<std::string, std::string> ended;  // run folder -> how it ended, in this call
  auto not_started = [&](const RunState& state, const std::string& message, bool stopped) {
    fmt::print(stderr, "{}sweep: {}\n", tty ? "\r\x1b[K" : "", message);
    ++(stopped ? result.stopped : result.failed);
    ended[state.plan.dir] = stopped ? "stopped" : "failed";
    steps_to_do -= state.total_steps - state.steps_at_start;  // so the progress can reach 100%
    timing << fmt::format("{},not-started,0.0\n", state.plan.dir) << std::flush;
  };
  // Frozen-control runs whose adaptive run will not finish in this call are not started.
  auto settle_waiting = [&] {
    for (auto it = pending.begin(); it != pending.end();) {
      const Readiness why = readiness(*it, out, pending, running, ended);
      if (why == Readiness::kReady || why == Readiness::kWaiting) {
        ++it;
        continue;
      }
      not_started(*it, not_started_message(*it, why, out), why == Readiness::kAdaptiveStopped);
      it = pending.erase(it);
    }
  };

  auto launch = [&](RunState state) {
    const bool resume = fs::exists(state.dir / "checkpoints" / "latest");
    std::vector<std::string> overrides = state.plan.overrides;
    std::optional<FrozenSource> frozen_source;
    if (!resume && !state.plan.gamma_from.empty()) {
      // Resolved now, not when the sweep started: the adaptive run may have just finished.
      try {
        frozen_source = read_frozen_source(out / state.plan.gamma_from);
      } catch (const std::runtime_error& e) {
        not_started(state, fmt::format("run {} not started: {}", state.plan.dir, e.what()), false);
        return;
      }
      overrides.push_back(fmt::format("discount.gamma={}", frozen_source->gamma));
    }
    const int run_lock = lock_run(out, state.plan);
    if (run_lock < 0) {
      not_started(state,
                  fmt::format("run {} not started: it is running already (another sweep or "
                              "array task holds {})",
                              state.plan.dir, run_lock_path(out, state.plan).string()),
                  false);
      return;
    }
    struct CloseLock {  // the training holds its inherited copy; this process lets go
      int fd;
      ~CloseLock() { close(fd); }
    } close_lock{run_lock};
    // No checkpoint: start over (a population keeps its members and continues them itself).
    if (!resume && !state.plan.population && fs::exists(state.dir)) fs::remove_all(state.dir);
    fs::create_directories(state.dir);
    if (frozen_source) write_frozen_from(state.dir, *frozen_source);
    std::vector<std::string> args = {options.executable, "train"};
    if (state.plan.population) {  // `gammarl pbt` continues its population by itself
      args = {options.executable, "pbt", "--config", spec.config};
      for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
      args.insert(args.end(), {"--out", state.dir.string()});
    } else if (resume) {
      args.insert(args.end(), {"--resume", state.dir.string()});
    } else {
      args.insert(args.end(), {"--config", spec.config});
      for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
      args.insert(args.end(), {"--out", state.dir.string()});
    }
    args.push_back("--quiet");
    if (options.stop_after_updates >= 0 && !state.plan.population)
      args.insert(args.end(), {"--stop-after-updates", std::to_string(options.stop_after_updates)});
    state.started = std::chrono::steady_clock::now();
    state.pid = spawn(args, state.dir / "train.log");
    running.emplace(state.pid, std::move(state));
  };

  int64_t completed_steps = 0;  // of the runs that ended in this call (the progress and ETA are
                                // this call's: runs done before it are in "done", not in the %)
  auto print_progress = [&](bool final_line) {
    if (!options.progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (!final_line && now - last_print < std::chrono::seconds(tty ? 1 : 30)) return;
    last_print = now;
    int64_t steps = completed_steps;
    for (const auto& [pid, state] : running)
      steps += std::max<int64_t>(0, logged_steps(state.dir) - state.steps_at_start);
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double fraction =
        steps_to_do > 0
            ? std::min(1.0, static_cast<double>(steps) / static_cast<double>(steps_to_do))
            : 1.0;
    const std::string eta =
        fraction > 0 ? format_duration(elapsed * (1.0 - fraction) / fraction) : "?";
    const std::string line = fmt::format(
        "sweep {} ({}): {} done, {} running, {} left | {:.0f}% of the steps left at its start | {} elapsed | ETA {}",
        spec.name, options.scale, result.skipped + result.finished, running.size(),
        static_cast<int64_t>(pending.size()) + result.stopped + result.failed, 100.0 * fraction,
        format_duration(elapsed), eta);
    fmt::print(stderr, "{}{}{}", tty ? "\r\x1b[K" : "", line, tty && !final_line ? "" : "\n");
  };

  // Once stopped, nothing more is launched: the loop only waits for the running trainings.
  while (!running.empty() || (!pending.empty() && !stop_requested())) {
    if (stop_requested() && !signalled) {
      // Pass the stop on (a terminal's Ctrl-C reaches them too; a kill of the sweep does not).
      for (const auto& [pid, state] : running) kill(pid, SIGINT);
      signalled = true;
      result.interrupted = true;
    }
    if (!stop_requested()) settle_waiting();
    while (!stop_requested() && static_cast<int>(running.size()) < options.jobs) {
      // The first run of the plan that can start: a frozen-control run waiting for its
      // adaptive run lets the runs behind it go first.
      const auto next = std::find_if(pending.begin(), pending.end(), [&](const RunState& r) {
        return readiness(r, out, pending, running, ended) == Readiness::kReady;
      });
      if (next == pending.end()) break;
      RunState state = std::move(*next);
      pending.erase(next);
      launch(std::move(state));
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.contains(pid)) {
      RunState state = std::move(running.at(pid));
      running.erase(pid);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - state.started).count();
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const char* verdict = "failed";
      // summary.toml is written when training reached its end: a signal that arrived
      // after that (while the process was exiting) does not make the run unfinished.
      if (fs::exists(state.dir / "summary.toml")) {
        ++result.finished;
        verdict = "finished";
      } else if (code == exit_code::interrupted) {
        ++result.stopped;
        verdict = "stopped";
      } else if (code == exit_code::diverged) {  // a non-finite loss or return: the training's own verdict
        ++result.diverged;
        verdict = "diverged";
        fmt::print(stderr, "{}sweep: run {} diverged: see {}\n", tty ? "\r\x1b[K" : "",
                   state.plan.dir, (state.dir / "train.log").string());
      } else {
        ++result.failed;
        fmt::print(stderr, "{}sweep: run {} failed (exit {}): see {}\n", tty ? "\r\x1b[K" : "",
                   state.plan.dir, code, (state.dir / "train.log").string());
      }
      ended[state.plan.dir] = verdict;
      completed_steps += std::max<int64_t>(0, logged_steps(state.dir) - state.steps_at_start);
      timing << fmt::format("{},{},{:.1f}\n", state.plan.dir, verdict, wall) << std::flush;
      continue;
    }
    print_progress(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (stop_requested()) result.interrupted = true;  // also a stop before any run started
  print_progress(true);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gammarl::experiments
