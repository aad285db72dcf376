#pragma once
// The discount factor as a run-time object (shared/design/discount.md): one schedule per
// run, asked for gamma() at every GAE / TD-target computation, told what each policy update
// measured through observe(), checkpointed whole and logged every update.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gammarl/discount/advantage_moments.hpp"

namespace gammarl::discount {

// What one policy update measured, for the schedules that adapt.
struct UpdateStats {
  int64_t env_steps = 0;  // environment steps taken so far (all envs)
  double advantage_lo =
      0.0;  // A(gamma_lo): batch mean of un-normalised advantages, learning discount
  double advantage_hi = 0.0;  // A(gamma_hi): the same under the upper discount (adaptive only)
  double td_error_sq = 0.0;   // batch mean squared TD error of the gamma_lo critic
  AdvantageMoments moments;   // per-sample advantages behind the two means (for min_z)
};

struct ScheduleConfig {
  std::string kind = "adaptive";  // fixed | progressive | adaptive
  // fixed
  double gamma = 0.99;  // the constant discount
  // progressive (Francois-Lavet et al. 2015)
  double gamma0 = 0.9;          // starting discount
  double rate = 0.98;           // per epoch: gamma <- 1 - (1 - gamma) * rate
  double gamma_max = 0.99;      // the cap
  int64_t epoch_steps = 10000;  // environment steps per epoch
  double lr_decay = 1.0;        // learning-rate factor per epoch (1: off, the default)
  // adaptive (Kim et al. 2022, as reconstructed in shared/design/discount.md)
  double gamma_lo = 0.5;            // starting learning discount (the low limit)
  double gamma_hi = 0.99;           // starting upper bound
  double step = 0.01;               // c: the largest change per update (0: measure only)
  bool horizon_normalised = false;  // compare (1 - g) A(g) instead of raw A(g)
  // Who measures A(gamma_lo) and A(gamma_hi): "separate" (default) two probe critics of
  // identical architecture and training that share nothing with the agent, so the agent
  // learns exactly as a fixed-gamma agent at gamma_lo; "shared" one extra value head per
  // discount on the agent's own critic (the first implementation, kept as an ablation).
  std::string critic = "separate";
  int64_t warmup = 10;        // updates before the first comparison (the probes fit first)
  int64_t compare_every = 1;  // compare every K updates after the warm-up
  double min_z = 0.0;  // move only when |difference| > min_z standard errors (0: always)
};

class Schedule {
 public:
  virtual ~Schedule() = default;
  virtual std::string kind() const = 0;
  // The discount to learn with now.
  virtual double gamma() const = 0;
  // The discounts the agent's critic must value, one value head each; gammas()[0] is gamma().
  virtual std::vector<double> gammas() const { return {gamma()}; }
  // Whether the schedule measures advantages with probe critics of its own (built once by
  // the learner), and the discounts they value now: {gamma_lo, gamma_hi} until the schedule
  // freezes, then none (the probes stop training and cost nothing).
  virtual bool uses_probes() const { return false; }
  virtual std::vector<double> probe_gammas() const { return {}; }
  // Called once after every policy update.
  virtual void observe(const UpdateStats& stats) = 0;
  // True once gamma will never change again.
  virtual bool frozen() const = 0;
  // Multiplier of the base learning rate (progressive's optional decay; 1 otherwise).
  virtual double learning_rate_scale() const { return 1.0; }
  // Named values to log every update (always including "gamma").
  virtual std::vector<std::pair<std::string, double>> log_values() const = 0;
  // The whole state as named numbers, for checkpoints; load_state() restores it.
  virtual std::map<std::string, double> state() const = 0;
  virtual void load_state(const std::map<std::string, double>& state) = 0;
};

// Checks every field of `config` (whatever its kind), naming the bad one (a FieldError).
void validate(const ScheduleConfig& config);
// validate(), then the schedule of config.kind.
std::unique_ptr<Schedule> make_schedule(const ScheduleConfig& config);

}  // namespace gammarl::discount
