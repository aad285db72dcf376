#include "gammarl/discount/population.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "gammarl/core/error.hpp"
#include "gammarl/discount/bandit.hpp"

namespace gammarl::discount {

void visit_fields(PopulationConfig& c, FieldVisitor& v) {
  v.section("pbt", "population-based training of gamma: `gammarl pbt` and the sweep strategy pbt (docs/discount.md)");
  v.field("members", c.members, "runs in the population", in_range(2, 1024, true, "an integer in [2, 1024]"));
  v.field("interval", c.interval, "policy updates between exploit rounds", positive_integer());
  v.field("warmup", c.warmup,
          "updates before the first round (a burn-in; scores count only the episodes after it)",
          at_least(0, "an integer >= 0"));
  v.field("quantile", c.quantile, "fraction of members in the bottom (and top) quantile",
          open_closed(0, 0.5, "a number in (0, 0.5]"));
  v.field("factor_lo", c.factor_lo, "1 - gamma is multiplied or divided by a factor from this ...",
          above(1, "a number > 1"));
  v.field("factor_hi", c.factor_hi, "... to this", above(1, "a number > 1"));
  v.field("gamma_lo", c.gamma_lo, "the members start evenly in log 1/(1 - g) from this discount ...",
          a_discount());
  v.field("gamma_hi", c.gamma_hi, "... to this one; a perturbed gamma is kept within both",
          a_discount());
}

void validate(const PopulationConfig& c) {
  check_fields(c, visit_fields);
  if (c.factor_lo > c.factor_hi)
    throw FieldError("pbt.factor_lo", fmt::format("pbt.factor_lo = {} is invalid: it must not "
                                                  "exceed pbt.factor_hi ({})",
                                                  c.factor_lo, c.factor_hi));
  if (c.gamma_lo >= c.gamma_hi)
    throw FieldError("pbt.gamma_lo", fmt::format("pbt.gamma_lo = {} is invalid: it must be "
                                                 "below pbt.gamma_hi ({})",
                                                 c.gamma_lo, c.gamma_hi));
}

std::vector<double> initial_gammas(const PopulationConfig& c) {
  return bandit_arms(c.gamma_lo, c.gamma_hi, c.members);
}

double perturb(double gamma, const PopulationConfig& c, Rng& rng) {
  const double factor = rng.uniform(c.factor_lo, c.factor_hi);
  const bool up = rng.uniform() < 0.5;  // more of the horizon: 1 - gamma divided
  const double rest = up ? (1.0 - gamma) / factor : (1.0 - gamma) * factor;
  return std::clamp(1.0 - rest, c.gamma_lo, c.gamma_hi);
}

std::vector<Exploit> exploit_round(const std::vector<double>& scores,
                                   const std::vector<double>& gammas, const PopulationConfig& c,
                                   Rng& rng) {
  const auto n = static_cast<int64_t>(scores.size());
  if (gammas.size() != scores.size() || n < 2)
    throw std::invalid_argument("exploit_round: one score and one gamma per member, two or more");
  std::vector<int64_t> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  // Highest score first; on a tie the lower index ranks higher (deterministic).
  std::stable_sort(order.begin(), order.end(),
                   [&](int64_t a, int64_t b) { return scores[a] > scores[b]; });
  const int64_t q = std::max<int64_t>(
      1, static_cast<int64_t>(std::floor(c.quantile * static_cast<double>(n))));
  std::vector<Exploit> out;
  for (int64_t k = 0; k < q; ++k) {
    const int64_t member = order[static_cast<size_t>(n - 1 - k)];
    const int64_t source = order[rng.uniform_int(static_cast<uint32_t>(q))];
    out.push_back({member, source, perturb(gammas[static_cast<size_t>(source)], c, rng)});
  }
  return out;
}

}  // namespace gammarl::discount
