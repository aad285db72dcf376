#include "gammarl/experiments/aggregate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gammarl::experiments {
namespace {

TEST(Aggregate, MeanAndIntervalByHand) {
  // {1, 2, 3, 4}: mean 2.5, sample std sqrt(5/3) = 1.2910, t(3) = 3.182,
  // half-width 3.182 x 1.2910 / 2 = 2.0540.
  const std::vector<double> v{1, 2, 3, 4};
  const MeanInterval m = mean_interval(v);
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std, 1.290994, 1e-6);
  EXPECT_NEAR(m.lo, 2.5 - 2.053972, 1e-5);
  EXPECT_NEAR(m.hi, 2.5 + 2.053972, 1e-5);
  const MeanInterval one = mean_interval(std::vector<double>{5});
  EXPECT_DOUBLE_EQ(one.mean, 5);
  EXPECT_DOUBLE_EQ(one.lo, 5);
  EXPECT_DOUBLE_EQ(one.hi, 5);
  EXPECT_EQ(mean_interval(std::vector<double>{}).n, 0);
}

TEST(Aggregate, StudentQuantiles) {
  EXPECT_DOUBLE_EQ(t_quantile_975(1), 12.706);
  EXPECT_DOUBLE_EQ(t_quantile_975(4), 2.776);
  EXPECT_DOUBLE_EQ(t_quantile_975(30), 2.042);
  EXPECT_DOUBLE_EQ(t_quantile_975(100), 1.96);
  EXPECT_THROW(t_quantile_975(0), std::invalid_argument);
}

TEST(Aggregate, OneSidedStudentQuantiles) {
  EXPECT_DOUBLE_EQ(t_quantile_95(1), 6.314);
  EXPECT_DOUBLE_EQ(t_quantile_95(4), 2.132);
  EXPECT_DOUBLE_EQ(t_quantile_95(10), 1.812);
  EXPECT_DOUBLE_EQ(t_quantile_95(30), 1.697);
  EXPECT_DOUBLE_EQ(t_quantile_95(31), 1.645);
  EXPECT_THROW(t_quantile_95(0), std::invalid_argument);
  // One-sided 0.95 is below two-sided 0.975 at every dof (a table typo would break this).
  for (int64_t dof = 1; dof <= 40; ++dof) EXPECT_LT(t_quantile_95(dof), t_quantile_975(dof)) << dof;
  for (int64_t dof = 2; dof <= 31; ++dof) EXPECT_LE(t_quantile_95(dof), t_quantile_95(dof - 1));
}

// Five seeds, differences {0.2, -0.1, 0.1, 0.0, 0.3}: mean 0.1, sample std sqrt(0.1 / 4) =
// 0.158114, standard error 0.070711; 95%: 0.1 -+ 2.776 x 0.070711 = [-0.096293, 0.296293];
// 90%: 0.1 -+ 2.132 x 0.070711 = [-0.050755, 0.250755].
const std::vector<double> kReference{10, 12, 11, 13, 9};
const std::vector<double> kClose{10.2, 11.9, 11.1, 13.0, 9.3};

TEST(Aggregate, PairedDifferenceByHand) {
  const PairedDifference d = paired_difference(kClose, kReference);
  EXPECT_EQ(d.n, 5);
  EXPECT_NEAR(d.mean, 0.1, 1e-12);
  EXPECT_NEAR(d.std, 0.158114, 1e-6);
  EXPECT_NEAR(d.lo95, -0.096293, 1e-6);
  EXPECT_NEAR(d.hi95, 0.296293, 1e-6);
  EXPECT_NEAR(d.lo90, -0.050755, 1e-6);
  EXPECT_NEAR(d.hi90, 0.250755, 1e-6);
  // Paired, not two independent samples: the seeds' spread (10..13) cancels out; unpaired,
  // the 95% intervals of the two means would overlap almost completely.
  EXPECT_LT(d.hi95 - d.lo95, 0.4);
  EXPECT_THROW(paired_difference(kClose, std::vector<double>{1, 2}), std::invalid_argument);
  // One pair: a mean but no spread, so no interval and nothing shown.
  const PairedDifference one = paired_difference(std::vector<double>{2}, std::vector<double>{1});
  EXPECT_EQ(one.n, 1);
  EXPECT_DOUBLE_EQ(one.mean, 1);
  EXPECT_TRUE(std::isnan(one.lo95) && std::isnan(one.hi90));
  const PairedVerdict none = paired_verdict(one, 100);
  EXPECT_FALSE(none.equivalent || none.better || none.worse);
  EXPECT_EQ(paired_difference(std::vector<double>{}, std::vector<double>{}).n, 0);
}

