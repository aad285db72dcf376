#include "gammarl/train/trainer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <csignal>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "gammarl/core/duration.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/core/stop_signal.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/nn/runtime.hpp"
#include "gammarl/train/build_info.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/csv_log.hpp"
#include "gammarl/train/learner.hpp"
#include "gammarl/train/ranks.hpp"
#include "gammarl/train/resources.hpp"
#include "gammarl/train/run_lock.hpp"

namespace gammarl::train {
namespace fs = std::filesystem;
namespace {

class Progress {
 public:
  Progress(bool enabled, std::vector<std::string> metric_names)
      : enabled_(enabled), tty_(isatty(STDERR_FILENO)), metric_names_(std::move(metric_names)) {}

  void episode(double episode_return, const std::vector<double>& metrics) {
    returns_.push_back(episode_return);
    recent_metrics_.push_back(metrics);
    if (returns_.size() > kWindow) {
      returns_.pop_front();
      recent_metrics_.pop_front();
    }
  }

  void update(int64_t update, int64_t updates, int64_t env_steps, int64_t total_steps,
              double steps_per_s, double gamma, bool final_line) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!tty_ && !final_line && now - last_print_ < std::chrono::seconds(10)) return;
    last_print_ = now;
    std::string line = fmt::format("update {}/{} | steps {} | {:.0f} steps/s", update, updates,
                                   env_steps, steps_per_s);
    if (!returns_.empty()) {
      line += fmt::format(" | return {:.2f}",
                          std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size());
      for (size_t m = 0; m < metric_names_.size(); ++m) {
        double sum = 0;
        for (const auto& row : recent_metrics_) sum += row[m];
        line += fmt::format(" | {} {:.2f}", metric_names_[m], sum / recent_metrics_.size());
      }
    }
    line += fmt::format(" | gamma {:.4f} | ETA {}", gamma,
                        format_duration(static_cast<double>(total_steps - env_steps) /
                                        std::max(steps_per_s, 1e-9)));
    fmt::print(stderr, "{}{}{}", tty_ ? "\r\x1b[K" : "", line, tty_ && !final_line ? "" : "\n");
  }

 private:
  static constexpr size_t kWindow = 20;
  bool enabled_, tty_;
  std::vector<std::string> metric_names_;
  std::deque<double> returns_;
  std::deque<std::vector<double>> recent_metrics_;
  std::chrono::steady_clock::time_point last_print_{};
};

// A new run writes into a new or empty folder only: never into / or the home folder, and
// never among someone's files (`--out .` in a source tree, say).
void check_new_run_dir(const fs::path& run_dir) {
  std::error_code ec;
  const fs::path where = fs::weakly_canonical(fs::absolute(run_dir), ec);
  const char* home = std::getenv("HOME");
  if (where == where.root_path() ||
      (home != nullptr && *home != '\0' && where == fs::weakly_canonical(home, ec)))
    throw UsageError(fmt::format(
        "--out '{}' is {}: a run needs a folder of its own (e.g. runs/NAME)", run_dir.string(),
        where == where.root_path() ? "the root folder" : "the home folder"));
  if (!fs::exists(run_dir)) return;
  if (!fs::is_directory(run_dir))
    throw UsageError(fmt::format("--out '{}' is a file, not a folder", run_dir.string()));
  if (fs::exists(run_dir / "config.toml"))
    throw UsageError(
        fmt::format("'{}' already holds a run: resume it with --resume, or choose another --out",
                    run_dir.string()));
  // What a sweep puts in a run's folder before it starts the training, and the lock of a
  // training that stopped before it wrote config.toml.
  static const std::set<std::string> kSweepFiles = {"train.log", "frozen_from.toml", ".lock"};
  for (const auto& entry : fs::directory_iterator(run_dir))
    if (!kSweepFiles.contains(entry.path().filename().string()))
      throw UsageError(fmt::format(
          "--out '{}' is a folder with other files in it ({}): choose a new or empty folder",
          run_dir.string(), entry.path().filename().string()));
}

