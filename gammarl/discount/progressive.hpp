#pragma once
// Progressive discount (Francois-Lavet, Fonteneau, Ernst 2015, "How to discount deep RL"):
// once per epoch of environment steps, gamma <- min(gamma_max, 1 - (1 - gamma) * rate);
// optionally the learning rate decays by lr_decay per epoch too (off by default).
#include "gammarl/discount/controller.hpp"

namespace gammarl::discount {

class ProgressiveController final : public Controller {
 public:
  ProgressiveController(double gamma0, double rate, double gamma_max, int64_t epoch_steps,
                        double lr_decay);
  std::string kind() const override { return "progressive"; }
  double gamma() const override { return gamma_; }
  bool observes_advantage() const override { return false; }  // it counts environment steps
  void observe(const Measurement& measurement) override;
  bool frozen() const override { return gamma_ >= gamma_max_ && lr_decay_ == 1.0; }
  double learning_rate_scale() const override { return lr_scale_; }
  std::vector<std::pair<std::string, double>> log_values() const override {
    return {{"gamma", gamma_}};
  }
  int64_t epochs_done() const { return epochs_done_; }
  std::map<std::string, double> state() const override;
  void load_state(const std::map<std::string, double>& state) override;

 private:
  double gamma_, rate_, gamma_max_;
  int64_t epoch_steps_;
  double lr_decay_;
  int64_t epochs_done_ = 0;
  double lr_scale_ = 1.0;
};

}  // namespace gammarl::discount
