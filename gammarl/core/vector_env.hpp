#pragma once
// N environments stepped together on a thread pool (EnvPool-style, synchronous).
//
// Environment i is seeded with seed + i on the first reset. A finished episode is reset at
// once (auto-reset): observations() then holds the new episode's first observation, and
// final_observations() the last observation of the one that ended, so a truncated episode
// can be bootstrapped. All buffers are preallocated, contiguous (N x obs_size) and owned
// here, so a learner can wrap them without copying. Results do not depend on the number of
// threads: each environment has its own RNG and finished episodes are listed in env order.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "gammarl/core/env.hpp"
#include "gammarl/core/thread_pool.hpp"

namespace gammarl {

struct EpisodeRecord {
  int64_t env_index = 0;
  double episode_return = 0.0;
  int64_t length = 0;
  bool terminated = false;
  bool truncated = false;
  std::vector<double> metrics;  // in the order of VectorEnv::metric_names()
};

class VectorEnv {
 public:
  using Factory = std::function<std::unique_ptr<Env>(int64_t index)>;

  // Builds num_envs environments with make(i), each on the thread that will step it, so its
  // memory comes from that thread's allocator arena (measurably faster with 2 threads:
  // docs/benchmarks.md). All must have the same spaces; threads >= 1, counting the caller.
  VectorEnv(const Factory& make, int64_t num_envs, int threads);
  // Takes environments built elsewhere.
  VectorEnv(std::vector<std::unique_ptr<Env>> envs, int threads);

  int64_t num_envs() const { return static_cast<int64_t>(envs_.size()); }
  int threads() const { return pool_.threads(); }
  const Space& observation_space() const { return envs_.front()->observation_space(); }
  const Space& action_space() const { return envs_.front()->action_space(); }
  const std::vector<std::string>& metric_names() const { return metric_names_; }
  Env& env(int64_t index) { return *envs_[static_cast<size_t>(index)]; }

  // Seeds environment i with seed + i and resets all of them.
  void reset(uint64_t seed);
  // One action per environment: N indices (discrete spaces) or N x action_size floats (box).
  void step(std::span<const int64_t> actions);
  void step(std::span<const float> actions);

  // Every environment's state and the current observations, for checkpoints.
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

  std::span<const float> observations() const { return observations_; }  // (N x obs_size)
  std::span<const float> final_observations() const {
    return final_observations_;
  }                                                            // (N x obs_size), rows where done
  std::span<const float> rewards() const { return rewards_; }  // (N)
  std::span<const uint8_t> terminated() const { return terminated_; }  // (N)
  std::span<const uint8_t> truncated() const { return truncated_; }    // (N)
  std::span<const uint8_t> failures() const { return failures_; }      // (N) StepResult::failure
  // Episodes that ended in the last step, in env order.
  std::span<const EpisodeRecord> finished_episodes() const {
    return std::span(finished_).first(static_cast<size_t>(num_finished_));
  }

 private:
  void allocate_buffers();
  void step_range(int64_t begin, int64_t end, const int64_t* discrete, const float* continuous);
  void gather_results();

  std::vector<std::unique_ptr<Env>> envs_;
  ThreadPool pool_;
  std::vector<std::string> metric_names_;
  int64_t obs_size_ = 0;
  int64_t action_size_ = 0;
  std::vector<float> observations_, final_observations_, rewards_;
  std::vector<uint8_t> terminated_, truncated_, failures_;
  // Per-env results written by the worker threads, one cache line each so that threads
  // stepping neighbouring envs do not contend for a line (rewards_, terminated_ and
  // truncated_ are filled from these afterwards, on the calling thread).
  struct alignas(64) Slot {
    StepResult result;
    EpisodeRecord episode;  // the episode that ended this step, if result says so
  };
  std::vector<Slot> slots_;
  std::vector<EpisodeRecord> finished_;  // compacted, capacity N
  int64_t num_finished_ = 0;
};

}  // namespace gammarl