// A new run's folder; one that cannot be made (a read-only disk, no permission) is a
// runtime failure (exit 1) in gammarl's own words, not std::filesystem's.
void create_run_dir(const fs::path& run_dir) {
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec)
    throw IoError(fmt::format("cannot create the run folder '{}': {}", run_dir.string(),
                              ec.message()));
}

const std::vector<std::string> kScheduleColumns = {"gamma",  "gamma_hi", "adv_lo", "adv_hi",
                                                   "adv_se", "moved",    "sigma",  "frozen"};

}  // namespace

TrainSummary train(const RunConfig& config, const TrainOptions& options) {
  const fs::path run_dir(options.run_dir);
  // A data-parallel run (mpirun -np R, docs/cluster.md): every rank trains, rank 0 alone
  // writes the run's files.
  dist::Collective& ranks = dist::world();
  const bool lead = ranks.rank() == 0;
  // Every field first (a library caller's config did not come through load_run_config): a
  // bad value is refused before a folder, a thread or an environment pool exists.
  validate(config);
  if (!options.resume) check_new_run_dir(run_dir);
  ranks.barrier();  // every rank has looked at the folder before rank 0 writes into it
  std::optional<RunLock> lock;  // rank 0 writes the run's files: it alone holds the folder
  if (options.resume && !fs::is_directory(run_dir))
    throw UsageError(fmt::format("'{}' is not a folder: there is no run to resume", run_dir.string()));
  if (lead) {
    if (!options.resume) create_run_dir(run_dir);
    lock.emplace(run_dir);
    // Another training may have started and stopped here between the check and the lock.
    if (!options.resume) check_new_run_dir(run_dir);
  }
  nn::configure_runtime(config.torch_threads);

  // Environments: env i is seeded seed + i, built on the thread that steps it.
  // One environment first: it reports a bad name or option before threads start, and what
  // it takes in memory sizes the resource check.
  const int64_t resident_before = resident_bytes();
  {
    const auto probe = make_env(config.env, config.env_options);
    const int64_t per_env = env_bytes_since(resident_before);
    const Space& act = probe->action_space();
    check_resources(config, probe->observation_space().size(),
                    act.is_discrete() ? act.n() : act.size(), per_env);
  }
  // Rank r holds the run's environments r E .. r E + E - 1 (E = num_envs per rank).
  VectorEnv envs([&](int64_t) { return make_env(config.env, config.env_options); },
                 num_envs(config), static_cast<int>(config.env_threads));
  const int64_t env_offset = ranks.rank() * envs.num_envs();
  const int64_t run_envs = ranks.size() * envs.num_envs();
  auto schedule =
      options.controller ? options.controller() : discount::make_controller(config.discount);
  const std::unique_ptr<Learner> learner =
      make_learner(config, envs.observation_space(), envs.action_space(),
                   discount::critic_layout(*schedule), true, envs.env(0).goal_spec(), ranks);

  TrainerState state;
  std::optional<std::string> checkpoint;
  const std::string resolved = to_toml(config);
  if (options.resume) {
    checkpoint = latest_checkpoint(run_dir.string(), options.without_replay
                                                         ? std::set<std::string>{"replay.bin"}
                                                         : std::set<std::string>{});
    if (!ranks.solo()) {  // rank 0's choice for every rank (their views of a shared disk may lag)
      const std::string chosen = ranks.broadcast(checkpoint.value_or(""));
      checkpoint = chosen.empty() ? std::nullopt : std::optional<std::string>(chosen);
    }
    if (!checkpoint) {
      if (!fs::exists(run_dir / "config.toml"))
        throw UsageError(fmt::format("'{}' is not a run folder (no config.toml) and has no "
                                     "checkpoint to resume from",
                                     run_dir.string()));
      // The run stopped before its first checkpoint: it has nothing to lose.
      if (lead)
        fmt::print(stderr, "gammarl: '{}' has no checkpoint yet: starting the run afresh\n",
                   run_dir.string());
    }
  }
  if (checkpoint) {
    state = read_trainer_state(*checkpoint);
    if (!state.config.empty() && state.config != resolved) {
      std::vector<std::string> changes = config_changes(state.config, resolved);
      if (options.extend_to_steps >= 0)  // the one change an extension makes
        std::erase_if(changes, [](const std::string& c) { return c.starts_with("run.total_steps:"); });
      if (!changes.empty() && !options.allow_config_change)
        throw UsageError(fmt::format(
            "cannot resume '{}': its config.toml differs from the config the run started with "
            "({}); restore it, or pass --allow-config-change to resume with the new one",
            run_dir.string(), fmt::join(changes, ", ")));
      if (!changes.empty() && lead)
        fmt::print(stderr, "gammarl: resuming '{}' with a changed config: {}\n",
                   run_dir.string(), fmt::join(changes, ", "));
    }
    try {
      learner->load(*checkpoint, !options.without_replay);
      learner->rng().set_state(state.sampler);
      schedule->load_state(state.schedule);
      const std::vector<uint8_t> mine = env_state_for_rank(state.environments, ranks, *checkpoint);
      StateReader reader(mine);
      envs.load_state(reader);
    } catch (const std::runtime_error& e) {  // a reader's "truncated", say: name the checkpoint
      throw std::runtime_error(fmt::format("cannot resume from '{}': {}", *checkpoint, e.what()));
    }
    if (options.extend_to_steps >= 0 && lead) {
      // The run is longer now: its config says so, and it is no longer finished.
      write_file_atomically(run_dir / "config.toml", resolved);
      fs::remove(run_dir / "summary.toml");
    }
  } else {
    envs.reset(config.seed + static_cast<uint64_t>(env_offset));
    if (lead) write_file_atomically(run_dir / "config.toml", resolved);
  }

  std::vector<std::string> episode_columns = {"episode", "env_steps", "env",
                                              "return",  "length",    "terminated"};
  for (const auto& name : envs.metric_names()) episode_columns.push_back(name);
  episode_columns.push_back("gamma");
  std::vector<std::string> update_columns = {"update", "env_steps", "episodes"};
  for (const auto& name : learner->metric_names()) update_columns.push_back(name);
  update_columns.insert(update_columns.end(), kScheduleColumns.begin(), kScheduleColumns.end());
  std::optional<CsvLog> episodes_csv, updates_csv;  // rank 0's
  // Wall-clock figures differ run to run, so they live apart from the reproducible metrics.
  std::ofstream timing;
  if (lead) {
    episodes_csv.emplace((run_dir / "episodes.csv").string(), episode_columns,
                         checkpoint ? state.episodes_csv_size : -1, state.episodes_csv_hash);
    updates_csv.emplace((run_dir / "updates.csv").string(), update_columns,
                        checkpoint ? state.updates_csv_size : -1, state.updates_csv_hash);
    timing.open(run_dir / "timing.csv", checkpoint ? std::ios::app : std::ios::trunc);
    if (!checkpoint) timing << "update,env_steps,wall_s,steps_per_s\n";
  }

  const int64_t batch = learner->vector_steps_per_iteration() * run_envs;
  const int64_t updates = (config.total_steps + batch - 1) / batch;
  Progress progress(options.progress && lead, envs.metric_names());
  // Rank 0's setting for every rank (its environment need not reach the others' nodes).
  const int64_t check_every =
      ranks.solo() ? check_ranks_every()
                   : std::stoll(ranks.broadcast(std::to_string(check_ranks_every())));
  StopSignals signals;
  const auto start = std::chrono::steady_clock::now();
  const int64_t first_update = state.update;

  auto save = [&] {
    check_ranks_agree(learner->checksum(), ranks, state.update);
    StateWriter env_state;
    envs.save_state(env_state);
    state.environments = gather_env_states(env_state.data(), ranks);
    if (!lead) return;
    state.sampler = learner->rng().state();
    state.schedule = schedule->state();
    state.episodes_csv_size = episodes_csv->size();
    state.updates_csv_size = updates_csv->size();
    state.episodes_csv_hash = episodes_csv->checksum();
    state.updates_csv_hash = updates_csv->checksum();
    state.config = resolved;
    write_checkpoint(
        run_dir.string(), state, [&](const std::string& dir) { learner->save(dir); },
        config.keep_checkpoints);
  };
  // Ctrl-C or SIGTERM on any rank stops every rank at the same update.
  auto stop_requested = [&] {
    const bool here = gammarl::stop_requested();
    return ranks.solo() ? here : ranks.sum(here ? 1.0 : 0.0) > 0;
  };

  // A study of the schedule alone needs no training after the freeze (everything up to it
  // is exactly what the full run does): such a run ends there, as finished.
  auto done = [&] {
    return state.update >= updates || (config.stop_at_freeze && state.frozen_at_update >= 0);
  };
  // A non-finite number stops the run before anything of the broken state is saved: the
  // last checkpoint stays the last finite one, and no summary.toml marks the run finished.
  auto diverged = [&](const std::string& what, double value) {
    const auto last = latest_checkpoint(run_dir.string());
    throw DivergedError(fmt::format(
        "update {}: {} is {}; the run stops here (last finite checkpoint: {})", state.update + 1,
        what, value, last ? *last : std::string("none")));
  };
  std::vector<EpisodeAt> ended;
  while (!done() && !stop_requested()) {
    if (options.stop_after_updates >= 0 &&
        state.update - first_update >= options.stop_after_updates)
      break;
    const int64_t steps_before = state.env_steps;
    const double gamma = schedule->gamma();
    const double done_fraction = static_cast<double>(state.update) / static_cast<double>(updates);
    double non_finite_return = 0;
    bool any_non_finite_return = false;
    ended.clear();
    const IterationResult m =
        learner->iterate(envs, *schedule, done_fraction, [&](const EpisodeRecord& e, int64_t step) {
          ended.push_back({step, e});
          ended.back().record.env_index += env_offset;
        });
    // Every rank's episodes, in the order of one process stepping all the environments.
    for (const auto& [step, e] : gather_episodes(ended, ranks)) {
      std::vector<std::string> row = {std::to_string(state.episodes),
                                      std::to_string(steps_before + (step + 1) * run_envs),
                                      std::to_string(e.env_index),
                                      cell(e.episode_return),
                                      std::to_string(e.length),
                                      e.terminated ? "1" : "0"};
      for (double value : e.metrics) row.push_back(cell(value));
      row.push_back(cell(gamma));
      episodes_csv->row(row);
      if (!std::isfinite(e.episode_return))
        non_finite_return = e.episode_return, any_non_finite_return = true;
      progress.episode(e.episode_return, e.metrics);
      ++state.episodes;
    }
    if (!ranks.solo()) {  // rank 0 counted and checked them: every rank learns its findings
      std::array<double, 3> found{lead ? static_cast<double>(state.episodes) : 0.0,
                                  any_non_finite_return ? 1.0 : 0.0,
                                  lead ? non_finite_return : 0.0};
      ranks.sum(std::span<double>(found));
      state.episodes = static_cast<int64_t>(found[0]);
      any_non_finite_return = found[1] > 0;
      non_finite_return = found[2];
    }
    if (any_non_finite_return) diverged("an episode return", non_finite_return);
    for (const Metric& metric : m.metrics)
      if (!std::isfinite(metric.value)) diverged(metric.name, metric.value);
    for (size_t k = 0; k < m.measurement.advantage.size(); ++k)
      if (!std::isfinite(m.measurement.advantage[k]))
        diverged(fmt::format("A({})", m.measurement.gammas[k]), m.measurement.advantage[k]);
    if (!std::isfinite(m.measurement.td_error_sq))
      diverged("the TD error", m.measurement.td_error_sq);
    state.env_steps += batch;
    discount::Measurement measurement = m.measurement;
    measurement.env_steps = state.env_steps;
    if (m.learned) schedule->observe(measurement);
    ++state.update;
    if (schedule->frozen() && state.frozen_at_update < 0) state.frozen_at_update = state.update;

    std::map<std::string, double> values;
    for (const auto& [key, value] : schedule->log_values()) values[key] = value;
    // The measurement's columns: A of the first and second discounts measured.
    if (!measurement.advantage.empty()) values["adv_lo"] = measurement.advantage[0];
    if (measurement.advantage.size() > 1) values["adv_hi"] = measurement.advantage[1];
    std::vector<std::string> row = {std::to_string(state.update), std::to_string(state.env_steps),
                                    std::to_string(state.episodes)};
    for (const Metric& metric : m.metrics) row.push_back(cell(metric.value));
    for (const auto& column : kScheduleColumns)
      row.push_back(values.contains(column) ? cell(values[column]) : "");
    if (check_every > 0 && state.update % check_every == 0)
      check_ranks_agree(learner->checksum(), ranks, state.update);
    if (!lead) {
      if (state.update % config.checkpoint_every == 0 && !done()) save();
      continue;
    }
    updates_csv->row(row);

    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double steps_per_s =
        static_cast<double>(state.env_steps - (first_update * batch)) / std::max(wall, 1e-9);
    timing << fmt::format("{},{},{:.3f},{:.1f}\n", state.update, state.env_steps, wall, steps_per_s)
           << std::flush;
    if (!timing) throw io_error("write", run_dir / "timing.csv", errno);
    progress.update(state.update, updates, state.env_steps, updates * batch, steps_per_s,
                    schedule->gamma(), state.update == updates);
    if (state.update % config.checkpoint_every == 0 && !done()) save();
  }
  save();  // at the end, on Ctrl-C, or after stop_after_updates

  TrainSummary summary;
  summary.updates = state.update;
  summary.env_steps = state.env_steps;
  summary.episodes = state.episodes;
  summary.finished = done();
  summary.schedule = schedule->kind();
  summary.gamma = schedule->gamma();
  summary.frozen = schedule->frozen();
  summary.frozen_at_update = state.frozen_at_update;
  if (summary.finished && lead) {
    // The marker of a finished run (sweeps skip such runs), written atomically.
    std::ostringstream out;
    out << "# written when the run reached run.total_steps\n"
          << fmt::format("updates = {}\nenv_steps = {}\nepisodes = {}\nschedule = \"{}\"\n",
                         summary.updates, summary.env_steps, summary.episodes, summary.schedule)
          << fmt::format("gamma = {}\nfrozen = {}\nfrozen_at_update = {}\n", summary.gamma,
                         summary.frozen ? "true" : "false", summary.frozen_at_update)
          << fmt::format("stopped_at_freeze = {}\n",
                         state.update < updates ? "true" : "false");
    if (!ranks.solo()) out << fmt::format("ranks = {}\n", ranks.size());
    for (const auto& [key, value] : schedule->summary_values())
      out << fmt::format("{} = {}\n", key, value);
    out << build_info_toml();  // a table: after every top-level key
    write_file_atomically(run_dir / "summary.toml", out.str());
  }
  return summary;
}

