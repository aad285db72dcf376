#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gammarl/core/error.hpp"
#include "gammarl/discount/adaptive.hpp"
#include "gammarl/discount/fixed.hpp"
#include "gammarl/discount/progressive.hpp"

namespace gammarl::discount {

namespace {
void require(bool ok, const std::string& field, double value, const std::string& allowed) {
  if (!ok)
    throw FieldError("discount." + field,
                     fmt::format("discount.{} = {} is invalid: expected {}", field, value, allowed));
}
bool is_discount(double g) { return g >= 0.0 && g < 1.0; }
}  // namespace

CriticLayout critic_layout(const Controller& controller) {
  const auto wanted = static_cast<int64_t>(controller.measured().size());
  if (controller.critics() == Critics::agent_heads) return {std::max<int64_t>(1, wanted), 0};
  return {1, wanted};
}

// Every field, whatever the kind: a value no schedule could use (discount.gamma = 1.5 with
// kind = adaptive) is a mistake the user should hear about, not a silently unused field.
void validate(const DiscountConfig& c) {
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

std::unique_ptr<Controller> make_controller(const DiscountConfig& c) {
  validate(c);
  if (c.kind == "fixed") return std::make_unique<FixedController>(c.gamma);
  if (c.kind == "progressive")
    return std::make_unique<ProgressiveController>(c.gamma0, c.rate, c.gamma_max, c.epoch_steps,
                                                 c.lr_decay);
  return std::make_unique<AdaptiveController>(c);
}

}  // namespace gammarl::discount
