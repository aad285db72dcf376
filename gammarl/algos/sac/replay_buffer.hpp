#pragma once
// SAC's experience replay: a preallocated ring of transitions (s, a, r, s', terminated),
// filled by N parallel environments at a time and sampled uniformly. Nothing is allocated
// after construction, and nothing is written before it is filled: only rows [0, size()) are
// ever read, so the memory is left uninitialised and the system gives it pages as the ring
// fills (zeroing 1M transitions of Pendulum took ~90 ms of page faults on the project's VM,
// most of a short run's start-up, and held 36 MB from the first step). For a truncated
// episode s' is the final observation (the vector env keeps it) and terminated is 0, so the
// TD target bootstraps from it.
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "gammarl/core/rng.hpp"
#include "gammarl/core/serialize.hpp"

namespace gammarl::sac {

// std::allocator, except that resize() leaves new elements default-initialised (for floats:
// unwritten) instead of zeroing them.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

class ReplayBuffer {
 public:
  ReplayBuffer(int64_t capacity, int64_t obs_size, int64_t action_size);

  // Adds one transition per row: observations and next_observations (n x obs_size),
  // actions (n x action_size), rewards and terminated (n).
  void add(std::span<const float> observations, std::span<const float> actions,
           std::span<const float> rewards, std::span<const float> next_observations,
           std::span<const uint8_t> terminated);

  // Writes `batch` uniformly drawn transitions (with replacement) into the out arrays,
  // sized like add()'s inputs for `batch` rows.
  // rows, when not empty (batch), receives the rows drawn (for HER).
  void sample(int64_t batch, Rng& rng, std::span<float> observations, std::span<float> actions,
              std::span<float> rewards, std::span<float> next_observations,
              std::span<float> terminated, std::span<int64_t> rows = {}) const;
  // The next observation stored in `row`.
  std::span<const float> next_observation(int64_t row) const {
    return std::span<const float>(next_observations_)
        .subspan(static_cast<size_t>(row * obs_size_), static_cast<size_t>(obs_size_));
  }

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int64_t obs_size() const { return obs_size_; }
  int64_t action_size() const { return action_size_; }

  // The whole buffer (it can be large: capacity x (2 obs + action + 2) floats).
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  bool sized_for(int64_t n, size_t observations, size_t next_observations, size_t actions,
                 size_t rewards, size_t terminated) const;

  int64_t capacity_, obs_size_, action_size_;
  int64_t size_ = 0, next_ = 0;  // filled rows; where the next row goes
  using Floats = std::vector<float, DefaultInitAllocator<float>>;
  Floats observations_, next_observations_, actions_, rewards_, terminated_;
};

}  // namespace gammarl::sac
