#pragma once
// The meta-gradient discount (Xu, van Hasselt and Silver 2018, "Meta-Gradient Reinforcement
// Learning"; shared/design/controllers.md; docs/discount.md says what is theirs and what is
// ours). gamma = sigmoid(eta), eta a meta-parameter moved by Adam along
//   dJ'/deta = dJ'/dgamma * gamma (1 - gamma),
// where dJ'/dgamma = grad_theta' J'(theta') . dtheta'/dgamma is the one-step meta-gradient the
// learner measures (Measurement::meta_gradient): how the policy's objective at the reference
// discount gamma' (meta_reference; their 0.995), evaluated on a later batch than the one the
// inner update learned from, changes with the inner update's gamma. The meta-objective's
// advantages come from a critic of its own trained at gamma' (probe critic 0: measured() is
// {gamma'}), not from the agent's critic at gamma (the bias that removes: Bonnet et al. 2022).
// How each learner differentiates its update (what is kept, what is dropped):
// algos/ppo/meta_gradient.hpp, algos/sac/meta_gradient.hpp.
//
// Ours: gamma starts at meta_gamma0 (default 0.95, the middle of the benchmark's grid in log
// 1/(1 - g)) and is kept in [meta_lo, meta_hi] by clamping eta; Adam's step size is
// meta_lr (default 3e-3, the open JAX implementation's; the benchmark's short runs use more).
#include "gammarl/discount/controller.hpp"

namespace gammarl::discount {

class MetaGradientController final : public Controller {
 public:
  explicit MetaGradientController(const DiscountConfig& config);
  std::string kind() const override { return "meta"; }
  double gamma() const override;
  std::vector<double> measured() const override { return {reference_}; }
  bool wants_meta_gradient() const override { return true; }
  void observe(const Measurement& measurement) override;
  bool frozen() const override { return false; }
  std::vector<std::pair<std::string, double>> log_values() const override;
  std::map<std::string, double> state() const override;
  void load_state(const std::map<std::string, double>& state) override;

  double eta() const { return eta_; }

 private:
  double reference_, lr_, eta_lo_, eta_hi_;
  double eta_;
  // Adam on eta (beta1 0.9, beta2 0.999, eps 1e-8), ascending dJ'/deta.
  double m_ = 0, v_ = 0;
  int64_t steps_ = 0;
  double last_gradient_ = 0;  // dJ'/dgamma of the last observe() (0: none measured)
};

// log(g / (1 - g)): the eta of a discount g.
double logit(double g);

}  // namespace gammarl::discount
