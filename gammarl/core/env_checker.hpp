#pragma once
// Checks that an environment keeps the Env contract (EnvPool's / Gymnasium's env checker):
// observations inside the observation space, finite rewards, terminated and truncated
// never both set, truncation exactly at the cap, step() after the end refused, and the
// same seed and actions giving the same trajectory, and save_state/load_state resuming an
// episode exactly. Returns what is wrong (empty: all good).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gammarl/core/env.hpp"

namespace gammarl {

struct EnvCheckOptions {
  int64_t steps = 2000;  // random-action steps to run (over as many episodes as it takes)
  uint64_t seed = 12345;
};

std::vector<std::string> check_env(const std::function<std::unique_ptr<Env>()>& make,
                                   const EnvCheckOptions& options = {});

// A uniformly random action of `space`, for checks, benchmarks and the random agent.
// `values` must hold space.size() floats (box spaces).
Action random_action(const Space& space, Rng& rng, std::span<float> values);

}  // namespace gammarl
