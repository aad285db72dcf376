#pragma once
// Everything one training run needs, read from TOML (configs/), overridable with
// `--set section.key=value`, and written back in full (with a doc comment per field) into
// the run directory as config.toml, so every run records exactly what it ran with.
#include <cstdint>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/algos/sac/config.hpp"
#include "gammarl/core/options.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/discount/population.hpp"
#include "gammarl/nn/network_config.hpp"

namespace gammarl::train {

struct RunConfig {
  std::string algo = "ppo";       // learner: ppo | sac
  std::string env = "tetris";     // registered environment (gammarl envs)
  uint64_t seed = 1;              // seeds the environments (seed + i), the network and the sampler
  int64_t total_steps = 500000;   // environment steps over all parallel envs
  int64_t env_threads = 2;        // threads stepping the environments
  int64_t torch_threads = 1;      // LibTorch intra-op threads
  int64_t checkpoint_every = 25;  // updates between checkpoints (and one at the end)
  int64_t keep_checkpoints = 2;   // how many recent checkpoints to keep
  bool stop_at_freeze = false;    // end the run when the schedule freezes (studies of the rule)
  Options env_options;            // [env] table: options of the environment
  ppo::PpoConfig ppo;             // when algo = ppo (with network)
  sac::SacConfig sac;             // when algo = sac
  nn::NetworkConfig network;
  discount::DiscountConfig discount;
  discount::PopulationConfig pbt;  // [pbt]: gammarl pbt and the sweep strategy pbt; train ignores it
};

// Reads a TOML config; `overrides` are "section.key=value" (value in TOML syntax; a bare
// word is a string). The whole resolved config is validated (validate() below) before it is
// returned. Throws UsageError naming where the bad value came from (the file, or
// "<overrides_label> 'section.key=value'" for an override), the field, the value and what
// is allowed; unknown fields are errors too.
RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides = {},
                          const std::string& overrides_label = "--set");
RunConfig parse_run_config(const std::string& toml_text, const std::string& source,
                           const std::vector<std::string>& overrides = {},
                           const std::string& overrides_label = "--set");

// A run folder's config.toml (for a resume, eval, a trained policy): missing or empty is a
// UsageError naming the file (an empty one would resolve to every default).
RunConfig load_run_folder_config(const std::string& run_dir);

// Every field of a resolved config: the ranges of each section's fields, the thread counts
// against this machine, the discount schedule, and the environment's name and options (by
// building one). Throws FieldError naming the field. Run before anything is created.
void validate(const RunConfig& config);

// The full config as TOML, one comment per field.
std::string to_toml(const RunConfig& config);

// What differs between the resolved config a run recorded and the one it would resume with
// now, field by field ("ppo.epochs: 2 -> 3", "x.y removed"). A field the recorded text lacks
// (one a newer gammarl added: it resolves to its default, which the older run trained with)
// is not a change; a line deleted from config.toml is (the field falls back to its default).
std::vector<std::string> config_changes(const std::string& recorded, const std::string& now);

}  // namespace gammarl::train
