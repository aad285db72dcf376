#pragma once
// The files a sweep writes besides its runs' own: sweep.toml (what `gammarl report` needs to
// read the sweep; the seeds of every call that ran in the folder) and a frozen-control run's
// frozen_from.toml (where its gamma came from).
#include <cstdint>
#include <filesystem>

#include "gammarl/experiments/sweep.hpp"

namespace gammarl::experiments {

// What a frozen-control run takes from its seed's adaptive run.
struct FrozenSource {
  double gamma = 0;
  bool frozen = false;
  int64_t frozen_at_update = -1;
  std::filesystem::path summary;  // the adaptive run's summary.toml
};

// Throws std::runtime_error naming the file when it cannot be read or has no usable gamma.
FrozenSource read_frozen_source(const std::filesystem::path& adaptive_dir);
// frozen_from.toml in the run's folder: where its gamma came from (config.toml has the gamma).
void write_frozen_from(const std::filesystem::path& run_dir, const FrozenSource& source);
// out_dir/sweep.toml, atomically, with the seeds of an earlier record in the folder kept.
void write_sweep_record(const SweepSpec& spec, const SweepOptions& options);

}  // namespace gammarl::experiments
