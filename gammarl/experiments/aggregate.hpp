#pragma once
// The statistics of the reports: means over seeds with 95% intervals, smoothing, final values,
// paired comparisons of two strategies seed by seed (difference, t-interval, one-sided tests
// and TOST, all at alpha = 0.05), and the aggregates across tasks of Agarwal et al. 2021 (IQM,
// probability of improvement, performance profiles, stratified-bootstrap intervals).
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace gammarl::experiments {

// The 0.975 quantile of Student's t with `dof` degrees of freedom (dof >= 1; 1.96 beyond 30).
double t_quantile_975(int64_t dof);

// The 0.95 quantile of Student's t (dof >= 1; 1.645 beyond 30): the one-sided 5% critical
// value of each of TOST's two tests, i.e. the half-width factor of a 90% two-sided interval.
double t_quantile_95(int64_t dof);

struct MeanInterval {
  int64_t n = 0;
  double mean = 0, std = 0;  // std: the sample standard deviation (n - 1); 0 for n = 1
  double lo = 0, hi = 0;     // mean -+ t(n-1) std / sqrt(n); both the mean for n = 1
};
MeanInterval mean_interval(std::span<const double> values);

// Trailing moving average: out[i] = mean(values[max(0, i - window + 1) .. i]).
std::vector<double> moving_average(std::span<const double> values, int64_t window);

// Mean of the last max(1, round(fraction x n)) values (0 for none).
double final_value(std::span<const double> values, double fraction = 0.1);

inline constexpr double kNoInterval = std::numeric_limits<double>::quiet_NaN();

// The differences strategy[i] - reference[i] of paired values (index i: the same seed, so the
// same environment seeds on both sides), their mean, sample std and t-intervals.
struct PairedDifference {
  int64_t n = 0;
  double mean = 0, std = 0;  // of the differences; std 0 for n < 2
  // mean -+ t(n-1) std / sqrt(n) with t_quantile_975 (95%) and t_quantile_95 (90%); NaN for
  // n < 2: one pair says nothing about the spread, so no interval and no test.
  double lo95 = kNoInterval, hi95 = kNoInterval, lo90 = kNoInterval, hi90 = kNoInterval;
};
// Throws std::invalid_argument when the two lists differ in length.
PairedDifference paired_difference(std::span<const double> strategy,
                                   std::span<const double> reference);

// The equivalence margin: fraction x |reference mean| (a fraction of the best fixed gamma's
// mean final performance, so the margin has the metric's unit).
double equivalence_margin(double reference_mean, double fraction);

// Every test at the same alpha = 0.05, one-sided, from the 90% interval (issue 34: "better"
// took the 95% interval, so "equivalent" and "differs" were decided at different levels).
struct PairedVerdict {
  // TOST (Schuirmann 1987): both one-sided tests reject "difference <= -margin" and
  // "difference >= +margin", which is the 90% interval lying inside (-margin, +margin).
  bool equivalent = false;
  bool better = false;        // difference > 0: the 90% interval lies above 0
  bool worse = false;         // difference < 0: the 90% interval lies below 0
  bool non_inferior = false;  // difference > -margin: the 90% interval's lower end above it
  bool inferior = false;      // difference < -margin: the 90% interval's upper end below it
};
PairedVerdict paired_verdict(const PairedDifference& difference, double margin);

// "equivalent" or "not shown equivalent", followed by ", better" or ", worse" when the
// difference is shown above or below 0 (both can hold: a small difference, still not 0).
std::string verdict_words(const PairedVerdict& verdict);

// --- Across tasks: Agarwal et al., NeurIPS 2021, "Deep RL at the Edge of the Statistical
// Precipice" (the rliable library). One copy, here: `gammarl report` writes them, and the
// scripts read its aggregate.csv / profile.csv instead of computing them again.

// (value - worst) / (best - worst): 0 = the worst fixed gamma's mean final on the task, 1 = the
// best's; NaN when the two are equal.
double normalised_score(double value, double worst, double best);

// The mean of what is left after dropping floor(n / 4) values from each end of the sorted
// list (scipy.stats.trim_mean(x, 0.25), as rliable computes it); NaN for no values.
double interquartile_mean(std::span<const double> values);

// One strategy's scores: one list per task (its runs' normalised scores on that task).
using ScoresByTask = std::vector<std::vector<double>>;

// The IQM of every run of every task, pooled.
double pooled_iqm(const ScoresByTask& scores);

// P(X > Y): per task, the Mann-Whitney U over n_x n_y (a tie counts 1/2), averaged over the
// tasks. x and y hold the same tasks in the same order.
double probability_of_improvement(const ScoresByTask& x, const ScoresByTask& y);

// The performance profile at tau: the fraction of all runs, pooled, whose score is above tau.
double profile_fraction(const ScoresByTask& scores, double tau);

inline constexpr int64_t kBootstrapResamples = 2000;  // RL Zoo's count; rliable's default 50 000
inline constexpr uint64_t kBootstrapSeed = 2021;      // fixed: the same data, the same interval

struct BootstrapEstimate {
  double estimate = kNoInterval;              // the statistic on the data
  double lo = kNoInterval, hi = kNoInterval;  // 2.5% and 97.5% percentiles of the resamples
};

// A statistic of one or more strategies' scores with its 95% percentile interval by stratified
// bootstrap: each resample redraws, for every strategy and task separately, as many runs as it
// has there, with replacement (runs never move between tasks). std::mt19937_64 from `seed`, an
// index is a draw modulo n, so every platform draws the same resamples.
BootstrapEstimate stratified_bootstrap(
    const std::vector<ScoresByTask>& groups,
    const std::function<double(const std::vector<ScoresByTask>&)>& statistic,
    int64_t resamples = kBootstrapResamples, uint64_t seed = kBootstrapSeed);

}  // namespace gammarl::experiments
