#pragma once
// Hindsight Experience Replay (Andrychowicz et al. 2017) over SAC's replay buffer: a
// sampled transition is given, with probability k / (k + 1), a goal the agent achieved
// later in the same segment instead of its own, and its reward and termination are
// recomputed with the environment's GoalSpec::compute_reward. Relabelling happens at
// sampling time, so the buffer stores each transition once.
//
// Segments. A transition's segment is the run of its environment's transitions with the
// same desired goal: an episode in the episodic task; in the continuing task the stretch
// between two goal changes (a goal reached draws a new one at once), because a goal
// achieved after the desired goal changed belongs to another sub-task: relabelling across
// it would pair a state with the consequences of chasing another goal.
//
// Strategies, for transition t of a segment ending at e (or at its environment's latest
// transition while the segment is still open): future, a goal achieved at a uniform t' in
// [t, e] (t' = t: the very next state's); final, the one achieved at e; episode, a uniform t'
// in the whole segment still in the buffer.
//
// Bookkeeping is index work: the buffer writes transition number c (counting from the
// first) to row c mod capacity, and each add() holds one transition per environment in
// env order, so env i's transitions are c = i, i + N, i + 2N, ...
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gammarl/core/goal.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/core/serialize.hpp"

namespace gammarl::sac {

class ReplayBuffer;

enum class HerStrategy { future, final, episode };
HerStrategy parse_her_strategy(const std::string& name);  // UsageError naming sac.her_strategy

// A sampled batch, relabelled in place.
struct BatchView {
  std::span<const int64_t> rows;  // the buffer rows sampled
  std::span<float> observations, next_observations, rewards, terminated;
};

class Hindsight {
 public:
  Hindsight(const GoalSpec& goal, int64_t k, HerStrategy strategy, int64_t capacity,
            int64_t num_envs);

  // Call after ReplayBuffer::add() of one vector step (num_envs transitions, env order):
  // ended = terminated or truncated; failure = StepResult::failure.
  void record(std::span<const float> observations, std::span<const float> next_observations,
              std::span<const uint8_t> ended, std::span<const uint8_t> failure);

  // Relabels a batch sampled from `buffer` (with the same rows).
  void relabel(const ReplayBuffer& buffer, const BatchView& batch, Rng& rng) const;

  // For tests: the transition number whose achieved goal relabels the transition in `row`.
  int64_t pick_source(int64_t row, Rng& rng) const;
  int64_t transitions() const { return total_; }
  int64_t segment_end(int64_t row) const { return segment_end_[static_cast<size_t>(row)]; }
  const GoalSpec& goal() const { return goal_; }

  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  int64_t row_of(int64_t counter) const { return counter % capacity_; }
  int64_t oldest() const { return total_ > capacity_ ? total_ - capacity_ : 0; }

  GoalSpec goal_;
  double relabel_probability_;
  HerStrategy strategy_;
  int64_t capacity_, envs_;
  int64_t total_ = 0;  // transitions recorded
  // Per row: its transition number, its segment's first and last (-1: still open) numbers,
  // and whether it was a failure.
  std::vector<int64_t> counter_, segment_start_, segment_end_;
  std::vector<uint8_t> failure_;
  std::vector<int64_t> open_start_, last_;  // per env: the open segment's start, the latest
  mutable std::vector<float> goal_scratch_;  // relabel()'s goal, kept to avoid an allocation
};

}  // namespace gammarl::sac
