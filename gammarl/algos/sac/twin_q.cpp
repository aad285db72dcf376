#include "gammarl/algos/sac/twin_q.hpp"

#include <algorithm>

#include "gammarl/algos/sac/targets.hpp"

namespace gammarl::sac {

TwinQ::TwinQ(int64_t input_size, const std::vector<int64_t>& hidden, int64_t heads,
             nn::Activation activation, Rng& init)
    : heads_(heads) {
  for (int j = 0; j < 2; ++j) {
    critics_.emplace_back(input_size, hidden, heads, activation, init);
    adams_.emplace_back(static_cast<int64_t>(critics_.back().parameters().size()));
  }
  targets_ = critics_;
}

void TwinQ::td_targets(const float* joined_next, int64_t batch, std::span<const float> rewards,
                       std::span<const float> terminated, std::span<const float> next_log_probs,
                       double alpha, std::span<const double> gammas, std::vector<float>& y) {
  const auto bh = static_cast<size_t>(batch * heads_);
  targets_[0].forward(joined_next, batch);
  targets_[1].forward(joined_next, batch);
  min_next_.resize(bh);
  for (size_t k = 0; k < bh; ++k)
    min_next_[k] = std::min(targets_[0].output()[k], targets_[1].output()[k]);
  y.resize(bh);
  soft_td_targets(rewards, terminated, min_next_, next_log_probs, alpha, gammas, y);
}

void TwinQ::min_q(const float* joined, int64_t batch, std::vector<float>& out) {
  const auto bh = static_cast<size_t>(batch * heads_);
  critics_[0].forward(joined, batch);
  out.assign(critics_[0].output(), critics_[0].output() + bh);
  critics_[1].forward(joined, batch);
  for (size_t k = 0; k < bh; ++k) out[k] = std::min(out[k], critics_[1].output()[k]);
}

void TwinQ::fit(const float* joined, int64_t batch, std::span<const float> y,
                double learning_rate, FitSums& sums, bool with_td_error,
                std::vector<float>& q_taken) {
  const auto bh = static_cast<size_t>(batch * heads_);
  const double inv_b = 1.0 / static_cast<double>(batch);
  q_taken.resize(bh);
  d_q_.resize(bh);
  for (int j = 0; j < 2; ++j) {
    nn::Mlp& critic = critics_[static_cast<size_t>(j)];
    critic.forward(joined, batch);
    const float* q = critic.output();
    for (size_t k = 0; k < bh; ++k) {
      const double error = static_cast<double>(q[k]) - y[k];
      sums.loss += 0.5 * error * error * inv_b;
      d_q_[k] = static_cast<float>(error * inv_b);
      q_taken[k] = j == 0 ? q[k] : std::min(q_taken[k], q[k]);
      if (with_td_error && j == 0 && k % static_cast<size_t>(heads_) == 0)
        sums.td_error_sq += error * error * inv_b;
    }
    critic.backward(joined, d_q_.data(), batch, true);
    adams_[static_cast<size_t>(j)].step(critic.parameters(), critic.gradients(), learning_rate);
  }
}

void TwinQ::polyak(double tau) {
  const auto t = static_cast<float>(tau);
  for (int j = 0; j < 2; ++j) {
    auto target = targets_[static_cast<size_t>(j)].parameters();
    auto source = critics_[static_cast<size_t>(j)].parameters();
    for (size_t k = 0; k < target.size(); ++k) target[k] = (1.0f - t) * target[k] + t * source[k];
  }
}

discount::Measurement soft_advantage_measurement(std::span<const float> q_taken,
                                                 std::span<const float> q_pi,
                                                 std::span<const float> log_prob_pi,
                                                 double alpha, std::vector<double> gammas) {
  const auto C = static_cast<int64_t>(gammas.size());
  discount::Measurement m;
  m.advantage = soft_advantages(q_taken, q_pi, log_prob_pi, alpha, C);
  m.gammas = std::move(gammas);
  if (C >= 2)  // per-sample advantages of critics 0 and 1, for the rule's z-gate
    for (size_t b = 0; b < log_prob_pi.size(); ++b) {
      const auto k = b * static_cast<size_t>(C);
      const double entropy = alpha * log_prob_pi[b];
      m.moments.add(q_taken[k] - (q_pi[k] - entropy), q_taken[k + 1] - (q_pi[k + 1] - entropy));
    }
  return m;
}

}  // namespace gammarl::sac
