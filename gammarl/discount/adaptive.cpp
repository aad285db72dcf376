#include "gammarl/discount/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gammarl::discount {

AdaptiveController::AdaptiveController(double gamma_lo, double gamma_hi, double step,
                                       bool horizon_normalised)
    : gamma_lo_(gamma_lo),
      gamma_hi_(gamma_hi),
      step_(step),
      horizon_normalised_(horizon_normalised) {
  frozen_ = gamma_lo_ >= gamma_hi_;
}

AdaptiveController::AdaptiveController(const DiscountConfig& c)
    : AdaptiveController(c.gamma_lo, c.gamma_hi, c.step, c.horizon_normalised) {
  critics_ = c.critic == "shared" ? Critics::agent_heads : Critics::probes;
  warmup_ = c.warmup;
  compare_every_ = c.compare_every;
  min_z_ = c.min_z;
}

std::vector<double> AdaptiveController::measured() const {
  // Probes rest once the rule has frozen; value heads on the agent's critic keep theirs.
  if (frozen_ && critics_ == Critics::probes) return {};
  return {gamma_lo_, gamma_hi_};
}

void AdaptiveController::observe(const Measurement& m) {
  last_move_ = 0;
  if (frozen_) return;
  ++updates_;
  if (m.advantage.size() < 2)
    throw std::invalid_argument("adaptive discount: the measurement holds no A(gamma_hi)");
  const double delta = m.td_error_sq;
  // sigma_1 = 1; a zero TD error (nothing to normalise by) also leaves the step unscaled.
  sigma_ = (updates_ == 1 || delta <= 0.0) ? 1.0 : 1.0 + std::abs(previous_td_ - delta) / delta;
  previous_td_ = delta;
  const double w_lo = horizon_normalised_ ? 1.0 - gamma_lo_ : 1.0;
  const double w_hi = horizon_normalised_ ? 1.0 - gamma_hi_ : 1.0;
  const double a_lo = w_lo * m.advantage[0], a_hi = w_hi * m.advantage[1];
  last_se_ = m.moments.se_of_difference(w_lo, w_hi);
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

std::vector<std::pair<std::string, double>> AdaptiveController::log_values() const {
  return {{"gamma", gamma_lo_},
          {"gamma_hi", gamma_hi_},
          {"adv_se", last_se_},
          {"moved", static_cast<double>(last_move_)},
          {"sigma", sigma_},
          {"frozen", frozen_ ? 1.0 : 0.0}};
}

std::map<std::string, double> AdaptiveController::state() const {
  return {{"gamma_lo", gamma_lo_},         {"gamma_hi", gamma_hi_},
          {"frozen", frozen_ ? 1.0 : 0.0}, {"updates", static_cast<double>(updates_)},
          {"previous_td", previous_td_},   {"sigma", sigma_},
          {"adv_se", last_se_},            {"moved", static_cast<double>(last_move_)}};
}

void AdaptiveController::load_state(const std::map<std::string, double>& state) {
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
  last_se_ = get("adv_se");
  last_move_ = static_cast<int>(get("moved"));
}

}  // namespace gammarl::discount