TEST(Aggregate, MarginIsAFractionOfTheReferenceMagnitude) {
  EXPECT_DOUBLE_EQ(equivalence_margin(11, 0.1), 1.1);
  EXPECT_DOUBLE_EQ(equivalence_margin(-2.7, 0.1), 0.27);
  EXPECT_DOUBLE_EQ(equivalence_margin(2.7, 0.05), 0.135);
}

TEST(Aggregate, TostEquivalentAndNot) {
  const PairedDifference d = paired_difference(kClose, kReference);
  // Margin 1.1 (10% of 11): the 90% interval [-0.05, 0.25] is well inside; 0 is in the 95%
  // interval, so neither better nor worse.
  const PairedVerdict wide = paired_verdict(d, equivalence_margin(11, 0.1));
  EXPECT_TRUE(wide.equivalent);
  EXPECT_FALSE(wide.better || wide.worse);
  EXPECT_EQ(verdict_words(wide), "equivalent");
  // hi90 = 0.2508 < 0.27 < hi95 = 0.2963: equivalent with the 0.95 quantile (TOST at alpha =
  // 0.05); a 95% interval (the 0.975 quantile) would wrongly say not shown.
  EXPECT_TRUE(paired_verdict(d, 0.27).equivalent);
  // 1.645 x se + 0.1 = 0.2163 < 0.23 < hi90: the normal quantile would wrongly say equivalent
  // with 5 seeds; Student's t does not.
  EXPECT_FALSE(paired_verdict(d, 0.23).equivalent);
  EXPECT_EQ(verdict_words(paired_verdict(d, 0.23)), "not shown equivalent");
  // The mirror image (reference minus strategy) binds on the lower side: [-0.2508, 0.0508].
  const PairedDifference mirror = paired_difference(kReference, kClose);
  EXPECT_TRUE(paired_verdict(mirror, 0.27).equivalent);
  EXPECT_FALSE(paired_verdict(mirror, 0.23).equivalent);
}

TEST(Aggregate, TostBetterAndWorse) {
  // Differences {1.0, 1.2, 0.8, 1.1, 0.9}: mean 1, same spread as above; 95% [0.8037, 1.1963],
  // 90% [0.8492, 1.1508].
  std::vector<double> higher(kReference), lower(kReference);
  const std::vector<double> gap{1.0, 1.2, 0.8, 1.1, 0.9};
  for (size_t i = 0; i < gap.size(); ++i) {
    higher[i] += gap[i];
    lower[i] -= gap[i];
  }
  const PairedDifference up = paired_difference(higher, kReference);
  EXPECT_NEAR(up.lo95, 0.803707, 1e-6);
  EXPECT_NEAR(up.hi90, 1.150755, 1e-6);
  const PairedVerdict better = paired_verdict(up, equivalence_margin(11, 0.1));  // 1.1 < hi90
  EXPECT_TRUE(better.better);
  EXPECT_FALSE(better.worse || better.equivalent);
  EXPECT_EQ(verdict_words(better), "not shown equivalent, better");
  // A wider margin (2.0): equivalent, yet still clearly above 0.
  EXPECT_EQ(verdict_words(paired_verdict(up, 2.0)), "equivalent, better");

  const PairedDifference down = paired_difference(lower, kReference);
  EXPECT_NEAR(down.hi95, -0.803707, 1e-6);
  const PairedVerdict worse = paired_verdict(down, equivalence_margin(11, 0.1));
  EXPECT_TRUE(worse.worse);
  EXPECT_FALSE(worse.better || worse.equivalent);
  EXPECT_EQ(verdict_words(worse), "not shown equivalent, worse");
  // The sign matters: reference minus strategy is the mirror image.
  EXPECT_TRUE(paired_verdict(paired_difference(kReference, lower), 1.1).better);
}

