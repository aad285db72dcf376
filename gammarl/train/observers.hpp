#pragma once
// The parts that watch a training (in the spirit of Stable-Baselines3's callbacks and
// logger): the loop in trainer.cpp tells each what happened, and each does one job — the
// CSV logs (run_logs.hpp), the live progress line (progress.hpp). Adding a metric or an
// output is a new observer or a new name, not an edit of the loop.
#include <cstdint>

#include "gammarl/core/vector_env.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/train/learner.hpp"

namespace gammarl::train {

struct EpisodeEvent {
  int64_t episode = 0;    // 0-based, over the run
  int64_t env_steps = 0;  // environment steps (all envs, all ranks) when it ended
  const EpisodeRecord& record;
  double gamma = 0;  // the discount the learner learned with in that iteration
};

struct UpdateEvent {
  int64_t update = 0, updates = 0;          // this one (1-based) and the run's number
  int64_t env_steps = 0, total_steps = 0;   // so far, and by the end of the run
  int64_t episodes = 0;                     // finished so far
  const IterationResult& result;            // metrics, and the measurement (env_steps set)
  const discount::Controller& controller;   // after it observed the measurement
  double wall_s = 0, steps_per_s = 0;       // since this call of train() began
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_episode(const EpisodeEvent&) {}
  virtual void on_update(const UpdateEvent&) {}
};

}  // namespace gammarl::train
