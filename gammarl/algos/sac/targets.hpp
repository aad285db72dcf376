#pragma once
// The two formulas of SAC that the discount schedules depend on, as plain functions so that
// tests can check them on hand-made batches.
//
// Soft TD target of value head h (discount gamma_h), for a batch of B transitions:
//   y_h = r + gamma_h (1 - terminated) (min_j Q'_{j,h}(s', a') - alpha log pi(a'|s')),
// a' ~ pi(.|s'), Q' the target critics. A truncated episode has terminated = 0 and s' its
// final observation, so it bootstraps.
//
// Batch-mean advantage under discount gamma_h (shared/design/discount.md, SAC):
//   A(gamma_h) = mean_b [ Q_h(s, a) - V_h(s) ],  V_h(s) = min_j Q_{j,h}(s, a_pi) - alpha log
//   pi(a_pi|s),
// with a_pi ~ pi(.|s) one sample per state (an unbiased estimate of the soft value's
// expectation) and Q_h(s, a) = min_j Q_{j,h}(s, a), the same pessimistic estimate as in V.
#include <cstdint>
#include <span>
#include <vector>

namespace gammarl::sac {

// min_next_q: (B x H); rewards, terminated, next_log_prob: (B); targets out: (B x H).
void soft_td_targets(std::span<const float> rewards, std::span<const float> terminated,
                     std::span<const float> min_next_q, std::span<const float> next_log_prob,
                     double alpha, std::span<const double> gammas, std::span<float> targets);

// min_q_taken, min_q_pi: (B x H); log_prob_pi: (B). Returns A(gamma_h) for every head.
std::vector<double> soft_advantages(std::span<const float> min_q_taken,
                                    std::span<const float> min_q_pi,
                                    std::span<const float> log_prob_pi, double alpha,
                                    int64_t heads);

}  // namespace gammarl::sac
