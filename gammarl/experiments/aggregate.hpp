#pragma once
// The statistics of the reports: means over seeds with 95% intervals, smoothing, final values,
// and paired comparisons of two strategies seed by seed (difference, t-interval, TOST).
#include <cstdint>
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

struct PairedVerdict {
  // TOST (Schuirmann 1987) at alpha = 0.05: both one-sided tests reject "difference <= -margin"
  // and "difference >= +margin", which is the 90% interval lying inside (-margin, +margin).
  bool equivalent = false;
  bool better = false;  // the 95% interval lies above 0
  bool worse = false;   // the 95% interval lies below 0
};
PairedVerdict paired_verdict(const PairedDifference& difference, double margin);

// "equivalent" or "not shown equivalent", followed by ", better" or ", worse" when the 95%
// interval excludes 0 (both can hold: a small difference that is still clearly not 0).
std::string verdict_words(const PairedVerdict& verdict);

}  // namespace gammarl::experiments
