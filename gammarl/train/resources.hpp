#pragma once
// Checks a run's size against the machine before anything big is allocated: thread counts
// bounded by the cores, and the memory the config asks for (environments, replay buffer,
// rollout storage, networks) against the memory available (MemAvailable, and the address
// space limit when one is set). A run too big for the machine is a UsageError naming the
// field that asks for most of it, instead of a stall, a MuJoCo "Could not allocate
// memory" or std::bad_alloc an hour in.
#include <cstdint>
#include <string>

#include "gammarl/train/run_config.hpp"

namespace gammarl::train {

// Thread options above this are refused: 4 x the cores (at least 4).
int64_t max_threads();

// `per_env_bytes`: what one environment of the run measured when it was built.
// `available_bytes` < 0: read from the machine.
void check_resources(const RunConfig& config, int64_t observation_size, int64_t action_size,
                     int64_t per_env_bytes, int64_t available_bytes = -1);

// Resident memory of this process now (bytes), for measuring what an environment takes.
int64_t resident_bytes();

}  // namespace gammarl::train
