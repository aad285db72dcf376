#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gammarl/core/error.hpp"
#include "gammarl/discount/adaptive.hpp"
#include "gammarl/discount/fixed.hpp"
#include "gammarl/discount/progressive.hpp"

namespace gammarl::discount {

// --- progressive ---

ProgressiveSchedule::ProgressiveSchedule(double gamma0, double rate, double gamma_max,
                                         int64_t epoch_steps, double lr_decay)
    : gamma_(std::min(gamma0, gamma_max)),
      rate_(rate),
      gamma_max_(gamma_max),
      epoch_steps_(epoch_steps),
      lr_decay_(lr_decay) {}

void ProgressiveSchedule::observe(const UpdateStats& stats) {
  // An update may span several epochs (large rollouts): apply each one that has ended.
  while ((epochs_done_ + 1) * epoch_steps_ <= stats.env_steps) {
    ++epochs_done_;
    gamma_ = std::min(gamma_max_, 1.0 - (1.0 - gamma_) * rate_);
    lr_scale_ *= lr_decay_;
  }
}

std::vector<std::pair<std::string, double>> ProgressiveSchedule::log_values() const {
  return {{"gamma", gamma_}, {"epochs", static_cast<double>(epochs_done_)}};
}

std::map<std::string, double> ProgressiveSchedule::state() const {
  return {{"gamma", gamma_},
          {"epochs_done", static_cast<double>(epochs_done_)},
          {"lr_scale", lr_scale_}};
}

void ProgressiveSchedule::load_state(const std::map<std::string, double>& state) {
  gamma_ = state.at("gamma");
  epochs_done_ = static_cast<int64_t>(state.at("epochs_done"));
  lr_scale_ = state.at("lr_scale");
}

// --- adaptive ---

AdaptiveSchedule::AdaptiveSchedule(double gamma_lo, double gamma_hi, double step,
                                   bool horizon_normalised)
    : gamma_lo_(gamma_lo),
      gamma_hi_(gamma_hi),
      step_(step),
      horizon_normalised_(horizon_normalised) {
  frozen_ = gamma_lo_ >= gamma_hi_;
}

AdaptiveSchedule::AdaptiveSchedule(const ScheduleConfig& c)
    : AdaptiveSchedule(c.gamma_lo, c.gamma_hi, c.step, c.horizon_normalised) {
  separate_ = c.critic == "separate";
  warmup_ = c.warmup;
  compare_every_ = c.compare_every;
  min_z_ = c.min_z;
}

std::vector<double> AdaptiveSchedule::gammas() const {
  if (separate_) return {gamma_lo_};
  return {gamma_lo_, gamma_hi_};
}

std::vector<double> AdaptiveSchedule::probe_gammas() const {
  if (!separate_ || frozen_) return {};
  return {gamma_lo_, gamma_hi_};
}

void AdaptiveSchedule::observe(const UpdateStats& stats) {
  last_move_ = 0;
  if (frozen_) return;
  ++updates_;
  const double delta = stats.td_error_sq;
  // sigma_1 = 1; a zero TD error (nothing to normalise by) also leaves the step unscaled.
  sigma_ = (updates_ == 1 || delta <= 0.0) ? 1.0 : 1.0 + std::abs(previous_td_ - delta) / delta;
  previous_td_ = delta;
  last_advantage_lo_ = stats.advantage_lo;
  last_advantage_hi_ = stats.advantage_hi;
  const double w_lo = horizon_normalised_ ? 1.0 - gamma_lo_ : 1.0;
  const double w_hi = horizon_normalised_ ? 1.0 - gamma_hi_ : 1.0;
  const double a_lo = w_lo * stats.advantage_lo, a_hi = w_hi * stats.advantage_hi;
  last_se_ = stats.moments.se_of_difference(w_lo, w_hi);
  // The variants: warm-up, a comparison every K updates, a z-gate on the difference.
  if (updates_ <= warmup_) return;
  if ((updates_ - warmup_ - 1) % compare_every_ != 0) return;
  if (min_z_ > 0.0 && std::abs(a_lo - a_hi) <= min_z_ * last_se_) return;
  if (a_lo < a_hi) {
    gamma_lo_ += step_ / sigma_;
    last_move_ = 1;
  } else if (a_lo > a_hi) {
    gamma_hi_ -= step_ / sigma_;
    last_move_ = -1;
  }
  if (gamma_lo_ >= gamma_hi_) {
    gamma_lo_ = std::min(gamma_lo_, gamma_hi_);
    frozen_ = true;
  }
}

std::vector<std::pair<std::string, double>> AdaptiveSchedule::log_values() const {
  return {{"gamma", gamma_lo_},
          {"gamma_hi", gamma_hi_},
          {"adv_lo", last_advantage_lo_},
          {"adv_hi", last_advantage_hi_},
          {"adv_se", last_se_},
          {"moved", static_cast<double>(last_move_)},
          {"sigma", sigma_},
          {"frozen", frozen_ ? 1.0 : 0.0}};
}

std::map<std::string, double> AdaptiveSchedule::state() const {
  return {{"gamma_lo", gamma_lo_},         {"gamma_hi", gamma_hi_},
          {"frozen", frozen_ ? 1.0 : 0.0}, {"updates", static_cast<double>(updates_)},
          {"previous_td", previous_td_},   {"sigma", sigma_},
          {"adv_lo", last_advantage_lo_},  {"adv_hi", last_advantage_hi_},
          {"adv_se", last_se_},            {"moved", static_cast<double>(last_move_)}};
}

void AdaptiveSchedule::load_state(const std::map<std::string, double>& state) {
  // Keys added later default to 0, so older checkpoints still load.
  auto get = [&](const char* key) {
    const auto it = state.find(key);
    return it == state.end() ? 0.0 : it->second;
  };
  gamma_lo_ = state.at("gamma_lo");
  gamma_hi_ = state.at("gamma_hi");
  frozen_ = state.at("frozen") != 0.0;
  updates_ = static_cast<int64_t>(state.at("updates"));
  previous_td_ = state.at("previous_td");
  sigma_ = state.at("sigma");
  last_advantage_lo_ = state.at("adv_lo");
  last_advantage_hi_ = state.at("adv_hi");
  last_se_ = get("adv_se");
  last_move_ = static_cast<int>(get("moved"));
}

// --- factory ---

namespace {
void require(bool ok, const std::string& field, double value, const std::string& allowed) {
  if (!ok)
    throw FieldError("discount." + field,
                     fmt::format("discount.{} = {} is invalid: expected {}", field, value, allowed));
}
bool is_discount(double g) { return g >= 0.0 && g < 1.0; }
}  // namespace

// Every field, whatever the kind: a value no schedule could use (discount.gamma = 1.5 with
// kind = adaptive) is a mistake the user should hear about, not a silently unused field.
void validate(const ScheduleConfig& c) {
  if (c.kind != "fixed" && c.kind != "progressive" && c.kind != "adaptive")
    throw FieldError("discount.kind",
                     fmt::format("discount.kind = '{}' is invalid: expected one of fixed, "
                                 "progressive, adaptive",
                                 c.kind));
  require(is_discount(c.gamma), "gamma", c.gamma, "a discount in [0, 1)");
  require(is_discount(c.gamma0), "gamma0", c.gamma0, "a discount in [0, 1)");
  require(is_discount(c.gamma_max), "gamma_max", c.gamma_max, "a discount in [0, 1)");
  require(c.rate > 0.0 && c.rate <= 1.0, "rate", c.rate, "a number in (0, 1]");
  require(c.epoch_steps > 0, "epoch_steps", static_cast<double>(c.epoch_steps),
          "a positive integer");
  require(c.lr_decay > 0.0 && c.lr_decay <= 1.0, "lr_decay", c.lr_decay, "a number in (0, 1]");
  require(is_discount(c.gamma_lo), "gamma_lo", c.gamma_lo, "a discount in [0, 1)");
  require(is_discount(c.gamma_hi), "gamma_hi", c.gamma_hi, "a discount in [0, 1)");
  if (c.kind == "adaptive" && c.gamma_lo >= c.gamma_hi)
    throw FieldError("discount.gamma_lo",
                     fmt::format("discount.gamma_lo = {} is invalid: the adaptive rule needs "
                                 "gamma_lo < gamma_hi ({})",
                                 c.gamma_lo, c.gamma_hi));
  // 0: measure only. The probes still measure A(gamma_lo) and A(gamma_hi) and the rule's
  // decision is logged (moved: +1 raise, -1 lower), but neither discount moves.
  require(c.step >= 0.0 && c.step < 1.0, "step", c.step, "a number in [0, 1) (0: measure only)");
  if (c.critic != "separate" && c.critic != "shared")
    throw FieldError("discount.critic",
                     fmt::format("discount.critic = '{}' is invalid: expected separate or shared",
                                 c.critic));
  require(c.warmup >= 0, "warmup", static_cast<double>(c.warmup), "an integer >= 0");
  require(c.compare_every >= 1, "compare_every", static_cast<double>(c.compare_every),
          "a positive integer");
  require(c.min_z >= 0.0, "min_z", c.min_z, "a number >= 0 (0: off)");
}

std::unique_ptr<Schedule> make_schedule(const ScheduleConfig& c) {
  validate(c);
  if (c.kind == "fixed") return std::make_unique<FixedSchedule>(c.gamma);
  if (c.kind == "progressive")
    return std::make_unique<ProgressiveSchedule>(c.gamma0, c.rate, c.gamma_max, c.epoch_steps,
                                                 c.lr_decay);
  return std::make_unique<AdaptiveSchedule>(c);
}

}  // namespace gammarl::discount
