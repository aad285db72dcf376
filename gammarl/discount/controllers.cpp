#include "gammarl/discount/controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gammarl/core/error.hpp"
#include "gammarl/discount/adaptive.hpp"
#include "gammarl/discount/bandit.hpp"
#include "gammarl/discount/fixed.hpp"
#include "gammarl/discount/meta_gradient.hpp"
#include "gammarl/discount/progressive.hpp"

namespace gammarl::discount {

CriticLayout critic_layout(const Controller& controller) {
  const auto wanted = static_cast<int64_t>(controller.measured().size());
  if (controller.critics() == Critics::agent_heads) return {std::max<int64_t>(1, wanted), 0};
  return {1, wanted};
}

void visit_fields(DiscountConfig& d, FieldVisitor& v) {
  v.section("discount", "the discount-factor schedule (docs/discount.md)");
  v.field("kind", d.kind, "fixed, progressive, adaptive, bandit or meta",
          one_of({"fixed", "progressive", "adaptive", "bandit", "meta"}));
  v.field("gamma", d.gamma, "fixed: the discount", a_discount());
  v.field("gamma0", d.gamma0, "progressive: starting discount", a_discount());
  v.field("rate", d.rate, "progressive: per epoch gamma <- 1 - (1 - gamma) * rate",
          open_closed(0, 1, "a number in (0, 1]"));
  v.field("gamma_max", d.gamma_max, "progressive: the cap", a_discount());
  v.field("epoch_steps", d.epoch_steps, "progressive: environment steps per epoch",
          positive_integer());
  v.field("lr_decay", d.lr_decay, "progressive: learning-rate factor per epoch (1: off)",
          open_closed(0, 1, "a number in (0, 1]"));
  v.field("gamma_lo", d.gamma_lo, "adaptive: starting learning discount", a_discount());
  v.field("gamma_hi", d.gamma_hi, "adaptive: starting upper bound", a_discount());
  // 0: measure only. The probes still measure A(gamma_lo) and A(gamma_hi) and the rule's
  // decision is logged (moved: +1 raise, -1 lower), but neither discount moves.
  v.field("step", d.step,
          "adaptive: c, the largest change per update (0: measure only: A(g) and the decision "
          "are logged, the discounts never move)",
          in_range(0, 1, false, "a number in [0, 1) (0: measure only)"));
  v.field("horizon_normalised", d.horizon_normalised,
          "adaptive: compare (1 - g) A(g) instead of A(g)");
  v.field("critic", d.critic,
          "adaptive: separate (probe critics sharing nothing with the agent) or shared (extra "
          "value heads on the agent's critic)",
          one_of({"separate", "shared"}));
  v.field("warmup", d.warmup, "adaptive: updates before the first comparison",
          at_least(0, "an integer >= 0"));
  v.field("compare_every", d.compare_every, "adaptive: compare every K updates",
          positive_integer());
  v.field("min_z", d.min_z,
          "adaptive: move only when |A_lo - A_hi| > min_z standard errors (0: always)",
          at_least(0, "a number >= 0 (0: off)"));
  v.field("bandit_arms", d.bandit_arms,
          "bandit: gammas to choose from, evenly spaced in log 1/(1 - g)",
          in_range(2, 64, true, "an integer in [2, 64]"));
  v.field("bandit_lo", d.bandit_lo, "bandit: the smallest arm", a_discount());
  v.field("bandit_hi", d.bandit_hi, "bandit: the largest arm", a_discount());
  v.field("bandit_window", d.bandit_window, "bandit: plays the UCB statistics look back over",
          positive_integer());
  v.field("bandit_epsilon", d.bandit_epsilon, "bandit: chance of a uniformly random arm",
          in_range(0, 1, true, "a number in [0, 1]"));
  v.field("bandit_beta", d.bandit_beta, "bandit: weight of the exploration bonus",
          at_least(0, "a number >= 0"));
  v.field("meta_gamma0", d.meta_gamma0, "meta: the starting discount", a_discount());
  v.field("meta_reference", d.meta_reference,
          "meta: gamma' of the meta-objective and of its own critic", a_discount());
  v.field("meta_lr", d.meta_lr, "meta: Adam's step size on logit(gamma)",
          open_closed(0, 10, "a number in (0, 10]"));
  v.field("meta_lo", d.meta_lo, "meta: the smallest discount it may reach", a_discount());
  v.field("meta_hi", d.meta_hi, "meta: the largest discount it may reach", a_discount());
}

// Every field, whatever the kind: a value no controller could use (discount.gamma = 1.5 with
// kind = adaptive) is a mistake the user should hear about, not a silently unused field.
void validate(const DiscountConfig& c) {
  check_fields(c, visit_fields);
  if (c.kind == "adaptive" && c.gamma_lo >= c.gamma_hi)
    throw FieldError("discount.gamma_lo",
                     fmt::format("discount.gamma_lo = {} is invalid: the adaptive rule needs "
                                 "gamma_lo < gamma_hi ({})",
                                 c.gamma_lo, c.gamma_hi));
  if (c.kind == "bandit" && c.bandit_lo >= c.bandit_hi)
    throw FieldError("discount.bandit_lo",
                     fmt::format("discount.bandit_lo = {} is invalid: the bandit's arms need "
                                 "bandit_lo < bandit_hi ({})",
                                 c.bandit_lo, c.bandit_hi));
  if (c.kind == "meta" && !(c.meta_lo <= c.meta_gamma0 && c.meta_gamma0 <= c.meta_hi))
    throw FieldError("discount.meta_gamma0",
                     fmt::format("discount.meta_gamma0 = {} is invalid: it must lie in "
                                 "[meta_lo, meta_hi] = [{}, {}]",
                                 c.meta_gamma0, c.meta_lo, c.meta_hi));
}

std::unique_ptr<Controller> make_controller(const DiscountConfig& c, uint64_t seed) {
  validate(c);
  if (c.kind == "bandit") return std::make_unique<BanditController>(c, seed);
  if (c.kind == "meta") return std::make_unique<MetaGradientController>(c);
  if (c.kind == "fixed") return std::make_unique<FixedController>(c.gamma);
  if (c.kind == "progressive")
    return std::make_unique<ProgressiveController>(c.gamma0, c.rate, c.gamma_max, c.epoch_steps,
                                                 c.lr_decay);
  return std::make_unique<AdaptiveController>(c);
}

}  // namespace gammarl::discount
