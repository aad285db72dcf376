#pragma once
// A PPO rollout valued by critics at discounts: the one place where V(s_{t+1}) is assembled,
// GAE runs per discount, and the measurement a gamma controller observes (batch-mean
// advantages, the TD error, per-sample moments, pooled over a data-parallel run's ranks) is
// taken. The agent's value heads and the probe critics (value_probe.hpp) both go through it,
// so both measure A(gamma) the same way.
#include <cstdint>
#include <span>
#include <vector>

#include "gammarl/algos/ppo/data_parallel.hpp"
#include "gammarl/discount/measurement.hpp"

namespace gammarl::ppo {

// The rollout as the agent collected it, time-major (t * N + i).
struct RolloutView {
  int64_t steps = 0, envs = 0;
  std::span<const float> observations;       // (T N x obs)
  std::span<const float> rewards;            // (T N)
  std::span<const uint8_t> terminated, ended;
  std::span<const int64_t> truncated_rows;   // rollout indices k that ended by truncation
  std::span<const float> truncated_finals;   // their final observations, in that order
  std::span<const float> last_observations;  // (N x obs): where the next rollout starts
};

// One critic's values of a rollout.
struct CriticValues {
  std::span<const float> values;  // (T N): V(s_t)
  std::span<const float> last;    // (N): V of the observations the next rollout starts from
  std::span<const float> finals;  // V of the truncated steps' final observations, in order
};

// V(s_{t+1}) of every step (T N): 0 after a termination, V(final observation) after a
// truncation (a cut-off episode is bootstrapped), else the next step's value, and for the
// last step the value of where the next rollout starts.
void assemble_next_values(const RolloutView& rollout, const CriticValues& critic,
                          std::span<float> next_values);

// GAE of critic c at gammas[c] (values and next values: one T N plane per critic), writing
// one plane of advantages and returns each. The measurement: every critic's batch-mean
// advantage over the whole rollout (all ranks), critic 0's mean squared TD error, and with two
// critics or more the per-sample moments of critics 0 and 1. env_steps is left to the caller.
discount::Measurement measure_advantages(const RolloutView& rollout,
                                         std::span<const float> values,
                                         std::span<const float> next_values,
                                         const std::vector<double>& gammas, double gae_lambda,
                                         std::span<float> advantages, std::span<float> returns,
                                         dist::Collective& ranks);

}  // namespace gammarl::ppo
