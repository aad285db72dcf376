#include "gammarl/train/trainer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/core/stop_signal.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/nn/runtime.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/learner.hpp"
#include "gammarl/train/progress.hpp"
#include "gammarl/train/ranks.hpp"
#include "gammarl/train/resources.hpp"
#include "gammarl/train/run_folder.hpp"
#include "gammarl/train/run_lock.hpp"
#include "gammarl/train/run_logs.hpp"

namespace gammarl::train {
namespace fs = std::filesystem;
namespace {

// The checkpoint a resume continues from (rank 0's choice for every rank: their views of a
// shared disk may lag), or none when the run stopped before its first one.
std::optional<std::string> resume_checkpoint(const fs::path& run_dir, const TrainOptions& options,
                                             dist::Collective& ranks, bool lead) {
  std::optional<std::string> checkpoint = latest_checkpoint(
      run_dir.string(), options.without_replay ? std::set<std::string>{"replay.bin"}
                                               : std::set<std::string>{});
  if (!ranks.solo()) {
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
  return checkpoint;
}

// A resume with another config than the run began with is refused unless asked for (then
// what changed is printed); an extension's own change of run.total_steps is expected.
void check_config_unchanged(const std::string& recorded, const std::string& resolved,
                            const fs::path& run_dir, const TrainOptions& options, bool lead) {
  if (recorded.empty() || recorded == resolved) return;
  std::vector<std::string> changes = config_changes(recorded, resolved);
  if (options.extend_to_steps >= 0)
    std::erase_if(changes, [](const std::string& c) { return c.starts_with("run.total_steps:"); });
  if (changes.empty()) return;
  if (!options.allow_config_change)
    throw UsageError(fmt::format(
        "cannot resume '{}': its config.toml differs from the config the run started with "
        "({}); restore it, or pass --allow-config-change to resume with the new one",
        run_dir.string(), fmt::join(changes, ", ")));
  if (lead)
    fmt::print(stderr, "gammarl: resuming '{}' with a changed config: {}\n", run_dir.string(),
               fmt::join(changes, ", "));
}

// The first non-finite number an iteration produced (a metric, an advantage, the TD error).
std::optional<std::pair<std::string, double>> non_finite(const IterationResult& r) {
  for (const Metric& metric : r.metrics)
    if (!std::isfinite(metric.value)) return std::pair{metric.name, metric.value};
  const discount::Measurement& m = r.measurement;
  for (size_t k = 0; k < m.advantage.size(); ++k)
    if (!std::isfinite(m.advantage[k]))
      return std::pair{fmt::format("A({})", m.gammas.at(k)), m.advantage[k]};
  if (!std::isfinite(m.td_error_sq)) return std::pair{std::string("the TD error"), m.td_error_sq};
  return std::nullopt;
}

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
  auto controller =
      options.controller ? options.controller()
                         : discount::make_controller(config.discount, config.seed);
  const std::unique_ptr<Learner> learner =
      make_learner(config, envs.observation_space(), envs.action_space(),
                   discount::critic_layout(*controller), true, envs.env(0).goal_spec(), ranks);

  TrainerState state;
  const std::string resolved = to_toml(config);
  const std::optional<std::string> checkpoint =
      options.resume ? resume_checkpoint(run_dir, options, ranks, lead) : std::nullopt;
  if (checkpoint) {
    state = read_trainer_state(*checkpoint);
    check_config_unchanged(state.config, resolved, run_dir, options, lead);
    try {
      learner->load(*checkpoint, !options.without_replay);
      learner->rng().set_state(state.sampler);
      controller->load_state(state.schedule);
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

  // Rank 0's observers: the metric files and the progress line.
  std::optional<RunLogs> logs;
  std::optional<Progress> progress;
  std::vector<Observer*> observers;
  if (lead) {
    logs.emplace(run_dir.string(), envs.metric_names(), learner->metric_names(), *controller,
                 checkpoint ? &state : nullptr);
    progress.emplace(options.progress, envs.metric_names());
    observers = {&*logs, &*progress};
  }

  const int64_t batch = learner->vector_steps_per_iteration() * run_envs;
  const int64_t updates = (config.total_steps + batch - 1) / batch;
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
    state.schedule = controller->state();
    logs->record_in(state);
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
  // A study of the controller alone needs no training after the freeze (everything up to it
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
    const double gamma = controller->gamma();
    const double done_fraction = static_cast<double>(state.update) / static_cast<double>(updates);
    ended.clear();
    IterationResult result =
        learner->iterate(envs, *controller, done_fraction, [&](const EpisodeRecord& e, int64_t step) {
          ended.push_back({step, e});
          ended.back().record.env_index += env_offset;
        });
    // Every rank's episodes, in the order of one process stepping all the environments.
    double non_finite_return = 0, return_sum = 0;
    bool any_non_finite_return = false;
    int64_t ended_here = 0;
    for (const auto& [step, e] : gather_episodes(ended, ranks)) {
      const EpisodeEvent event{state.episodes, steps_before + (step + 1) * run_envs, e, gamma};
      for (Observer* o : observers) o->on_episode(event);
      if (!std::isfinite(e.episode_return))
        non_finite_return = e.episode_return, any_non_finite_return = true;
      return_sum += e.episode_return;
      ++ended_here;
      ++state.episodes;
    }
    if (!ranks.solo()) {  // rank 0 counted and checked them: every rank learns its findings
      std::array<double, 5> found{lead ? static_cast<double>(state.episodes) : 0.0,
                                  any_non_finite_return ? 1.0 : 0.0,
                                  lead ? non_finite_return : 0.0,
                                  lead ? static_cast<double>(ended_here) : 0.0,
                                  lead ? return_sum : 0.0};
      ranks.sum(std::span<double>(found));
      state.episodes = static_cast<int64_t>(found[0]);
      any_non_finite_return = found[1] > 0;
      non_finite_return = found[2];
      ended_here = static_cast<int64_t>(found[3]);
      return_sum = found[4];
    }
    if (any_non_finite_return) diverged("an episode return", non_finite_return);
    if (const auto bad = non_finite(result)) diverged(bad->first, bad->second);
    state.env_steps += batch;
    result.measurement.env_steps = state.env_steps;
    result.measurement.episodes = ended_here;
    result.measurement.episode_return_sum = return_sum;
    if (result.learned) controller->observe(result.measurement);
    ++state.update;
    if (controller->frozen() && state.frozen_at_update < 0) state.frozen_at_update = state.update;
    if (check_every > 0 && state.update % check_every == 0)
      check_ranks_agree(learner->checksum(), ranks, state.update);
    if (lead) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double steps_per_s =
          static_cast<double>(state.env_steps - (first_update * batch)) / std::max(wall, 1e-9);
      const UpdateEvent event{state.update, updates,        state.env_steps, updates * batch,
                              state.episodes, result,       *controller,     wall,
                              steps_per_s};
      for (Observer* o : observers) o->on_update(event);
    }
    if (state.update % config.checkpoint_every == 0 && !done()) save();
  }
  save();  // at the end, on Ctrl-C, or after stop_after_updates

  TrainSummary summary;
  summary.updates = state.update;
  summary.env_steps = state.env_steps;
  summary.episodes = state.episodes;
  summary.finished = done();
  summary.schedule = controller->kind();
  summary.gamma = controller->gamma();
  summary.frozen = controller->frozen();
  summary.frozen_at_update = state.frozen_at_update;
  if (summary.finished && lead)
    write_summary(run_dir.string(), summary, *controller, state.update < updates, ranks.size());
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
