#pragma once
// Fixed discount: the paper's grid is 0.5, 0.75, 0.85, 0.99.
#include "gammarl/discount/controller.hpp"

namespace gammarl::discount {

class FixedController final : public Controller {
 public:
  explicit FixedController(double gamma) : gamma_(gamma) {}
  std::string kind() const override { return "fixed"; }
  double gamma() const override { return gamma_; }
  bool observes_advantage() const override { return false; }
  void observe(const Measurement&) override {}
  bool frozen() const override { return true; }
  std::vector<std::pair<std::string, double>> log_values() const override {
    return {{"gamma", gamma_}};
  }
  std::map<std::string, double> state() const override { return {{"gamma", gamma_}}; }
  void load_state(const std::map<std::string, double>& state) override {
    gamma_ = state.at("gamma");
  }

 private:
  double gamma_;
};

}  // namespace gammarl::discount
