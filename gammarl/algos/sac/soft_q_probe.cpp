#include "gammarl/algos/sac/soft_q_probe.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "gammarl/algos/sac/critic_input.hpp"
#include "gammarl/algos/sac/sac.hpp"

namespace gammarl::sac {

SoftQProbes::SoftQProbes(int64_t obs_size, int64_t action_size, const SacConfig& config,
                         int64_t count, uint64_t seed)
    : obs_size_(obs_size), action_size_(action_size), tau_(config.tau) {
  Rng init(seed ^ 0x9b0be5c1ULL);  // the probes' weights come from a stream of their own
  const auto activation = config.relu ? nn::Activation::relu : nn::Activation::tanh;
  for (int64_t p = 0; p < count; ++p)
    probes_.emplace_back(obs_size_ + action_size_, config.hidden, 1, activation, init);
}

ProbeStepStats SoftQProbes::step(const Batch& batch, const PolicySamples& pi,
                                 const std::vector<double>& gammas, double learning_rate) {
  const int64_t B = batch.size, P = count();
  if (static_cast<int64_t>(gammas.size()) != P)
    throw std::invalid_argument(
        fmt::format("SoftQProbes: {} discounts for {} probes", gammas.size(), P));
  const auto b_count = static_cast<size_t>(B), p_count = static_cast<size_t>(P);
  // Q(s, a) and Q(s, a_pi) of every probe, row b holding probe p at b P + p.
  q_taken_all_.resize(b_count * p_count);
  q_pi_all_.resize(b_count * p_count);
  TwinQ::FitSums sums;
  for (int64_t p = 0; p < P; ++p) {
    TwinQ& probe = probes_[static_cast<size_t>(p)];
    // Soft TD targets at this probe's discount, from its own target twins.
    join(batch.next_observations.data(), pi.next_actions.data(), B);
    probe.td_targets(joined_.data(), B, batch.rewards, batch.terminated, pi.next_log_probs,
                     pi.alpha, std::span<const double>(&gammas[static_cast<size_t>(p)], 1), y_);
    // Q(s, a_pi) and Q(s, a) from the twins before this step's update (issue 34).
    join(batch.observations.data(), pi.actions.data(), B);
    probe.min_q(joined_.data(), B, q_pi_);
    join(batch.observations.data(), batch.actions.data(), B);
    probe.fit(joined_.data(), B, y_, learning_rate, sums, p == 0, q_taken_);
    for (size_t b = 0; b < b_count; ++b) {
      q_taken_all_[b * p_count + static_cast<size_t>(p)] = q_taken_[b];
      q_pi_all_[b * p_count + static_cast<size_t>(p)] = q_pi_[b];
    }
    probe.polyak(tau_);
  }
  ProbeStepStats stats;
  stats.measurement = soft_advantage_measurement(q_taken_all_, q_pi_all_, pi.log_probs, pi.alpha, gammas);
  stats.measurement.td_error_sq = sums.td_error_sq;
  stats.critic_loss = sums.loss;
  return stats;
}

void SoftQProbes::join(const float* observations, const float* actions, int64_t batch) {
  critic_input(observations, obs_size_, actions, action_size_, batch, joined_);
}

// Layout (unchanged since the probes had it): the critic count, every probe's two twins'
// parameters, then their targets', then their Adam states.
void SoftQProbes::save_state(StateWriter& out) const {
  out.write(static_cast<int64_t>(2 * probes_.size()));
  auto write_span = [&](std::span<const float> values) {
    out.write_vector(std::vector<float>(values.begin(), values.end()));
  };
  for (const TwinQ& p : probes_)
    for (int j = 0; j < 2; ++j) write_span(p.critic(j).parameters());
  for (const TwinQ& p : probes_)
    for (int j = 0; j < 2; ++j) write_span(p.target(j).parameters());
  for (const TwinQ& p : probes_)
    for (int j = 0; j < 2; ++j) p.adam(j).save_state(out);
}

void SoftQProbes::load_state(StateReader& in) {
  const auto stored = in.read<int64_t>();
  if (stored != static_cast<int64_t>(2 * probes_.size()))
    throw std::runtime_error(fmt::format("probe checkpoint holds {} critics, configured for {}",
                                         stored, 2 * probes_.size()));
  auto read_into = [&](std::span<float> values) {
    const auto v = in.read_vector<float>();
    if (v.size() != values.size())
      throw std::runtime_error("probe checkpoint: a critic has another size");
    std::copy(v.begin(), v.end(), values.begin());
  };
  for (TwinQ& p : probes_)
    for (int j = 0; j < 2; ++j) read_into(p.critic(j).parameters());
  for (TwinQ& p : probes_)
    for (int j = 0; j < 2; ++j) read_into(p.target(j).parameters());
  for (TwinQ& p : probes_)
    for (int j = 0; j < 2; ++j) p.adam(j).load_state(in);
}

}  // namespace gammarl::sac
