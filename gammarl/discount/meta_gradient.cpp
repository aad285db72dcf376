#include "gammarl/discount/meta_gradient.hpp"

#include <algorithm>
#include <cmath>

namespace gammarl::discount {

double logit(double g) { return std::log(g / (1.0 - g)); }

MetaGradientController::MetaGradientController(const DiscountConfig& c)
    : reference_(c.meta_reference),
      lr_(c.meta_lr),
      eta_lo_(logit(c.meta_lo)),
      eta_hi_(logit(c.meta_hi)),
      eta_(logit(c.meta_gamma0)) {}

double MetaGradientController::gamma() const { return 1.0 / (1.0 + std::exp(-eta_)); }

void MetaGradientController::observe(const Measurement& m) {
  last_gradient_ = 0;
  if (!m.meta_gradient || !std::isfinite(*m.meta_gradient)) return;  // the first update: no trace yet
  last_gradient_ = *m.meta_gradient;
  const double g = gamma();
  const double d_eta = last_gradient_ * g * (1.0 - g);
  ++steps_;
  m_ = 0.9 * m_ + 0.1 * d_eta;
  v_ = 0.999 * v_ + 0.001 * d_eta * d_eta;
  const double m_hat = m_ / (1.0 - std::pow(0.9, static_cast<double>(steps_)));
  const double v_hat = v_ / (1.0 - std::pow(0.999, static_cast<double>(steps_)));
  eta_ = std::clamp(eta_ + lr_ * m_hat / (std::sqrt(v_hat) + 1e-8), eta_lo_, eta_hi_);
}

std::vector<std::pair<std::string, double>> MetaGradientController::log_values() const {
  return {{"gamma", gamma()}, {"meta_gradient", last_gradient_}, {"eta", eta_}};
}

std::map<std::string, double> MetaGradientController::state() const {
  return {{"eta", eta_},
          {"adam_m", m_},
          {"adam_v", v_},
          {"adam_steps", static_cast<double>(steps_)},
          {"last_gradient", last_gradient_}};
}

void MetaGradientController::load_state(const std::map<std::string, double>& s) {
  eta_ = s.at("eta");
  m_ = s.at("adam_m");
  v_ = s.at("adam_v");
  steps_ = static_cast<int64_t>(s.at("adam_steps"));
  last_gradient_ = s.at("last_gradient");
}

}  // namespace gammarl::discount
