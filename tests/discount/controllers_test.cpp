#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "gammarl/core/error.hpp"
#include "gammarl/discount/adaptive.hpp"
#include "gammarl/discount/bandit.hpp"
#include "gammarl/discount/meta_gradient.hpp"
#include "gammarl/discount/population.hpp"
#include "gammarl/discount/fixed.hpp"
#include "gammarl/discount/progressive.hpp"

namespace gammarl::discount {
namespace {

Measurement stats(double a_lo, double a_hi, double td, int64_t steps = 0) {
  return Measurement::of(steps, {0.5, 0.99}, {a_lo, a_hi}, td);
}

DiscountConfig adaptive(int64_t warmup, int64_t compare_every, double min_z,
                        const char* critic = "separate") {
  DiscountConfig c;
  c.kind = "adaptive";
  c.warmup = warmup;
  c.compare_every = compare_every;
  c.min_z = min_z;
  c.critic = critic;
  return c;
}

TEST(FixedController, NeverMoves) {
  FixedController s(0.75);
  s.observe(stats(1, 100, 3));
  EXPECT_EQ(s.gamma(), 0.75);
  EXPECT_TRUE(s.frozen());
  EXPECT_TRUE(s.measured().empty());
  EXPECT_EQ(critic_layout(s).heads, 1);
  EXPECT_EQ(critic_layout(s).probes, 0);
}

TEST(ProgressiveController, RisesOncePerEpochToTheCap) {
  ProgressiveController s(0.9, 0.98, 0.99, 1000, 1.0);
  s.observe(stats(0, 0, 0, 999));
  EXPECT_DOUBLE_EQ(s.gamma(), 0.9);
  s.observe(stats(0, 0, 0, 1000));
  EXPECT_DOUBLE_EQ(s.gamma(), 1 - 0.1 * 0.98);  // 0.902
  s.observe(stats(0, 0, 0, 3500));              // epochs 2 and 3 end inside this update
  EXPECT_DOUBLE_EQ(s.gamma(), 1 - 0.1 * 0.98 * 0.98 * 0.98);
  EXPECT_FALSE(s.frozen());
  s.observe(stats(0, 0, 0, 1000 * 200));  // 0.1 * 0.98^n < 0.01 after 114 epochs
  EXPECT_DOUBLE_EQ(s.gamma(), 0.99);
  EXPECT_TRUE(s.frozen());
}

TEST(ProgressiveController, OptionalLearningRateDecay) {
  ProgressiveController s(0.9, 0.98, 0.99, 10, 0.5);
  s.observe(stats(0, 0, 0, 25));
  EXPECT_DOUBLE_EQ(s.learning_rate_scale(), 0.25);
}

// Hand-computed: c = 0.01, gamma_lo = 0.5, gamma_hi = 0.99.
TEST(AdaptiveController, BothBranchesScaledBySigma) {
  AdaptiveController s(0.5, 0.99, 0.01, false);
  EXPECT_EQ(s.measured(), (std::vector<double>{0.5, 0.99}));
  s.observe(stats(1, 2, 4));  // A_lo < A_hi, sigma_1 = 1: gamma_lo + 0.01
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  EXPECT_DOUBLE_EQ(s.sigma(), 1.0);
  s.observe(stats(3, 1, 2));  // sigma = 1 + |4 - 2| / 2 = 2; A_lo > A_hi: gamma_hi - 0.005
  EXPECT_DOUBLE_EQ(s.sigma(), 2.0);
  EXPECT_DOUBLE_EQ(s.gamma_hi(), 0.985);
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  s.observe(stats(1, 1, 2));  // equal advantages: no change; sigma = 1
  EXPECT_DOUBLE_EQ(s.sigma(), 1.0);
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  EXPECT_DOUBLE_EQ(s.gamma_hi(), 0.985);
  s.observe(stats(0, 1, 1));  // sigma = 1 + |2 - 1| / 1 = 2: gamma_lo + 0.005
  EXPECT_DOUBLE_EQ(s.gamma(), 0.515);
  EXPECT_FALSE(s.frozen());
}

TEST(AdaptiveController, FreezesWhenTheBoundsMeetFromBelow) {
  AdaptiveController s(0.5, 0.515, 0.01, false);
  s.observe(stats(0, 1, 1));
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  s.observe(stats(0, 1, 1));  // 0.52 >= 0.515: clamp to gamma_hi and freeze
  EXPECT_TRUE(s.frozen());
  EXPECT_DOUBLE_EQ(s.gamma(), 0.515);
  s.observe(stats(0, 100, 1));
  EXPECT_DOUBLE_EQ(s.gamma(), 0.515);
}

TEST(AdaptiveController, FreezesWhenTheBoundsMeetFromAbove) {
  AdaptiveController s(0.9, 0.905, 0.01, false);
  s.observe(stats(2, 1, 1));  // gamma_hi 0.895 < gamma_lo: gamma = 0.895
  EXPECT_TRUE(s.frozen());
  EXPECT_DOUBLE_EQ(s.gamma(), 0.895);
}

TEST(AdaptiveController, HorizonNormalisedComparisonCanFlipTheBranch) {
  AdaptiveController raw(0.5, 0.9, 0.01, false), scaled(0.5, 0.9, 0.01, true);
  raw.observe(stats(1, 4, 1));     // 1 < 4: gamma_lo rises
  scaled.observe(stats(1, 4, 1));  // 0.5 * 1 > 0.1 * 4: gamma_hi falls
  EXPECT_DOUBLE_EQ(raw.gamma(), 0.51);
  EXPECT_DOUBLE_EQ(scaled.gamma(), 0.5);
  EXPECT_DOUBLE_EQ(scaled.gamma_hi(), 0.89);
}

// Probes measure {gamma_lo, gamma_hi} until the freeze, then rest; the shared-heads ablation
// keeps both heads on the agent's critic for the whole run.
TEST(AdaptiveController, ProbesMeasureUntilFrozenSharedHeadsAlways) {
  AdaptiveController separate(adaptive(0, 1, 0.0)), shared(adaptive(0, 1, 0.0, "shared"));
  EXPECT_EQ(separate.critics(), Critics::probes);
  EXPECT_EQ(separate.measured(), (std::vector<double>{0.5, 0.99}));
  EXPECT_EQ(critic_layout(separate).heads, 1);
  EXPECT_EQ(critic_layout(separate).probes, 2);
  EXPECT_EQ(shared.critics(), Critics::agent_heads);
  EXPECT_EQ(critic_layout(shared).heads, 2);
  EXPECT_EQ(critic_layout(shared).probes, 0);
  for (const char* critic : {"separate", "shared"}) {
    DiscountConfig c = adaptive(0, 1, 0.0, critic);
    c.gamma_hi = 0.505;
    AdaptiveController s(c);
    s.observe(stats(0, 1, 1));  // 0.51 >= 0.505: frozen at 0.505
    EXPECT_TRUE(s.frozen());
    EXPECT_EQ(s.gamma(), 0.505);
    if (s.critics() == Critics::probes)
      EXPECT_TRUE(s.measured().empty());  // the probes are no longer needed
    else
      EXPECT_EQ(s.measured(), (std::vector<double>{0.505, 0.505})) << critic;
  }
}

TEST(AdaptiveController, RefusesAMeasurementWithoutGammaHi) {
  AdaptiveController s(0.5, 0.99, 0.01, false);
  EXPECT_THROW(s.observe(Measurement::of(0, {0.5}, {1.0}, 1.0)), std::invalid_argument);
}

TEST(AdaptiveController, WarmupSkipsTheFirstComparisonsButTracksSigma) {
  AdaptiveController s(adaptive(2, 1, 0.0));
  s.observe(stats(0, 1, 4));  // update 1: warm-up
  s.observe(stats(0, 1, 2));  // update 2: warm-up; sigma = 1 + |4 - 2| / 2 = 2
  EXPECT_DOUBLE_EQ(s.gamma(), 0.5);
  EXPECT_DOUBLE_EQ(s.sigma(), 2.0);
  EXPECT_EQ(s.last_move(), 0);
  s.observe(stats(0, 1, 2));  // update 3: first comparison, sigma 1
  EXPECT_DOUBLE_EQ(s.gamma(), 0.51);
  EXPECT_EQ(s.last_move(), 1);
}

TEST(AdaptiveController, CompareEveryKUpdates) {
  AdaptiveController s(adaptive(1, 3, 0.0));
  std::vector<int> moves;
  for (int k = 1; k <= 8; ++k) {
    s.observe(stats(1, 0, 1));  // A_lo > A_hi whenever compared
    moves.push_back(s.last_move());
  }
  // warm-up 1, then updates 2, 5, 8 compare
  EXPECT_EQ(moves, (std::vector<int>{0, -1, 0, 0, -1, 0, 0, -1}));
  EXPECT_DOUBLE_EQ(s.gamma_hi(), 0.99 - 3 * 0.01);
}

TEST(AdaptiveController, MinZMovesOnlyOnADifferenceBeyondItsStandardError) {
  // Samples (A_lo, A_hi): differences 1, 3 -> mean 2, sd sqrt(2), se 1.
  Measurement clear = stats(2.5, 0.5, 1);
  clear.moments.add(3.0, 2.0);
  clear.moments.add(2.0, -1.0);
  EXPECT_DOUBLE_EQ(clear.moments.se_of_difference(), 1.0);
  AdaptiveController strict(adaptive(0, 1, 2.5)), loose(adaptive(0, 1, 1.5));
  strict.observe(clear);  // |2| <= 2.5 x 1: hold
  loose.observe(clear);   // |2| > 1.5 x 1: gamma_hi falls
  EXPECT_EQ(strict.last_move(), 0);
  EXPECT_DOUBLE_EQ(strict.gamma_hi(), 0.99);
  EXPECT_EQ(loose.last_move(), -1);
  EXPECT_DOUBLE_EQ(loose.gamma_hi(), 0.98);
}

TEST(AdvantageMoments, StandardErrorOfAWeightedDifference) {
  AdvantageMoments m;
  m.add(std::vector<float>{1, 2, 3}, std::vector<float>{2, 2, 5});
  // w_lo 1, w_hi 0.5: differences 0, 1, 0.5 -> mean 0.5, var 0.25, se sqrt(0.25 / 3)
  EXPECT_NEAR(m.se_of_difference(1.0, 0.5), std::sqrt(0.25 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.mean_lo(), 2.0);
  EXPECT_DOUBLE_EQ(m.mean_hi(), 3.0);
  AdvantageMoments one;
  one.add(1.0, 2.0);
  EXPECT_EQ(one.se_of_difference(), 0.0);
}

TEST(Controllers, StateRoundTripContinuesIdentically) {
  for (const char* kind : {"fixed", "progressive", "adaptive"}) {
    DiscountConfig config;
    config.kind = kind;
    config.epoch_steps = 10;
    auto a = make_controller(config);
    auto b = make_controller(config);
    for (int k = 1; k <= 5; ++k) a->observe(stats(k % 2, 1, 1.0 + k, 10 * k));
    b->load_state(a->state());
    for (int k = 6; k <= 12; ++k) {
      a->observe(stats(k % 3, 1, 1.0 / k, 10 * k));
      b->observe(stats(k % 3, 1, 1.0 / k, 10 * k));
      ASSERT_EQ(a->gamma(), b->gamma()) << kind;
      ASSERT_EQ(a->log_values(), b->log_values()) << kind;
    }
  }
}

// discount.step = 0 measures without adapting (issue 34, part 3): the probes keep measuring,
// `moved` records the rule's decision, and neither discount ever moves or meets the other.
TEST(AdaptiveController, StepZeroMeasuresAndDecidesButNeverMoves) {
  DiscountConfig c = adaptive(0, 1, 0.0);
  c.gamma_lo = 0.5;
  c.gamma_hi = 0.85;
  c.step = 0.0;
  const auto s = make_controller(c);
  const std::vector<std::pair<double, double>> advantages = {{1, 2}, {3, 1}, {1, 1}, {0, 5}};
  const std::vector<double> decisions = {1, -1, 0, 1};  // raise, lower, none, raise
  for (int repeat = 0; repeat < 50; ++repeat)
    for (size_t k = 0; k < advantages.size(); ++k) {
      s->observe(stats(advantages[k].first, advantages[k].second, 1.0 + k));
      std::map<std::string, double> logged;
      for (const auto& [key, value] : s->log_values()) logged[key] = value;
      EXPECT_EQ(logged["moved"], decisions[k]);
      EXPECT_EQ(logged["gamma"], 0.5);
      EXPECT_EQ(logged["gamma_hi"], 0.85);
    }
  EXPECT_FALSE(s->frozen());
  EXPECT_EQ(s->measured(), (std::vector<double>{0.5, 0.85}));  // still measuring
  c.step = -0.01;
  EXPECT_THROW(make_controller(c), UsageError);
}

TEST(Controllers, BadConfigNamesTheField) {
  DiscountConfig config;
  config.kind = "adaptve";
  EXPECT_THROW(make_controller(config), UsageError);
  config.kind = "fixed";
  config.gamma = 1.0;
  try {
    make_controller(config);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "discount.gamma = 1 is invalid: expected a discount in [0, 1)");
  }
  config = adaptive(0, 1, 0.0, "own");
  try {
    make_controller(config);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "discount.critic = 'own' is invalid: expected separate or shared");
  }
  EXPECT_THROW(make_controller(adaptive(-1, 1, 0.0)), UsageError);
  EXPECT_THROW(make_controller(adaptive(0, 0, 0.0)), UsageError);
  EXPECT_THROW(make_controller(adaptive(0, 1, -0.5)), UsageError);
}

}  // namespace
}  // namespace gammarl::discount

