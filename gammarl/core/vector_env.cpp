#include "gammarl/core/vector_env.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace gammarl {

VectorEnv::VectorEnv(const Factory& make, int64_t num_envs, int threads) : pool_(threads) {
  if (num_envs < 1) throw std::invalid_argument("VectorEnv needs at least one environment");
  envs_.resize(static_cast<size_t>(num_envs));
  pool_.parallel_for(num_envs, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) envs_[i] = make(i);
  });
  allocate_buffers();
}

VectorEnv::VectorEnv(std::vector<std::unique_ptr<Env>> envs, int threads)
    : envs_(std::move(envs)), pool_(threads) {
  if (envs_.empty()) throw std::invalid_argument("VectorEnv needs at least one environment");
  allocate_buffers();
}

void VectorEnv::allocate_buffers() {
  const Env& first = *envs_.front();
  for (const auto& env : envs_) {
    if (env->observation_space().to_string() != first.observation_space().to_string() ||
        env->action_space().to_string() != first.action_space().to_string())
      throw std::invalid_argument("VectorEnv: all environments must have the same spaces");
  }
  metric_names_ = first.metric_names();
  obs_size_ = first.observation_space().size();
  action_size_ = first.action_space().is_discrete() ? 1 : first.action_space().size();
  const size_t n = envs_.size();
  observations_.assign(n * static_cast<size_t>(obs_size_), 0.0f);
  final_observations_.assign(n * static_cast<size_t>(obs_size_), 0.0f);
  rewards_.assign(n, 0.0f);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  failures_.assign(n, 0);
  EpisodeRecord blank;
  blank.metrics.assign(metric_names_.size(), 0.0);
  slots_.assign(n, Slot{{}, blank});
  finished_.assign(n, blank);
}

void VectorEnv::reset(uint64_t seed) {
  pool_.parallel_for(num_envs(), [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i)
      envs_[i]->reset(seed + static_cast<uint64_t>(i),
                      std::span(observations_).subspan(i * obs_size_, obs_size_));
  });
  std::fill(rewards_.begin(), rewards_.end(), 0.0f);
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  std::fill(failures_.begin(), failures_.end(), 0);
  num_finished_ = 0;
}

void VectorEnv::step(std::span<const int64_t> actions) {
  if (!action_space().is_discrete())
    throw std::invalid_argument("VectorEnv::step: integer actions for a box action space");
  if (static_cast<int64_t>(actions.size()) != num_envs())
    throw std::invalid_argument(
        fmt::format("VectorEnv::step: {} actions for {} environments", actions.size(), num_envs()));
  pool_.parallel_for(num_envs(), [&](int64_t begin, int64_t end) {
    step_range(begin, end, actions.data(), nullptr);
  });
  gather_results();
}

void VectorEnv::step(std::span<const float> actions) {
  if (action_space().is_discrete())
    throw std::invalid_argument("VectorEnv::step: float actions for a discrete action space");
  if (static_cast<int64_t>(actions.size()) != num_envs() * action_size_)
    throw std::invalid_argument(fmt::format("VectorEnv::step: {} action values, expected {} x {}",
                                            actions.size(), num_envs(), action_size_));
  pool_.parallel_for(num_envs(), [&](int64_t begin, int64_t end) {
    step_range(begin, end, nullptr, actions.data());
  });
  gather_results();
}

void VectorEnv::step_range(int64_t begin, int64_t end, const int64_t* discrete,
                           const float* continuous) {
  for (int64_t i = begin; i < end; ++i) {
    Env& env = *envs_[i];
    const std::span<float> obs = std::span(observations_).subspan(i * obs_size_, obs_size_);
    const Action action =
        discrete ? Action::discrete(discrete[i])
                 : Action::continuous(std::span(continuous + i * action_size_, action_size_));
    const StepResult result = env.step(action, obs);
    slots_[i].result = result;
    if (!env.episode_over()) continue;
    EpisodeRecord& episode = slots_[i].episode;
    episode.env_index = i;
    episode.episode_return = env.episode_return();
    episode.length = env.episode_steps();
    episode.terminated = result.terminated;
    episode.truncated = result.truncated;
    env.write_metrics(episode.metrics);
    std::copy(obs.begin(), obs.end(), final_observations_.begin() + i * obs_size_);
    env.reset(std::nullopt, obs);  // continues the env's own RNG stream
  }
}

void VectorEnv::save_state(StateWriter& out) const {
  out.write<int64_t>(num_envs());
  for (const auto& env : envs_) env->save_state(out);
  out.write_vector(observations_);
}

void VectorEnv::load_state(StateReader& in) {
  if (in.read<int64_t>() != num_envs())
    throw std::runtime_error("checkpoint has another number of environments");
  for (auto& env : envs_) env->load_state(in);
  auto observations = in.read_vector<float>();
  if (observations.size() != observations_.size())
    throw std::runtime_error("checkpoint observations have the wrong size");
  observations_ = std::move(observations);
  num_finished_ = 0;
}

void VectorEnv::gather_results() {
  num_finished_ = 0;
  for (int64_t i = 0; i < num_envs(); ++i) {
    const StepResult& result = slots_[i].result;
    rewards_[i] = static_cast<float>(result.reward);
    terminated_[i] = result.terminated;
    truncated_[i] = result.truncated;
    failures_[i] = result.failure;
    if (result.terminated || result.truncated)
      finished_[num_finished_++] = slots_[i].episode;  // reuses capacity
  }
}

}  // namespace gammarl
