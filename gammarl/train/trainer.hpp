#pragma once
// The training loop: collect a rollout, update, let the controller observe, log, checkpoint.
// Metrics are written as they come (episodes.csv, updates.csv, timing.csv in the run
// directory), a live progress line goes to stderr, and Ctrl-C (SIGINT) or SIGTERM stops
// after the current update with a final checkpoint. A run resumes from its latest
// checkpoint and then produces exactly the metrics an uninterrupted run would.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "gammarl/discount/controller.hpp"
#include "gammarl/train/run_config.hpp"
#include "gammarl/train/summary.hpp"

namespace gammarl::train {

struct TrainOptions {
  // Created if missing. A new run needs a new or empty folder (never / or the home folder);
  // a resumed one, a run folder.
  std::string run_dir;
  bool resume = false;  // continue the run in run_dir from its latest checkpoint
  // Resume even though run_dir/config.toml differs from the config the run started with
  // (what changed is printed); otherwise such a resume is refused.
  bool allow_config_change = false;
  // Resume a SAC run whose checkpoint lost its replay buffer (then not exact); otherwise
  // a missing replay.bin is a damaged checkpoint.
  bool without_replay = false;
  // Resume: extend the run to this many environment steps (more than its run.total_steps; a
  // finished run continues from its last checkpoint exactly as if it had been configured
  // this long, unless its learning rate anneals). -1: keep the run's length.
  int64_t extend_to_steps = -1;
  // Extend a PPO run with ppo.anneal_lr: the linear decay is recomputed over the new length
  // (the rate jumps from near 0 back to learning_rate x (1 - old/new updates)). Without it
  // such an extension is refused.
  bool extend_anneal = false;
  int64_t stop_after_updates =
      -1;                // stop (with a checkpoint) after this many updates in this call (tests)
  bool progress = true;  // the live progress line
  // A gamma controller of the caller's own instead of config.discount's (library users,
  // tests: e.g. one that replays another run's sequence of discounts). Its state is still
  // checkpointed.
  std::function<std::unique_ptr<discount::Controller>()> controller;
};

TrainSummary train(const RunConfig& config, const TrainOptions& options);

// Reads run_dir/config.toml and continues the run.
TrainSummary resume(const std::string& run_dir, const TrainOptions& options = {});

}  // namespace gammarl::train