namespace gammarl::discount {
namespace {

DiscountConfig bandit(int64_t arms, double epsilon, double beta, int64_t window = 160) {
  DiscountConfig c;
  c.kind = "bandit";
  c.bandit_arms = arms;
  c.bandit_epsilon = epsilon;
  c.bandit_beta = beta;
  c.bandit_window = window;
  return c;
}

// A measurement of `episodes` episodes with mean return `mean`.
Measurement returns(double mean, int64_t episodes = 2) {
  Measurement m;
  m.episodes = episodes;
  m.episode_return_sum = mean * static_cast<double>(episodes);
  return m;
}

// Horizons 1/(1 - g) from 2 to 200 in equal ratios: 2 x 100^(k/6).
TEST(BanditController, ArmsAreEvenInTheHorizonsLogarithm) {
  const std::vector<double> arms = bandit_arms(0.5, 0.995, 7);
  ASSERT_EQ(arms.size(), 7u);
  EXPECT_EQ(arms.front(), 0.5);
  EXPECT_EQ(arms.back(), 0.995);
  for (size_t k = 0; k < arms.size(); ++k)
    EXPECT_NEAR(1.0 / (1.0 - arms[k]), 2.0 * std::pow(100.0, static_cast<double>(k) / 6.0),
                1e-9 * (1.0 / (1.0 - arms[k])));
  BanditController b(bandit(7, 0.5, 1.0), 1);
  EXPECT_EQ(b.critics(), Critics::agent_heads);
  EXPECT_EQ(b.measured(), arms);  // one value head per arm
  EXPECT_EQ(critic_layout(b).heads, 7);
  EXPECT_EQ(critic_layout(b).probes, 0);
}

TEST(BanditController, PlaysEveryArmOnceThenKeepsAnArmUntilAnEpisodeEnds) {
  BanditController b(bandit(3, 0.0, 1.0), 1);
  EXPECT_EQ(b.arm(), 0);
  EXPECT_EQ(b.learning_head(), 0);
  b.observe(returns(1.0, 0));  // no episode ended: nothing recorded, the arm plays on
  EXPECT_EQ(b.arm(), 0);
  b.observe(returns(1.0));
  EXPECT_EQ(b.arm(), 1);
  EXPECT_EQ(b.gamma(), b.arms()[1]);
  b.observe(returns(2.0));
  EXPECT_EQ(b.arm(), 2);
}

// epsilon 0: the UCB rule alone. Rewards scaled to [0, 1] by the window's range.
// After 10, 0, 5 (arms 0, 1, 2): scores 1 + sqrt(ln 3), 0 + sqrt(ln 3), 0.5 + sqrt(ln 3): arm 0.
// Arm 0 gets 10: 1 + sqrt(ln 4 / 2) = 1.83, sqrt(ln 4) = 1.18, 0.5 + 1.18 = 1.68: arm 0.
// Arm 0 gets 0: (1 + 1 + 0)/3 + sqrt(ln 5 / 3) = 1.40, 1.27, 0.5 + 1.27 = 1.77: arm 2.
TEST(BanditController, UpperConfidenceBoundByHand) {
  BanditController b(bandit(3, 0.0, 1.0), 1);
  for (double r : {10.0, 0.0, 5.0}) b.observe(returns(r));
  EXPECT_EQ(b.arm(), 0);
  b.observe(returns(10.0));
  EXPECT_EQ(b.arm(), 0);
  b.observe(returns(0.0));
  EXPECT_EQ(b.arm(), 2);
  // beta 0: greedy on the window means.
  BanditController greedy(bandit(3, 0.0, 0.0), 1);
  for (double r : {1.0, 3.0, 2.0}) greedy.observe(returns(r));
  EXPECT_EQ(greedy.arm(), 1);
}

TEST(BanditController, TheWindowForgetsOldPlays) {
  // Window 3, greedy: arms 0, 1, 2 return 0, 9, 1, so arm 1 is chosen; it then returns 0 and
  // arm 0's play leaves the window, so arm 0, absent from it, is played first.
  BanditController b(bandit(3, 0.0, 0.0, 3), 1);
  for (double r : {0.0, 9.0, 1.0}) b.observe(returns(r));  // arms 0, 1, 2
  EXPECT_EQ(b.arm(), 1);
  b.observe(returns(0.0));  // arm 1 now 0: window (arm 1: 9, arm 2: 1, arm 1: 0)
  EXPECT_EQ(b.arm(), 0);    // arm 0 has left the window: played first
}

TEST(BanditController, StateRoundTripContinuesIdentically) {
  BanditController a(bandit(5, 0.5, 1.0, 8), 3), b(bandit(5, 0.5, 1.0, 8), 99);
  for (int k = 0; k < 20; ++k) a.observe(returns(std::sin(k)));
  b.load_state(a.state());
  for (int k = 20; k < 60; ++k) {
    a.observe(returns(std::cos(k)));
    b.observe(returns(std::cos(k)));
    ASSERT_EQ(a.arm(), b.arm()) << k;
    const auto x = a.log_values(), y = b.log_values();
    ASSERT_EQ(x.size(), y.size());
    for (size_t i = 0; i < x.size(); ++i)  // NaN (no play of the arm in the window) on both
      ASSERT_TRUE(x[i] == y[i] || (std::isnan(x[i].second) && std::isnan(y[i].second))) << k;
  }
  // Exploration draws: over 200 plays with epsilon 0.5, several arms are chosen.
  std::set<int64_t> chosen;
  for (int k = 0; k < 200; ++k) {
    a.observe(returns(1.0));
    chosen.insert(a.arm());
  }
  EXPECT_GE(chosen.size(), 4u);
}

TEST(BanditController, BadArmsAreRefusedByName) {
  DiscountConfig c = bandit(3, 0.5, 1.0);
  c.bandit_lo = 0.99;
  c.bandit_hi = 0.9;
  try {
    make_controller(c);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "discount.bandit_lo");
  }
}

// --- The meta-gradient controller ---

DiscountConfig meta(double lr = 0.1) {
  DiscountConfig c;
  c.kind = "meta";
  c.meta_lr = lr;
  return c;
}

Measurement meta_gradient(double g) {
  Measurement m;
  m.meta_gradient = g;
  return m;
}

// gamma = sigmoid(eta); eta ascends dJ'/dgamma gamma (1 - gamma) by Adam: the first step of
// Adam is lr times the gradient's sign (m_hat / sqrt(v_hat) = g / |g|).
TEST(MetaGradientController, AdamOnTheLogitByHand) {
  MetaGradientController c(meta(0.1));
  EXPECT_NEAR(c.gamma(), 0.95, 1e-12);
  EXPECT_EQ(c.measured(), std::vector<double>{0.995});  // its critic's reference discount
  EXPECT_TRUE(c.wants_meta_gradient());
  EXPECT_EQ(c.critics(), Critics::probes);
  EXPECT_EQ(critic_layout(c).probes, 1);
  c.observe(Measurement{});  // none measured yet (the first update): nothing moves
  EXPECT_NEAR(c.eta(), logit(0.95), 1e-12);
  c.observe(meta_gradient(-3.0));
  EXPECT_NEAR(c.eta(), logit(0.95) - 0.1, 1e-7);
  // Second step, gradient +1 at the new gamma: m = 0.9 m1 + 0.1 g2, v likewise, corrected.
  const double g1 = -3.0 * 0.95 * 0.05, gamma = 1.0 / (1.0 + std::exp(-c.eta()));
  const double g2 = 1.0 * gamma * (1 - gamma);
  const double m = (0.9 * 0.1 * g1 + 0.1 * g2) / (1 - 0.81);
  const double v = (0.999 * 0.001 * g1 * g1 + 0.001 * g2 * g2) / (1 - 0.999 * 0.999);
  const double eta = c.eta() + 0.1 * m / (std::sqrt(v) + 1e-8);
  c.observe(meta_gradient(1.0));
  EXPECT_NEAR(c.eta(), eta, 1e-9);
  EXPECT_EQ(c.log_values()[1].first, "meta_gradient");
  EXPECT_EQ(c.log_values()[1].second, 1.0);
}

TEST(MetaGradientController, StaysWithinItsBoundsAndResumesExactly) {
  DiscountConfig cfg = meta(1.0);
  cfg.meta_lo = 0.9;
  cfg.meta_hi = 0.99;
  MetaGradientController a(cfg), b(cfg);
  for (int k = 0; k < 50; ++k) a.observe(meta_gradient(1.0));
  EXPECT_NEAR(a.gamma(), 0.99, 1e-12);
  for (int k = 0; k < 100; ++k) a.observe(meta_gradient(-1.0));
  EXPECT_NEAR(a.gamma(), 0.9, 1e-12);
  b.load_state(a.state());
  for (int k = 0; k < 30; ++k) {
    a.observe(meta_gradient(std::sin(k)));
    b.observe(meta_gradient(std::sin(k)));
    ASSERT_EQ(a.gamma(), b.gamma()) << k;
  }
  cfg.meta_gamma0 = 0.5;  // outside [meta_lo, meta_hi]
  try {
    make_controller(cfg);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "discount.meta_gamma0");
  }
}

