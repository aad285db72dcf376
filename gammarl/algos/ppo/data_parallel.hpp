#pragma once
// How one PPO rollout is spread over the ranks of a data-parallel run (docs/cluster.md).
//
// A run of R ranks with E environments each is, in its maths, one run with R x E
// environments: rank r steps the environments r E .. r E + E - 1 of that run (seeded as
// those), samples their actions from the run's one random stream (skipping the others'
// draws), and every rank draws the same minibatch order over the whole rollout
// (T x R E rows). A minibatch is then a set of rows of the whole rollout; each rank computes
// its own rows' share of the minibatch mean loss (1 / M per row, M the whole minibatch's
// size), and the gradients are summed over the ranks before clipping and Adam. What differs
// from one process with R x E environments is only the order of floating-point sums.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gammarl/discount/measurement.hpp"
#include "gammarl/dist/collective.hpp"

namespace gammarl::ppo {

struct RolloutShard {
  int64_t steps = 0;       // T
  int64_t local_envs = 0;  // E, this rank's environments
  int64_t rank = 0, ranks = 1;

  int64_t global_envs() const { return local_envs * ranks; }
  int64_t global_rows() const { return steps * global_envs(); }
  int64_t env_offset() const { return rank * local_envs; }
  // The rows among `global` (indices t x R E + env of the whole rollout) that this rank holds,
  // as indices t x E + i of its own rollout, in the order they come in `global`.
  void local_rows(std::span<const int64_t> global, std::vector<int64_t>& out) const;
};

// Normalises a minibatch's advantages (this rank's rows of it) as (a - mean) / (std + 1e-8),
// mean and unbiased std over the whole minibatch of `count` rows on every rank.
void normalize_advantages(std::span<float> advantages, int64_t count, dist::Collective& ranks);

// The advantage moments of every rank's rows.
discount::AdvantageMoments pooled(const discount::AdvantageMoments& moments,
                                  dist::Collective& ranks);

}  // namespace gammarl::ppo
