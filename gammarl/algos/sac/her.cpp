#include "gammarl/algos/sac/her.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "gammarl/algos/sac/replay_buffer.hpp"
#include "gammarl/core/error.hpp"

namespace gammarl::sac {

HerStrategy parse_her_strategy(const std::string& name) {
  if (name == "future") return HerStrategy::future;
  if (name == "final") return HerStrategy::final;
  if (name == "episode") return HerStrategy::episode;
  throw UsageError(fmt::format(
      "sac.her_strategy = '{}' is invalid: expected future, final or episode", name));
}

Hindsight::Hindsight(const GoalSpec& goal, int64_t k, HerStrategy strategy, int64_t capacity,
                     int64_t num_envs)
    : goal_(goal),
      relabel_probability_(static_cast<double>(k) / static_cast<double>(k + 1)),
      strategy_(strategy),
      capacity_(capacity),
      envs_(num_envs) {
  if (k < 0) throw UsageError(fmt::format("sac.her_k = {} is invalid: expected >= 0", k));
  if (goal_.achieved < 0 || goal_.desired < 0 || goal_.dim < 1)
    throw std::invalid_argument("Hindsight: the goal layout is incomplete");
  const auto c = static_cast<size_t>(capacity);
  counter_.assign(c, -1);
  segment_start_.assign(c, -1);
  segment_end_.assign(c, -1);
  failure_.assign(c, 0);
  open_start_.assign(static_cast<size_t>(num_envs), -1);
  last_.assign(static_cast<size_t>(num_envs), -1);
}

void Hindsight::record(std::span<const float> observations,
                       std::span<const float> next_observations, std::span<const uint8_t> ended,
                       std::span<const uint8_t> failure) {
  if (static_cast<int64_t>(ended.size()) != envs_ || failure.size() != ended.size())
    throw std::invalid_argument("Hindsight::record: one transition per environment");
  const size_t obs = observations.size() / ended.size();
  // The oldest transition still in the buffer once this step's rows are in.
  const int64_t floor = std::max<int64_t>(0, total_ + envs_ - capacity_);
  for (int64_t i = 0; i < envs_; ++i) {
    const int64_t c = total_ + i;
    const auto row = static_cast<size_t>(row_of(c));
    auto& start = open_start_[static_cast<size_t>(i)];
    if (start < 0) start = c;
    counter_[row] = c;
    segment_start_[row] = start;
    segment_end_[row] = -1;
    failure_[row] = failure[static_cast<size_t>(i)];
    last_[static_cast<size_t>(i)] = c;
    const auto here = observations.subspan(static_cast<size_t>(i) * obs, obs);
    const auto next = next_observations.subspan(static_cast<size_t>(i) * obs, obs);
    const auto g0 = goal_.desired_of(here), g1 = goal_.desired_of(next);
    const bool goal_changed = !std::equal(g0.begin(), g0.end(), g1.begin());
    if (ended[static_cast<size_t>(i)] || goal_changed) {
      // Close the segment: every transition of it still in the buffer learns its end.
      int64_t k = std::max(start, floor);
      k += ((i - k % envs_) % envs_ + envs_) % envs_;  // env i's first one from there
      for (; k <= c; k += envs_) segment_end_[static_cast<size_t>(row_of(k))] = c;
      start = -1;
    }
  }
  total_ += envs_;
}

int64_t Hindsight::pick_source(int64_t row, Rng& rng) const {
  const auto r = static_cast<size_t>(row);
  const int64_t c = counter_[r];
  const int64_t env = c % envs_;
  const int64_t end = segment_end_[r] >= 0 ? segment_end_[r] : last_[static_cast<size_t>(env)];
  switch (strategy_) {
    case HerStrategy::final:
      return end;
    case HerStrategy::episode: {
      int64_t first = std::max(segment_start_[r], oldest());
      first += ((env - first % envs_) % envs_ + envs_) % envs_;  // env's first one in the buffer
      const int64_t count = (end - first) / envs_ + 1;
      return first + envs_ * static_cast<int64_t>(rng.uniform_int(static_cast<uint32_t>(count)));
    }
    case HerStrategy::future:
    default: {
      const int64_t count = (end - c) / envs_ + 1;
      return c + envs_ * static_cast<int64_t>(rng.uniform_int(static_cast<uint32_t>(count)));
    }
  }
}

void Hindsight::relabel(const ReplayBuffer& buffer, const BatchView& b, Rng& rng) const {
  const auto obs = static_cast<size_t>(buffer.obs_size());
  std::vector<float>& goal = goal_scratch_;
  goal.resize(static_cast<size_t>(goal_.dim));
  for (size_t k = 0; k < b.rows.size(); ++k) {
    if (!(rng.uniform() < relabel_probability_)) continue;
    const int64_t source = pick_source(b.rows[k], rng);
    const auto achieved = goal_.achieved_of(buffer.next_observation(row_of(source)));
    std::copy(achieved.begin(), achieved.end(), goal.begin());
    const auto here = b.observations.subspan(k * obs, obs);
    const auto next = b.next_observations.subspan(k * obs, obs);
    goal_.set_desired(here, goal);
    goal_.set_desired(next, goal);
    const GoalReward r = goal_.compute_reward(goal_.achieved_of(here), goal_.achieved_of(next), goal,
                                              failure_[static_cast<size_t>(b.rows[k])] != 0, rng);
    if (r.success && !goal_.success_terminates) {
      // Continuing task: reaching a goal draws a new one at once, so s' carries the next
      // goal, not the reached one (bootstrapping on the reached goal would pay it again and
      // again). The next goal is one the environment drew: the goal of a random stored row.
      const auto row = static_cast<int64_t>(rng.uniform_int(static_cast<uint32_t>(buffer.size())));
      const auto drawn = goal_.desired_of(buffer.next_observation(row));
      std::copy(drawn.begin(), drawn.end(), goal.begin());
      goal_.set_desired(next, goal);
    }
    b.rewards[k] = static_cast<float>(r.reward);
    b.terminated[k] = r.terminated ? 1.0f : 0.0f;
  }
}

// Only the filled rows, like the buffer itself.
void Hindsight::save_state(StateWriter& out) const {
  out.write(capacity_);
  out.write(envs_);
  out.write(total_);
  const auto filled = static_cast<size_t>(std::min(total_, capacity_));
  auto rows = [&](const auto& values) {
    using T = typename std::decay_t<decltype(values)>::value_type;
    out.write_vector(std::vector<T>(values.begin(), values.begin() + filled));
  };
  rows(counter_);
  rows(segment_start_);
  rows(segment_end_);
  rows(failure_);
  out.write_vector(open_start_);
  out.write_vector(last_);
}

void Hindsight::load_state(StateReader& in) {
  if (in.read<int64_t>() != capacity_ || in.read<int64_t>() != envs_)
    throw std::runtime_error("HER checkpoint has another capacity or number of environments");
  total_ = in.read<int64_t>();
  const auto filled = static_cast<size_t>(std::min(total_, capacity_));
  auto rows = [&](auto& values) {
    const auto stored = in.read_vector<typename std::decay_t<decltype(values)>::value_type>();
    if (stored.size() != filled) throw std::runtime_error("HER checkpoint is truncated");
    std::copy(stored.begin(), stored.end(), values.begin());
  };
  rows(counter_);
  rows(segment_start_);
  rows(segment_end_);
  rows(failure_);
  open_start_ = in.read_vector<int64_t>();
  last_ = in.read_vector<int64_t>();
  if (static_cast<int64_t>(open_start_.size()) != envs_ ||
      static_cast<int64_t>(last_.size()) != envs_)
    throw std::runtime_error("HER checkpoint is corrupt");
}

}  // namespace gammarl::sac
