#pragma once
// SAC's critic: twin Q networks (the clipped double Q of Fujimoto et al. 2018, as SAC uses
// it), their Polyak-averaged targets and their Adam states, with one output per discount.
// The agent owns one with a head per discount its controller has it value; every probe
// critic of the adaptive discount (soft_q_probe.hpp) is another with one head, so the TD
// step, the targets and the soft advantage are written once and tested once.
//
// Soft TD target of head h (discount gamma_h), for a batch of B transitions:
//   y_h = r + gamma_h (1 - terminated) (min_j Q'_{j,h}(s', a') - alpha log pi(a'|s')),
// and the batch-mean advantage the controller observes (shared/design/discount.md, SAC):
//   A(gamma_h) = mean_b [min_j Q_{j,h}(s, a) - (min_j Q_{j,h}(s, a_pi) - alpha log pi(a_pi|s))],
// both Q(s, a) and Q(s, a_pi) from the twins before the step's update (issue 34).
#include <cstdint>
#include <span>
#include <vector>

#include "gammarl/core/rng.hpp"
#include "gammarl/core/serialize.hpp"
#include "gammarl/discount/measurement.hpp"
#include "gammarl/nn/dense.hpp"

namespace gammarl::sac {

class TwinQ {
 public:
  // Twin 0 then twin 1 drawn from `init`; the targets start as copies.
  TwinQ(int64_t input_size, const std::vector<int64_t>& hidden, int64_t heads,
        nn::Activation activation, Rng& init);

  int64_t heads() const { return heads_; }
  nn::Mlp& critic(int j) { return critics_[static_cast<size_t>(j)]; }
  nn::Mlp& target(int j) { return targets_[static_cast<size_t>(j)]; }
  nn::Adam& adam(int j) { return adams_[static_cast<size_t>(j)]; }
  const nn::Mlp& critic(int j) const { return critics_[static_cast<size_t>(j)]; }
  const nn::Mlp& target(int j) const { return targets_[static_cast<size_t>(j)]; }
  const nn::Adam& adam(int j) const { return adams_[static_cast<size_t>(j)]; }

  // Soft TD targets y (B x H) at `gammas` from the target twins at joined [s', a'] (B rows).
  void td_targets(const float* joined_next, int64_t batch, std::span<const float> rewards,
                  std::span<const float> terminated, std::span<const float> next_log_probs,
                  double alpha, std::span<const double> gammas, std::vector<float>& y);
  // min_j Q'_j(s', a') (B x H) of the last td_targets().
  std::span<const float> min_next() const { return min_next_; }
  // min_j Q_j at joined inputs (B x H), from the twins as they are now.
  void min_q(const float* joined, int64_t batch, std::vector<float>& out);

  // What fit() measured, added to by every call (so that one sum runs over several critics).
  struct FitSums {
    double loss = 0;         // 0.5 sum over twins and heads of the mean squared TD error
    double td_error_sq = 0;  // mean squared TD error of twin 0, head 0 (when asked for)
  };
  // One Adam step of each twin on 0.5 sum_h mean_b (Q_j,h(s, a) - y_h)^2 at joined [s, a];
  // q_taken (B x H) gets min_j Q_j(s, a) from before the step.
  void fit(const float* joined, int64_t batch, std::span<const float> y, double learning_rate,
           FitSums& sums, bool with_td_error, std::vector<float>& q_taken);
  // target <- (1 - tau) target + tau critic, both twins.
  void polyak(double tau);

 private:
  int64_t heads_;
  std::vector<nn::Mlp> critics_, targets_;
  std::vector<nn::Adam> adams_;
  std::vector<float> min_next_, d_q_;
};

// A(gamma_c) of C critics from their min_j Q(s, a) and min_j Q(s, a_pi) (both B x C, row b
// holding critic c at b C + c) and log pi(a_pi|s) (B): batch means, and with C >= 2 the
// per-sample moments of critics 0 and 1. The TD error and env_steps are the caller's to set.
discount::Measurement soft_advantage_measurement(std::span<const float> q_taken,
                                                 std::span<const float> q_pi,
                                                 std::span<const float> log_prob_pi,
                                                 double alpha, std::vector<double> gammas);

}  // namespace gammarl::sac