// --- Population-based training's rule ---

TEST(Population, MembersStartEvenlyInTheHorizonsLogarithm) {
  PopulationConfig c;  // 4 members over [0.5, 0.995]: horizons 2, 2 100^(1/3), 2 100^(2/3), 200
  const std::vector<double> g = initial_gammas(c);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g.front(), 0.5);
  EXPECT_EQ(g.back(), 0.995);
  EXPECT_NEAR(1.0 / (1.0 - g[1]), 2.0 * std::cbrt(100.0), 1e-9);
}

// 1 - gamma times or divided by f ~ U[lo, hi]: the same two draws by hand.
TEST(Population, PerturbMovesOneMinusGammaByTheFactorAndClamps) {
  PopulationConfig c;
  Rng a(3), b(3);
  for (int k = 0; k < 50; ++k) {
    const double gamma = 0.9;
    const double got = perturb(gamma, c, a);
    const double f = b.uniform(1.1, 1.2);
    const bool up = b.uniform() < 0.5;
    EXPECT_DOUBLE_EQ(got, 1.0 - (up ? 0.1 / f : 0.1 * f)) << k;
  }
  Rng r(1);
  for (int k = 0; k < 20; ++k) {
    EXPECT_LE(perturb(0.995, c, r), 0.995);  // clamped at gamma_hi
    EXPECT_GE(perturb(0.5, c, r), 0.5);      // and at gamma_lo
  }
}