namespace {
// The run's config with run.total_steps raised, or a UsageError saying why it cannot be.
RunConfig extended(RunConfig config, const std::string& run_dir, const TrainOptions& options) {
  const int64_t steps = options.extend_to_steps;
  if (steps <= config.total_steps)
    throw UsageError(fmt::format(
        "run.total_steps = {} does not extend '{}': it already trains for {} steps; give a "
        "larger number",
        steps, run_dir, config.total_steps));
  if (config.stop_at_freeze)
    throw UsageError(fmt::format(
        "'{}' has run.stop_at_freeze = true: it ends at the freeze whatever its length, so "
        "extending it would change nothing",
        run_dir));
  if (config.algo == "ppo" && config.ppo.anneal_lr && !options.extend_anneal)
    throw UsageError(fmt::format(
        "'{}' anneals its learning rate to 0 over its {} steps (ppo.anneal_lr = true): "
        "extended to {}, the decay is recomputed over the new length and the rate jumps back "
        "to about {:.3g} x ppo.learning_rate. Pass --extend-anneal to accept that, or start a new run",
        run_dir, config.total_steps, steps,
        1.0 - static_cast<double>(config.total_steps) / static_cast<double>(steps)));
  config.total_steps = steps;
  return config;
}
}  // namespace

TrainSummary resume(const std::string& run_dir, const TrainOptions& options) {
  RunConfig config = load_run_folder_config(run_dir);
  if (options.extend_to_steps >= 0) config = extended(std::move(config), run_dir, options);
  TrainOptions resumed = options;
  resumed.run_dir = run_dir;
  resumed.resume = true;
  return train(config, resumed);
}

}  // namespace gammarl::train