TEST(Aggregate, TrailingMovingAverageByHand) {
  const std::vector<double> v{1, 2, 3, 4, 5};
  EXPECT_EQ(moving_average(v, 1), v);
  EXPECT_EQ(moving_average(v, 2), (std::vector<double>{1, 1.5, 2.5, 3.5, 4.5}));
  EXPECT_EQ(moving_average(v, 3), (std::vector<double>{1, 1.5, 2, 3, 4}));
  EXPECT_EQ(moving_average(v, 10), (std::vector<double>{1, 1.5, 2, 2.5, 3}));
  EXPECT_THROW(moving_average(v, 0), std::invalid_argument);
}

TEST(Aggregate, FinalValueIsTheMeanOfTheLastTenth) {
  std::vector<double> v;
  for (int i = 1; i <= 10; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(final_value(v, 0.1), 10);
  EXPECT_DOUBLE_EQ(final_value(v, 0.3), 9);
  EXPECT_DOUBLE_EQ(final_value(std::vector<double>{1, 2, 3}, 0.1), 3);  // at least one value
  EXPECT_DOUBLE_EQ(final_value(std::vector<double>{}, 0.1), 0);
}

// Issue 34: "better" / "worse" at the level of TOST's tests (one-sided, alpha = 0.05, the 90%
// interval), and non-inferiority for "at or above". D = {-1, 3, 0, 4, -1, 3, 0, 4, -2, 2} + 0.3:
// mean 1.5, se 0.711805; 90% [0.1953, 2.8047] (t 1.833), 95% [-0.1101, 3.1101] (t 2.262).
TEST(Aggregate, BetterIsOneSidedAtTheLevelOfTost) {
  const std::vector<double> d{-1, 3, 0, 4, -1, 3, 0, 4, -2, 2};
  std::vector<double> reference(d.size(), 5.0), up(d.size()), down(d.size()), near(d.size());
  for (size_t i = 0; i < d.size(); ++i) {
    up[i] = 5.0 + d[i] + 0.3;
    near[i] = 5.0 + d[i];        // mean 1.2: 90% [-0.1047, 2.5047]
    down[i] = 5.0 + d[i] - 3.5;  // mean -2.3: 90% [-3.6047, -0.9953]
  }
  const PairedDifference diff = paired_difference(up, reference);
  EXPECT_NEAR(diff.lo90, 0.195262, 1e-5);
  EXPECT_NEAR(diff.lo95, -0.110103, 1e-5);
  // The old rule (the 95% interval above 0) said not better; one-sided at 0.05 it is.
  EXPECT_TRUE(paired_verdict(diff, 0.5).better);
  EXPECT_EQ(verdict_words(paired_verdict(diff, 0.5)), "not shown equivalent, better");
  EXPECT_TRUE(paired_verdict(paired_difference(reference, up), 0.5).worse);
  // Non-inferiority with margin 0.5: far better passes (TOST would not: 2.5 > 0.5).
  const PairedVerdict n = paired_verdict(paired_difference(near, reference), 0.5);
  EXPECT_TRUE(n.non_inferior);
  EXPECT_FALSE(n.equivalent || n.better || n.inferior);
  const PairedVerdict w = paired_verdict(paired_difference(down, reference), 0.5);
  EXPECT_TRUE(w.inferior && w.worse);
  EXPECT_FALSE(w.non_inferior);
  // One pair: no interval, nothing shown.
  const PairedVerdict one =
      paired_verdict(paired_difference(std::vector<double>{9}, std::vector<double>{1}), 0.5);
  EXPECT_FALSE(one.better || one.non_inferior || one.inferior || one.equivalent);
}

TEST(Aggregate, NormalisedScoreAndInterquartileMeanByHand) {
  EXPECT_DOUBLE_EQ(normalised_score(3, 1, 5), 0.5);
  EXPECT_DOUBLE_EQ(normalised_score(1, 1, 5), 0);
  EXPECT_DOUBLE_EQ(normalised_score(6, 1, 5), 1.25);
  EXPECT_TRUE(std::isnan(normalised_score(3, 2, 2)));
  // n = 8: floor(8 / 4) = 2 dropped at each end of {1, 2, 3, 4, 5, 6, 7, 100}: mean(3..6).
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{100, 2, 7, 4, 1, 6, 3, 5}), 4.5);
  // n = 5: 1 dropped at each end: mean(2, 3, 4); n = 3: none dropped.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{5, 1, 4, 2, 3}), 3);
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{0, 0, 9}), 3);
  EXPECT_TRUE(std::isnan(interquartile_mean(std::vector<double>{})));
  EXPECT_DOUBLE_EQ(pooled_iqm({{1, 100}, {2, 3, 4, 5, 6, 7}}), 4.5);
}

