#pragma once
// Checkpoints: run_dir/checkpoints/update-NNNNNN/ holds the learner's files (model.pt,
// optimizer.pt) and state.bin (counters, schedule, RNG streams, environment states, CSV
// sizes). A checkpoint is written into a temporary folder, then renamed into place, and
// only then named in run_dir/checkpoints/latest (itself written then renamed): an
// interrupted save never leaves a half-written checkpoint behind the `latest` pointer.
// Every file is fsynced before the rename, and manifest.txt lists each file of the
// checkpoint with its size and an XXH3 checksum: reading a checkpoint verifies it, and a
// damaged newest checkpoint gives way to the newest intact one (with a warning naming both).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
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
  uint64_t episodes_csv_hash = 0, updates_csv_hash = 0;  // checksums of those first bytes
  std::string config;  // the resolved config.toml the run was started with
};

// Writes a checkpoint for `state.update`; save_learner(dir) writes the learner's files.
// Keeps the newest `keep` checkpoints. Returns the checkpoint folder.
std::string write_checkpoint(const std::string& run_dir, const TrainerState& state,
                             const std::function<void(const std::string&)>& save_learner,
                             int64_t keep);

// The newest intact checkpoint: the one run_dir/checkpoints/latest names if its manifest
// verifies, else the newest one that does (a warning on stderr names the damaged one and
// the one used). None at all: nullopt; some, but none intact: an error naming each.
// `may_be_missing`: files whose absence is accepted (replay.bin, with --without-replay).
std::optional<std::string> latest_checkpoint(const std::string& run_dir,
                                             const std::set<std::string>& may_be_missing = {});

// Why `checkpoint_dir` is damaged (a file missing, of another size or checksum, or the
// manifest itself), or "" when it is intact.
std::string verify_checkpoint(const std::string& checkpoint_dir,
                              const std::set<std::string>& may_be_missing = {});

TrainerState read_trainer_state(const std::string& checkpoint_dir);

}  // namespace gammarl::train