// 8 members, quantile 0.25: the 2 lowest scores copy among the 2 highest.
TEST(Population, TheBottomQuantileCopiesTheTop) {
  PopulationConfig c;
  c.members = 8;
  const std::vector<double> scores{5, 1, 7, 3, 9, 0, 4, 6};  // top: 4 (9), 2 (7); bottom: 5 (0), 1 (1)
  const std::vector<double> gammas{0.5, 0.6, 0.7, 0.8, 0.9, 0.91, 0.92, 0.93};
  std::set<int64_t> sources;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng(seed);
    const std::vector<Exploit> e = exploit_round(scores, gammas, c, rng);
    ASSERT_EQ(e.size(), 2u);
    EXPECT_EQ(e[0].member, 5);
    EXPECT_EQ(e[1].member, 1);
    for (const Exploit& x : e) {
      EXPECT_TRUE(x.source == 4 || x.source == 2);
      const double rest = 1.0 - gammas[static_cast<size_t>(x.source)];
      const double ratio = std::max((1.0 - x.gamma) / rest, rest / (1.0 - x.gamma));
      EXPECT_TRUE(ratio >= 1.1 - 1e-12 && ratio <= 1.2 + 1e-12) << ratio;
      sources.insert(x.source);
    }
  }
  EXPECT_EQ(sources.size(), 2u);  // both top members are drawn
  PopulationConfig two;
  two.members = 2;  // floor(0.25 x 2) = 0: still one copy
  Rng rng(1);
  const auto e = exploit_round({1.0, 2.0}, {0.6, 0.9}, two, rng);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].member, 0);
  EXPECT_EQ(e[0].source, 1);
}

TEST(Population, BadSettingsAreRefusedByName) {
  PopulationConfig c;
  c.factor_lo = 1.3;
  try {
    validate(c);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "pbt.factor_lo");
  }
  c = PopulationConfig{};
  c.members = 1;
  try {
    validate(c);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "pbt.members");
  }
}

}  // namespace
}  // namespace gammarl::discount
