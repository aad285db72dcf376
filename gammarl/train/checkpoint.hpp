#pragma once
// Checkpoints: run_dir/checkpoints/update-NNNNNN/ holds the learner's files (model.pt,
// optimizer.pt) and state.bin (counters, schedule, RNG streams, environment states, CSV
// sizes). A checkpoint is written into a temporary folder, then renamed into place, and
// only then named in run_dir/checkpoints/latest (itself written then renamed): an
// interrupted save never leaves a half-written checkpoint behind the `latest` pointer.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gammarl/core/rng.hpp"

namespace gammarl::train {

struct TrainerState {
  int64_t update = 0;     // updates done
  int64_t env_steps = 0;  // environment steps done
  int64_t episodes = 0;   // episodes finished
  int64_t frozen_at_update = -1;
  Rng::State sampler{};                    // the learner's RNG (actions, minibatches)
  std::map<std::string, double> schedule;  // discount schedule state
  std::vector<uint8_t> environments;       // VectorEnv::save_state
  int64_t episodes_csv_size = 0, updates_csv_size = 0;
};

// Writes a checkpoint for `state.update`; save_learner(dir) writes the learner's files.
// Keeps the newest `keep` checkpoints. Returns the checkpoint folder.
std::string write_checkpoint(const std::string& run_dir, const TrainerState& state,
                             const std::function<void(const std::string&)>& save_learner,
                             int64_t keep);

// The folder named by run_dir/checkpoints/latest, if any.
std::optional<std::string> latest_checkpoint(const std::string& run_dir);

TrainerState read_trainer_state(const std::string& checkpoint_dir);

}  // namespace gammarl::train
