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

// A thread count `field` = `threads` outside 1 .. max_threads() is a FieldError naming it.
void check_threads(const std::string& field, int64_t threads);

// `num_envs` environments of `per_env_bytes` each (measured on one `env_name`) against the
// memory available: a FieldError naming `field` where they alone do not fit, or where
// num_envs < 1. check_resources applies it to the run's environments; the Python VectorEnv
// to its own. `available_bytes` < 0: read from the machine.
void check_env_memory(const std::string& field, int64_t num_envs, int64_t per_env_bytes,
                      const std::string& env_name, int64_t available_bytes = -1);

// run.env_threads and run.torch_threads against max_threads(): a FieldError naming the field.
void check_thread_counts(const RunConfig& config);

// check_thread_counts(), then the memory. `per_env_bytes`: what one environment of the run measured when it was built.
// `available_bytes` < 0: read from the machine.
void check_resources(const RunConfig& config, int64_t observation_size, int64_t action_size,
                     int64_t per_env_bytes, int64_t available_bytes = -1);

// Resident memory of this process now (bytes), for measuring what an environment takes.
int64_t resident_bytes();

// What an environment built since resident_bytes() was `resident_before` takes: the growth
// of resident memory, at least 64 KiB (it may fit in memory the allocator already held).
int64_t env_bytes_since(int64_t resident_before);

}  // namespace gammarl::train
