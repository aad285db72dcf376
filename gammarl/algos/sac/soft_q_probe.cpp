#include "gammarl/algos/sac/soft_q_probe.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/algos/sac/critic_input.hpp"
#include "gammarl/algos/sac/targets.hpp"

namespace gammarl::sac {

SoftQProbes::SoftQProbes(int64_t obs_size, int64_t action_size, const SacConfig& config,
                         int64_t count, uint64_t seed)
    : obs_size_(obs_size), action_size_(action_size), tau_(config.tau) {
  Rng init(seed ^ 0x9b0be5c1ULL);  // the probes' weights come from a stream of their own
  const auto activation = config.relu ? nn::Activation::relu : nn::Activation::tanh;
  for (int64_t k = 0; k < 2 * count; ++k) {
    critics_.emplace_back(obs_size_ + action_size_, config.hidden, 1, activation, init);
    adams_.emplace_back(static_cast<int64_t>(critics_.back().parameters().size()));
  }
  targets_ = critics_;
}

void SoftQProbes::join(const float* observations, const float* actions, int64_t batch) {
  critic_input(observations, obs_size_, actions, action_size_, batch, joined_);
}

ProbeStepStats SoftQProbes::step(const Batch& batch, const PolicySamples& pi,
                                 const std::vector<double>& gammas, double learning_rate) {
  const int64_t B = batch.size, P = count();
  if (static_cast<int64_t>(gammas.size()) != P)
    throw std::invalid_argument(
        fmt::format("SoftQProbes: {} discounts for {} probes", gammas.size(), P));
  const auto b_count = static_cast<size_t>(B);
  const double inv_b = 1.0 / static_cast<double>(B), alpha = pi.alpha;
  ProbeStepStats stats;
  stats.measurement.gammas = gammas;
  std::vector<float>& advantages = advantages_;
  advantages.resize(b_count * static_cast<size_t>(P));
  min_q_.resize(b_count);
  y_.resize(b_count);
  q_taken_.resize(b_count);
  d_q_.resize(b_count);
  q_pi_.resize(b_count);
  for (int64_t p = 0; p < P; ++p) {
    nn::Mlp* twin[2] = {&critics_[static_cast<size_t>(2 * p)],
                        &critics_[static_cast<size_t>(2 * p + 1)]};
    nn::Mlp* target[2] = {&targets_[static_cast<size_t>(2 * p)],
                          &targets_[static_cast<size_t>(2 * p + 1)]};
    // Soft TD targets at this probe's discount, from its own target twins.
    join(batch.next_observations.data(), pi.next_actions.data(), B);
    target[0]->forward(joined_.data(), B);
    target[1]->forward(joined_.data(), B);
    for (size_t b = 0; b < b_count; ++b)
      min_q_[b] = std::min(target[0]->output()[b], target[1]->output()[b]);
    const double gamma = gammas[static_cast<size_t>(p)];
    soft_td_targets(batch.rewards, batch.terminated, min_q_, pi.next_log_probs, alpha,
                    std::span<const double>(&gamma, 1), y_);
    // V(s) = min_j Q_j(s, a_pi) - alpha log pi from the twins before this step's update, the
    // network state Q(s, a) is read from below (issue 34: V after the update biased A).
    join(batch.observations.data(), pi.actions.data(), B);
    twin[0]->forward(joined_.data(), B);
    std::copy_n(twin[0]->output(), b_count, q_pi_.data());
    twin[1]->forward(joined_.data(), B);
    for (size_t b = 0; b < b_count; ++b)
      q_pi_[b] = static_cast<float>(std::min(q_pi_[b], twin[1]->output()[b]) -
                                    alpha * pi.log_probs[b]);
    // Twins: 0.5 mean squared TD error, one Adam step each.
    join(batch.observations.data(), batch.actions.data(), B);
    for (int j = 0; j < 2; ++j) {
      twin[j]->forward(joined_.data(), B);
      const float* q = twin[j]->output();
      for (size_t b = 0; b < b_count; ++b) {
        const double error = static_cast<double>(q[b]) - y_[b];
        stats.critic_loss += 0.5 * error * error * inv_b;
        if (p == 0 && j == 0) stats.measurement.td_error_sq += error * error * inv_b;
        d_q_[b] = static_cast<float>(error * inv_b);
        q_taken_[b] = j == 0 ? q[b] : std::min(q_taken_[b], q[b]);
      }
      twin[j]->backward(joined_.data(), d_q_.data(), B, true);
      adams_[static_cast<size_t>(2 * p + j)].step(twin[j]->parameters(), twin[j]->gradients(),
                                                  learning_rate);
    }
    // A = min_j Q(s, a) - V(s), both from before this step's update, as the agent's heads.
    double sum = 0;
    for (size_t b = 0; b < b_count; ++b) {
      const double a = static_cast<double>(q_taken_[b]) - q_pi_[b];
      advantages[static_cast<size_t>(p) * b_count + b] = static_cast<float>(a);
      sum += a;
    }
    stats.measurement.advantage.push_back(sum * inv_b);
    // Polyak averaging of this probe's targets.
    const auto tau = static_cast<float>(tau_);
    for (int j = 0; j < 2; ++j) {
      auto t = target[j]->parameters();
      auto s = twin[j]->parameters();
      for (size_t k = 0; k < t.size(); ++k) t[k] = (1.0f - tau) * t[k] + tau * s[k];
    }
  }
  if (P >= 2)
    stats.measurement.moments.add(std::span<const float>(advantages).subspan(0, b_count),
                      std::span<const float>(advantages).subspan(b_count, b_count));
  return stats;
}

void SoftQProbes::save_state(StateWriter& out) const {
  out.write(static_cast<int64_t>(critics_.size()));
  auto write_span = [&](std::span<const float> values) {
    out.write_vector(std::vector<float>(values.begin(), values.end()));
  };
  for (const auto& c : critics_) write_span(c.parameters());
  for (const auto& t : targets_) write_span(t.parameters());
  for (const auto& a : adams_) a.save_state(out);
}

void SoftQProbes::load_state(StateReader& in) {
  const auto stored = in.read<int64_t>();
  if (stored != static_cast<int64_t>(critics_.size()))
    throw std::runtime_error(fmt::format("probe checkpoint holds {} critics, configured for {}",
                                         stored, critics_.size()));
  auto read_into = [&](std::span<float> values) {
    const auto v = in.read_vector<float>();
    if (v.size() != values.size())
      throw std::runtime_error("probe checkpoint: a critic has another size");
    std::copy(v.begin(), v.end(), values.begin());
  };
  for (auto& c : critics_) read_into(c.parameters());
  for (auto& t : targets_) read_into(t.parameters());
  for (auto& a : adams_) a.load_state(in);
}

}  // namespace gammarl::sac
