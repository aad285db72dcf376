#include "gammarl/discount/progressive.hpp"

#include <algorithm>

namespace gammarl::discount {

ProgressiveController::ProgressiveController(double gamma0, double rate, double gamma_max,
                                         int64_t epoch_steps, double lr_decay)
    : gamma_(std::min(gamma0, gamma_max)),
      rate_(rate),
      gamma_max_(gamma_max),
      epoch_steps_(epoch_steps),
      lr_decay_(lr_decay) {}

void ProgressiveController::observe(const Measurement& measurement) {
  // An update may span several epochs (large rollouts): apply each one that has ended.
  while ((epochs_done_ + 1) * epoch_steps_ <= measurement.env_steps) {
    ++epochs_done_;
    gamma_ = std::min(gamma_max_, 1.0 - (1.0 - gamma_) * rate_);
    lr_scale_ *= lr_decay_;
  }
}

std::map<std::string, double> ProgressiveController::state() const {
  return {{"gamma", gamma_},
          {"epochs_done", static_cast<double>(epochs_done_)},
          {"lr_scale", lr_scale_}};
}

void ProgressiveController::load_state(const std::map<std::string, double>& state) {
  gamma_ = state.at("gamma");
  epochs_done_ = static_cast<int64_t>(state.at("epochs_done"));
  lr_scale_ = state.at("lr_scale");
}

}  // namespace gammarl::discount