TEST(Aggregate, ProbabilityOfImprovementAndProfileByHand) {
  // Task 1: x {1, 3} against y {2, 2}: 3 > 2 twice of 4 pairs = 0.5. Task 2: x {5} against
  // y {5, 4}: a tie (1/2) and a win, 1.5 of 2 = 0.75. Mean over tasks: 0.625.
  const ScoresByTask x{{1, 3}, {5}}, y{{2, 2}, {5, 4}};
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y), 0.625);
  EXPECT_DOUBLE_EQ(probability_of_improvement(y, x), 0.375);
  EXPECT_THROW(probability_of_improvement(x, ScoresByTask{{1}}), std::invalid_argument);
  // Pooled runs {0.2, 0.8, 1.0, 0.5, 0.6}: above 0.55: 3 of 5; above 0.5 (strictly): 3.
  const ScoresByTask s{{0.2, 0.8}, {1.0, 0.5, 0.6}};
  EXPECT_DOUBLE_EQ(profile_fraction(s, 0.55), 0.6);
  EXPECT_DOUBLE_EQ(profile_fraction(s, 0.5), 0.6);
  EXPECT_DOUBLE_EQ(profile_fraction(s, -1), 1);
}

TEST(Aggregate, StratifiedBootstrapResamplesWithinEachTask) {
  // Task 1 all 0, task 2 all 1, four runs each: every stratified resample keeps four of each,
  // so the pooled IQM is 0.5 in every resample (one that mixed the tasks would vary).
  const ScoresByTask split{{0, 0, 0, 0}, {1, 1, 1, 1}};
  const auto iqm = [](const std::vector<ScoresByTask>& g) { return pooled_iqm(g[0]); };
  const BootstrapEstimate e = stratified_bootstrap({split}, iqm);
  EXPECT_DOUBLE_EQ(e.estimate, 0.5);
  EXPECT_DOUBLE_EQ(e.lo, 0.5);
  EXPECT_DOUBLE_EQ(e.hi, 0.5);
  // Spread within the tasks: an interval around the estimate, the same for the same seed.
  const ScoresByTask spread{{0.1, 0.4, 0.2, 0.9, 0.5}, {0.7, 1.2, 0.3, 0.8}};
  const BootstrapEstimate a = stratified_bootstrap({spread}, iqm, 2000, 7);
  const BootstrapEstimate b = stratified_bootstrap({spread}, iqm, 2000, 7);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_LT(a.lo, a.estimate);
  EXPECT_GT(a.hi, a.estimate);
  EXPECT_GE(a.lo, 0.1);
  EXPECT_LE(a.hi, 1.2);
  // Two groups resampled separately: P(x > y) with x always above y stays 1.
  const BootstrapEstimate p = stratified_bootstrap(
      {ScoresByTask{{2, 3}}, ScoresByTask{{0, 1}}},
      [](const std::vector<ScoresByTask>& g) { return probability_of_improvement(g[0], g[1]); });
  EXPECT_DOUBLE_EQ(p.lo, 1);
  EXPECT_THROW(stratified_bootstrap({split}, iqm, 0), std::invalid_argument);
}

}  // namespace
}  // namespace gammarl::experiments
