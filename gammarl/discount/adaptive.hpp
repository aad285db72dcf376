#pragma once
// The paper's adaptive discount (Kim et al. 2022; reconstruction in
// shared/design/discount.md, choices in docs/discount.md).
//
// Two discounts: gamma_lo (learned with; starts low) and gamma_hi (an upper bound). After
// update k, with A(g) the batch-mean advantage under g and delta_k the batch-mean squared
// TD error of the gamma_lo critic,
//   sigma_k = 1 + |delta_{k-1} - delta_k| / delta_k      (sigma_1 = 1)
//   A(gamma_lo) < A(gamma_hi):  gamma_lo += c / sigma_k   (looking further pays: rise)
//   A(gamma_lo) > A(gamma_hi):  gamma_hi -= c / sigma_k   (the long horizon overestimates)
//   gamma_lo >= gamma_hi:       gamma = min(gamma_lo, gamma_hi), frozen for good.
//
// Variants (docs/discount.md): no comparison in the first `warmup` updates (the critics fit
// first), then one every `compare_every` updates; with min_z > 0 a move needs
// |A_lo - A_hi| > min_z x its standard error over the batch. It asks for {gamma_lo,
// gamma_hi} to be measured until it freezes: by two probe critics (critic = "separate"), or
// by extra value heads on the agent's critic (critic = "shared", the ablation).
#include "gammarl/discount/controller.hpp"

namespace gammarl::discount {

class AdaptiveController final : public Controller {
 public:
  explicit AdaptiveController(const DiscountConfig& config);
  // The bare rule: no warm-up, a comparison every update, min_z = 0, probe critics.
  AdaptiveController(double gamma_lo, double gamma_hi, double step, bool horizon_normalised);
  std::string kind() const override { return "adaptive"; }
  double gamma() const override { return gamma_lo_; }
  std::vector<double> measured() const override;
  Critics critics() const override { return critics_; }
  void observe(const Measurement& measurement) override;
  bool frozen() const override { return frozen_; }
  double gamma_hi() const { return gamma_hi_; }
  double sigma() const { return sigma_; }
  // +1: gamma_lo rose, -1: gamma_hi fell, 0: no move, at the last observe().
  int last_move() const { return last_move_; }
  std::vector<std::pair<std::string, double>> log_values() const override;
  std::vector<std::pair<std::string, double>> summary_values() const override {
    return {{"gamma_hi", gamma_hi_}};
  }
  std::map<std::string, double> state() const override;
  void load_state(const std::map<std::string, double>& state) override;

 private:
  double gamma_lo_, gamma_hi_, step_;
  bool horizon_normalised_;
  Critics critics_ = Critics::probes;
  int64_t warmup_ = 0, compare_every_ = 1;
  double min_z_ = 0.0;
  bool frozen_ = false;
  int64_t updates_ = 0;
  double previous_td_ = 0.0;  // delta_{k-1}
  double sigma_ = 1.0;
  double last_se_ = 0.0;  // standard error of the compared difference
  int last_move_ = 0;
};

}  // namespace gammarl::discount
