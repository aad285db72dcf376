#pragma once
// Population-based training of the discount (Jaderberg et al. 2017; shared/design/
// controllers.md): the decision rule, with no knowledge of runs or files. N members train
// side by side, each at its own fixed gamma; every `interval` updates the members are ranked
// by their recent return, and each member of the bottom quantile copies a top-quantile
// member (weights and optimiser state: exploit) and takes that member's gamma perturbed
// (explore): 1 - gamma multiplied or divided, with equal chance, by a factor drawn uniformly
// from [factor_lo, factor_hi] (IsaacGymEnvs' PBT mutation of discounts: x1.2 on gamma itself
// would leave [0, 1]), clamped to [gamma_lo, gamma_hi]. experiments/pbt.hpp runs it over
// `gammarl train` processes and their checkpoints.
#include <cstdint>
#include <vector>

#include "gammarl/core/fields.hpp"
#include "gammarl/core/rng.hpp"

namespace gammarl::discount {

struct PopulationConfig {  // [pbt]: read by `gammarl pbt` and the sweep strategy pbt
  int64_t members = 4;     // runs in the population
  int64_t interval = 10;   // policy updates between two exploit rounds
  // Updates before the first round (a burn-in): e.g. SAC's learning_starts, whose random
  // actions would otherwise be what the first round ranks. Scores count only what follows.
  int64_t warmup = 0;
  double quantile = 0.25;  // fraction of members in the bottom (and the top) quantile
  double factor_lo = 1.1;  // 1 - gamma is multiplied or divided by a factor in [lo, hi]
  double factor_hi = 1.2;
  // The members start at `members` discounts spaced evenly in log 1/(1 - g) over this range,
  // and a perturbed gamma is clamped to it.
  double gamma_lo = 0.5;
  double gamma_hi = 0.995;
};

void visit_fields(PopulationConfig& config, FieldVisitor& visitor);
// Every field, and factor_lo <= factor_hi, gamma_lo < gamma_hi (a FieldError naming it).
void validate(const PopulationConfig& config);

// The members' starting discounts.
std::vector<double> initial_gammas(const PopulationConfig& config);

// 1 - gamma multiplied or divided by a factor ~ U[factor_lo, factor_hi], clamped. Draws two
// numbers from `rng` (the factor, then the coin), whatever the outcome.
double perturb(double gamma, const PopulationConfig& config, Rng& rng);

struct Exploit {
  int64_t member = 0;  // the one that copies
  int64_t source = 0;  // the one it copies
  double gamma = 0;    // its new discount: the source's, perturbed
};

// One round: the bottom max(1, floor(quantile N)) members by score (ties: the higher index
// lower) each copy a member of the top as many, drawn uniformly, with a perturbed gamma.
std::vector<Exploit> exploit_round(const std::vector<double>& scores,
                                   const std::vector<double>& gammas,
                                   const PopulationConfig& config, Rng& rng);

}  // namespace gammarl::discount
