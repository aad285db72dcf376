#pragma once
// What the trainer exchanges between the ranks of a data-parallel run (docs/cluster.md):
// rank 0 writes the logs and checkpoints, so it gathers every rank's finished episodes and
// environment states; every rank checks that they all hold the same learner.
#include <cstdint>
#include <string>
#include <vector>

#include "gammarl/core/vector_env.hpp"
#include "gammarl/dist/collective.hpp"

namespace gammarl::train {

// An episode that ended in rollout step `step` of an iteration.
struct EpisodeAt {
  int64_t step = 0;
  EpisodeRecord record;  // env_index: the run's index (rank offset added)
};

// Rank 0: every rank's episodes of one iteration, in the order one process with all the
// environments would have them (by step, then environment). Other ranks: empty.
std::vector<EpisodeAt> gather_episodes(const std::vector<EpisodeAt>& mine,
                                       dist::Collective& ranks);

// A checkpoint's environment state: in one process, the VectorEnv's own; over R ranks, a
// marker (-R) then every rank's VectorEnv state in rank order. gather_env_states gives it on
// rank 0 (empty elsewhere); env_state_for_rank takes this rank's part, refusing a checkpoint
// written by another number of ranks.
std::vector<uint8_t> gather_env_states(const std::vector<uint8_t>& mine, dist::Collective& ranks);
std::vector<uint8_t> env_state_for_rank(const std::vector<uint8_t>& checkpoint,
                                        dist::Collective& ranks, const std::string& source);

// Throws when the ranks' checksums differ (their parameters, optimiser states or random
// streams have parted), naming the update.
void check_ranks_agree(uint64_t checksum, dist::Collective& ranks, int64_t update);

// How often (in updates) the ranks compare their learners besides at every checkpoint:
// GAMMARL_CHECK_RANKS_EVERY if set, else every update in debug builds and never in release.
int64_t check_ranks_every();

}  // namespace gammarl::train
