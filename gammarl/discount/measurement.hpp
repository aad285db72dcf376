#pragma once
// What a learner measured for the discount controller after one policy update (Measurement),
// carried from the learner to Controller::observe unchanged, and the per-sample moments
// behind it (AdvantageMoments).
//
// Per-sample moments of the advantages under the two discounts the adaptive rule compares,
// so that the rule can ask whether their difference stands out of the batch's noise
// (discount.min_z). Plain sums: a learner adds samples (or merges intervals) and the rule
// reads means, variances and the standard error of any weighted difference.
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace gammarl::discount {

struct AdvantageMoments {
  double n = 0, sum_lo = 0, sum_hi = 0, sq_lo = 0, sq_hi = 0, cross = 0;

  void add(double lo, double hi) {
    n += 1;
    sum_lo += lo;
    sum_hi += hi;
    sq_lo += lo * lo;
    sq_hi += hi * hi;
    cross += lo * hi;
  }
  void add(std::span<const float> lo, std::span<const float> hi) {
    for (size_t i = 0; i < lo.size(); ++i) add(lo[i], hi[i]);
  }
  void merge(const AdvantageMoments& o) {
    n += o.n;
    sum_lo += o.sum_lo;
    sum_hi += o.sum_hi;
    sq_lo += o.sq_lo;
    sq_hi += o.sq_hi;
    cross += o.cross;
  }
  double mean_lo() const { return n > 0 ? sum_lo / n : 0.0; }
  double mean_hi() const { return n > 0 ? sum_hi / n : 0.0; }
  // Standard error of mean(w_lo A_lo - w_hi A_hi) over the samples, treating them as
  // independent (they are not quite: samples of one trajectory are correlated, so this is
  // a lower bound and min_z a loose gate; docs/discount.md). 0 with fewer than 2 samples.
  double se_of_difference(double w_lo = 1.0, double w_hi = 1.0) const {
    if (n < 2) return 0.0;
    const double m_lo = mean_lo(), m_hi = mean_hi();
    const double var_lo = (sq_lo - n * m_lo * m_lo) / (n - 1);
    const double var_hi = (sq_hi - n * m_hi * m_hi) / (n - 1);
    const double cov = (cross - n * m_lo * m_hi) / (n - 1);
    const double var = w_lo * w_lo * var_lo + w_hi * w_hi * var_hi - 2 * w_lo * w_hi * cov;
    return var > 0 ? std::sqrt(var / n) : 0.0;
  }
};

// One policy update's measurement. The learner values the discounts the controller asked
// for (Controller::measured()), or, when it asked for none, its own learning discount (SAC
// leaves that out for a controller that does not observe it, unless sac.log_advantage).
struct Measurement {
  int64_t env_steps = 0;           // environment steps taken so far (all envs, all ranks)
  std::vector<double> gammas;      // the discounts measured; gammas[0] first
  std::vector<double> advantage;   // A(gammas[i]): batch mean of the un-normalised advantages
  double td_error_sq = 0.0;        // batch mean squared TD error of the gammas[0] critic
  AdvantageMoments moments;        // per sample, A(gammas[0]) and A(gammas[1]) (two or more)
  // The episodes that ended during the update's data collection (all envs, all ranks): their
  // count and the sum of their undiscounted returns (a bandit's reward). The trainer's to fill.
  int64_t episodes = 0;
  double episode_return_sum = 0.0;
  // With Controller::wants_meta_gradient(): dJ'/dgamma, the meta-objective's derivative with
  // respect to the discount of the last inner update (none before the learner has one).
  std::optional<double> meta_gradient;

  // Sums over gradient steps (SAC measures at every step) and their mean: advantages and TD
  // error term by term, the moments pooled.
  Measurement& operator+=(const Measurement& o) {
    if (advantage.size() < o.advantage.size()) advantage.resize(o.advantage.size(), 0.0);
    for (size_t k = 0; k < o.advantage.size(); ++k) advantage[k] += o.advantage[k];
    td_error_sq += o.td_error_sq;
    moments.merge(o.moments);
    return *this;
  }
  void average_over(double steps) {
    for (double& a : advantage) a /= steps;
    td_error_sq /= steps;
  }

  // The measurement of one discount with no per-sample data (tests, library callers).
  static Measurement of(int64_t env_steps, std::vector<double> gammas,
                        std::vector<double> advantage, double td_error_sq) {
    return {env_steps, std::move(gammas), std::move(advantage), td_error_sq, {}, 0, 0.0, {}};
  }
};

}  // namespace gammarl::discount
