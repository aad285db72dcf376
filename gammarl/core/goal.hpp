#pragma once
// Goal-conditioned environments (Gymnasium's GoalEnv convention, Andrychowicz et al. 2017):
// the observation keeps its layout and holds the achieved goal (what the agent brought
// about, e.g. the end-effector position) and the desired goal at fixed offsets, and the
// reward is a function of the two. Hindsight Experience Replay (algos/sac/her) uses this
// description to give a stored transition another goal: it rewrites the desired goal (and
// the goal - achieved difference, where the observation has one) and recomputes the reward
// and termination with compute_reward(), without the environment itself.
#include <cstdint>
#include <span>
#include <vector>

#include "gammarl/core/rng.hpp"

namespace gammarl {

struct GoalReward {
  double reward = 0.0;
  bool success = false;     // the desired goal was reached
  bool terminated = false;  // the MDP ended (a failure, or success in an episodic task)
};

struct GoalSpec {
  int64_t dim = 3;          // size of a goal
  int64_t achieved = -1;    // offset of the achieved goal in the observation
  int64_t desired = -1;     // offset of the desired goal
  int64_t difference = -1;  // offset of desired - achieved, or -1 when the observation has none
  double tolerance = 0.05;  // reached when |achieved - desired| < tolerance (Euclidean)
  std::vector<double> success_rewards{1.0};  // one drawn uniformly on success
  double failure_reward = -1.0;  // a failure (a collision) whatever the goal; it terminates
  double step_reward = 0.0;      // otherwise
  double shaping = 0.0;          // plus this x (distance before - distance after)
  bool success_terminates = true;  // episodic: reaching the goal ends the episode

  // The reward of a transition from `achieved_before` to `achieved` toward `desired`; a
  // failure (info: the step collided) gives failure_reward. The success reward is drawn
  // with `rng` when there are several (as the environment draws it).
  GoalReward compute_reward(std::span<const float> achieved_before, std::span<const float> achieved,
                            std::span<const float> desired, bool failure, Rng& rng) const;
  double distance(std::span<const float> a, std::span<const float> b) const;

  std::span<const float> achieved_of(std::span<const float> observation) const {
    return observation.subspan(static_cast<size_t>(achieved), static_cast<size_t>(dim));
  }
  std::span<const float> desired_of(std::span<const float> observation) const {
    return observation.subspan(static_cast<size_t>(desired), static_cast<size_t>(dim));
  }
  // Writes `goal` as the observation's desired goal (and the difference slot).
  void set_desired(std::span<float> observation, std::span<const float> goal) const;
};

}  // namespace gammarl
