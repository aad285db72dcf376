#pragma once
// summary.toml: the marker of a finished run (sweeps skip such runs), written atomically.
#include <cstdint>
#include <string>

#include "gammarl/discount/controller.hpp"

namespace gammarl::train {

struct TrainSummary {
  int64_t updates = 0, env_steps = 0, episodes = 0;
  bool finished = false;  // reached total_steps (else stopped early)
  std::string schedule;   // the controller's kind: fixed | progressive | adaptive | ...
  double gamma = 0.0;     // the discount at the end
  bool frozen = false;    // the controller had stopped adapting
  int64_t frozen_at_update = -1;
};

// stopped_at_freeze: the run ended at the freeze (run.stop_at_freeze) before total_steps;
// ranks: the processes of a data-parallel run (recorded when more than one).
void write_summary(const std::string& run_dir, const TrainSummary& summary,
                   const discount::Controller& controller, bool stopped_at_freeze, int ranks);

}  // namespace gammarl::train
