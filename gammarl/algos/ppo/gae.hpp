#pragma once
// Generalised advantage estimation (Schulman et al. 2016) over a rollout of T steps of N
// environments, time-major (index t * N + i), with the discount passed in at every call
// (it may change between updates).
//
//   delta_t = r_t + gamma * (1 - terminated_t) * V(s_{t+1}) - V(s_t)
//   A_t     = delta_t + gamma * lambda * (1 - ended_t) * A_{t+1},   A_T = 0
//   R_t     = A_t + V(s_t)                                 (the value target)
//
// next_values[t] is V of the true next state: for a step that ended the episode by
// truncation it is V(final observation), so a cut-off episode is bootstrapped, not
// treated as terminal; for the last step of the rollout it is V(the current observation).
// `ended` is terminated or truncated: the advantage does not flow across episodes.
#include <cstdint>
#include <span>

namespace gammarl::ppo {

struct GaeInput {
  int64_t steps = 0;                    // T
  int64_t envs = 0;                     // N
  std::span<const float> rewards;       // (T x N)
  std::span<const float> values;        // (T x N) V(s_t)
  std::span<const float> next_values;   // (T x N) V(s_{t+1}), see above
  std::span<const uint8_t> terminated;  // (T x N)
  std::span<const uint8_t> ended;       // (T x N) terminated or truncated
};

// Writes advantages and returns (T x N each). Also returns the batch mean squared TD
// error, sum(delta_t^2) / (T N), which the adaptive discount uses.
double compute_gae(const GaeInput& in, double gamma, double lambda, std::span<float> advantages,
                   std::span<float> returns);

}  // namespace gammarl::ppo
