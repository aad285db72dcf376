#include "gammarl/algos/sac/replay_buffer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace gammarl::sac {
namespace {
// Copies row `from` of `source` to row `to` of `target`, both with rows of `width` values.
template <typename Source, typename Target>
void copy_row(const Source& source, int64_t from, Target& target, int64_t to, int64_t width) {
  std::copy_n(source.begin() + from * width, width, target.begin() + to * width);
}
}  // namespace

bool ReplayBuffer::sized_for(int64_t n, size_t observations, size_t next_observations,
                             size_t actions, size_t rewards, size_t terminated) const {
  return static_cast<int64_t>(observations) == n * obs_size_ &&
         static_cast<int64_t>(next_observations) == n * obs_size_ &&
         static_cast<int64_t>(actions) == n * action_size_ && static_cast<int64_t>(rewards) == n &&
         static_cast<int64_t>(terminated) == n;
}

ReplayBuffer::ReplayBuffer(int64_t capacity, int64_t obs_size, int64_t action_size)
    : capacity_(capacity), obs_size_(obs_size), action_size_(action_size) {
  if (capacity < 1 || obs_size < 1 || action_size < 1)
    throw std::invalid_argument(
        "ReplayBuffer needs positive capacity, observation and action sizes");
  const auto c = static_cast<size_t>(capacity);
  observations_.resize(c * static_cast<size_t>(obs_size));
  next_observations_.resize(c * static_cast<size_t>(obs_size));
  actions_.resize(c * static_cast<size_t>(action_size));
  rewards_.resize(c);
  terminated_.resize(c);
}

void ReplayBuffer::add(std::span<const float> observations, std::span<const float> actions,
                       std::span<const float> rewards, std::span<const float> next_observations,
                       std::span<const uint8_t> terminated) {
  const auto n = static_cast<int64_t>(rewards.size());
  if (!sized_for(n, observations.size(), next_observations.size(), actions.size(), rewards.size(),
                 terminated.size()))
    throw std::invalid_argument(
        fmt::format("ReplayBuffer::add: inconsistent sizes for {} transitions", n));
  for (int64_t i = 0; i < n; ++i) {
    const int64_t row = next_;
    copy_row(observations, i, observations_, row, obs_size_);
    copy_row(next_observations, i, next_observations_, row, obs_size_);
    copy_row(actions, i, actions_, row, action_size_);
    rewards_[row] = rewards[i];
    terminated_[row] = terminated[i] ? 1.0f : 0.0f;
    next_ = (next_ + 1) % capacity_;  // wrap around: the oldest transition is overwritten
    size_ = std::min(size_ + 1, capacity_);
  }
}

void ReplayBuffer::sample(int64_t batch, Rng& rng, std::span<float> observations,
                          std::span<float> actions, std::span<float> rewards,
                          std::span<float> next_observations, std::span<float> terminated,
                          std::span<int64_t> rows) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  if (!sized_for(batch, observations.size(), next_observations.size(), actions.size(),
                 rewards.size(), terminated.size()))
    throw std::invalid_argument(
        fmt::format("ReplayBuffer::sample: outputs not sized for {} transitions", batch));
  for (int64_t i = 0; i < batch; ++i) {
    const auto row = static_cast<int64_t>(rng.uniform_int(static_cast<uint32_t>(size_)));
    if (!rows.empty()) rows[static_cast<size_t>(i)] = row;
    copy_row(observations_, row, observations, i, obs_size_);
    copy_row(next_observations_, row, next_observations, i, obs_size_);
    copy_row(actions_, row, actions, i, action_size_);
    rewards[i] = rewards_[row];
    terminated[i] = terminated_[row];
  }
}

// Only the filled rows are written: rows [0, size) are the filled ones (the ring fills
// from row 0 and only wraps once full), so a checkpoint early in a run stays small.
void ReplayBuffer::save_state(StateWriter& out) const {
  out.write(capacity_);
  out.write(obs_size_);
  out.write(action_size_);
  out.write(size_);
  out.write(next_);
  auto rows = [&](const Floats& values, int64_t width) {
    out.write_vector(std::vector<float>(values.begin(), values.begin() + size_ * width));
  };
  rows(observations_, obs_size_);
  rows(next_observations_, obs_size_);
  rows(actions_, action_size_);
  rows(rewards_, 1);
  rows(terminated_, 1);
}

void ReplayBuffer::load_state(StateReader& in) {
  if (in.read<int64_t>() != capacity_ || in.read<int64_t>() != obs_size_ ||
      in.read<int64_t>() != action_size_)
    throw std::runtime_error("replay buffer checkpoint has another capacity or shape");
  const auto size = in.read<int64_t>();
  const auto next = in.read<int64_t>();
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_)
    throw std::runtime_error("replay buffer checkpoint is corrupt");
  auto rows = [&](Floats& values, int64_t width) {
    const auto stored = in.read_vector<float>();
    if (static_cast<int64_t>(stored.size()) != size * width)
      throw std::runtime_error("replay buffer checkpoint is truncated");
    std::copy(stored.begin(), stored.end(), values.begin());
  };
  rows(observations_, obs_size_);
  rows(next_observations_, obs_size_);
  rows(actions_, action_size_);
  rows(rewards_, 1);
  rows(terminated_, 1);
  size_ = size;
  next_ = next;
}

}  // namespace gammarl::sac
