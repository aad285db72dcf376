#include "gammarl/experiments/aggregate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

namespace gammarl::experiments {

double t_quantile_975(int64_t dof) {
  static constexpr std::array<double, 30> kTable = {
      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) throw std::invalid_argument("t_quantile_975: needs at least one degree of freedom");
  return dof <= 30 ? kTable[static_cast<size_t>(dof - 1)] : 1.96;
}

double t_quantile_95(int64_t dof) {
  static constexpr std::array<double, 30> kTable = {
      6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812,
      1.796, 1.782, 1.771, 1.761, 1.753, 1.746, 1.740, 1.734, 1.729, 1.725,
      1.721, 1.717, 1.714, 1.711, 1.708, 1.706, 1.703, 1.701, 1.699, 1.697};
  if (dof < 1) throw std::invalid_argument("t_quantile_95: needs at least one degree of freedom");
  return dof <= 30 ? kTable[static_cast<size_t>(dof - 1)] : 1.645;
}

MeanInterval mean_interval(std::span<const double> values) {
  MeanInterval r;
  r.n = static_cast<int64_t>(values.size());
  if (r.n == 0) return r;
  for (double v : values) r.mean += v / static_cast<double>(r.n);
  if (r.n == 1) {
    r.lo = r.hi = r.mean;
    return r;
  }
  double ss = 0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.std = std::sqrt(ss / static_cast<double>(r.n - 1));
  const double half = t_quantile_975(r.n - 1) * r.std / std::sqrt(static_cast<double>(r.n));
  r.lo = r.mean - half;
  r.hi = r.mean + half;
  return r;
}

std::vector<double> moving_average(std::span<const double> values, int64_t window) {
  if (window < 1) throw std::invalid_argument("moving_average: window must be at least 1");
  std::vector<double> out(values.size());
  double sum = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    sum += values[i];
    if (i >= static_cast<size_t>(window)) sum -= values[i - static_cast<size_t>(window)];
    out[i] = sum / static_cast<double>(std::min<size_t>(i + 1, static_cast<size_t>(window)));
  }
  return out;
}

double final_value(std::span<const double> values, double fraction) {
  if (values.empty()) return 0.0;
  const auto n =
      static_cast<size_t>(std::max(1.0, std::round(fraction * static_cast<double>(values.size()))));
  double sum = 0;
  for (size_t i = values.size() - n; i < values.size(); ++i) sum += values[i];
  return sum / static_cast<double>(n);
}

PairedDifference paired_difference(std::span<const double> strategy,
                                   std::span<const double> reference) {
  if (strategy.size() != reference.size())
    throw std::invalid_argument("paired_difference: the two lists differ in length");
  PairedDifference d;
  d.n = static_cast<int64_t>(strategy.size());
  if (d.n == 0) return d;
  std::vector<double> differences(strategy.size());
  for (size_t i = 0; i < strategy.size(); ++i) differences[i] = strategy[i] - reference[i];
  const MeanInterval m = mean_interval(differences);
  d.mean = m.mean;
  d.std = m.std;
  if (d.n < 2) return d;
  const double standard_error = m.std / std::sqrt(static_cast<double>(d.n));
  const double half95 = t_quantile_975(d.n - 1) * standard_error;
  const double half90 = t_quantile_95(d.n - 1) * standard_error;
  d.lo95 = d.mean - half95;
  d.hi95 = d.mean + half95;
  d.lo90 = d.mean - half90;
  d.hi90 = d.mean + half90;
  return d;
}

double equivalence_margin(double reference_mean, double fraction) {
  return fraction * std::abs(reference_mean);
}

PairedVerdict paired_verdict(const PairedDifference& difference, double margin) {
  // NaN intervals (n < 2) fail every comparison: nothing is shown.
  PairedVerdict v;
  v.equivalent = difference.lo90 > -margin && difference.hi90 < margin;
  v.better = difference.lo90 > 0;
  v.worse = difference.hi90 < 0;
  v.non_inferior = difference.lo90 > -margin;
  v.inferior = difference.hi90 < -margin;
  return v;
}

std::string verdict_words(const PairedVerdict& verdict) {
  std::string words = verdict.equivalent ? "equivalent" : "not shown equivalent";
  if (verdict.better) words += ", better";
  if (verdict.worse) words += ", worse";
  return words;
}

double normalised_score(double value, double worst, double best) {
  if (!(best != worst)) return std::numeric_limits<double>::quiet_NaN();
  return (value - worst) / (best - worst);
}

double interquartile_mean(std::span<const double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const size_t cut = sorted.size() / 4;
  double sum = 0;
  for (size_t i = cut; i < sorted.size() - cut; ++i) sum += sorted[i];
  return sum / static_cast<double>(sorted.size() - 2 * cut);
}

double pooled_iqm(const ScoresByTask& scores) {
  std::vector<double> pooled;
  for (const auto& task : scores) pooled.insert(pooled.end(), task.begin(), task.end());
  return interquartile_mean(pooled);
}

double probability_of_improvement(const ScoresByTask& x, const ScoresByTask& y) {
  if (x.size() != y.size() || x.empty())
    throw std::invalid_argument("probability_of_improvement: needs the same tasks on both sides");
  double sum = 0;
  for (size_t t = 0; t < x.size(); ++t) {
    if (x[t].empty() || y[t].empty())
      throw std::invalid_argument("probability_of_improvement: a task without runs");
    double u = 0;
    for (double a : x[t])
      for (double b : y[t]) u += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
    sum += u / static_cast<double>(x[t].size() * y[t].size());
  }
  return sum / static_cast<double>(x.size());
}

double profile_fraction(const ScoresByTask& scores, double tau) {
  double above = 0, runs = 0;
  for (const auto& task : scores)
    for (double v : task) {
      above += v > tau ? 1 : 0;
      runs += 1;
    }
  return runs > 0 ? above / runs : std::numeric_limits<double>::quiet_NaN();
}

namespace {
// numpy's default ("linear") percentile of sorted values, q in [0, 1].
double percentile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}
}  // namespace

BootstrapEstimate stratified_bootstrap(
    const std::vector<ScoresByTask>& groups,
    const std::function<double(const std::vector<ScoresByTask>&)>& statistic, int64_t resamples,
    uint64_t seed) {
  if (resamples < 1) throw std::invalid_argument("stratified_bootstrap: needs resamples >= 1");
  BootstrapEstimate e;
  e.estimate = statistic(groups);
  std::mt19937_64 rng(seed);
  std::vector<ScoresByTask> resample = groups;
  std::vector<double> stats;
  stats.reserve(static_cast<size_t>(resamples));
  for (int64_t b = 0; b < resamples; ++b) {
    for (size_t g = 0; g < groups.size(); ++g)
      for (size_t t = 0; t < groups[g].size(); ++t) {
        const auto& from = groups[g][t];
        auto& to = resample[g][t];
        for (double& v : to) v = from[rng() % from.size()];
      }
    stats.push_back(statistic(resample));
  }
  std::sort(stats.begin(), stats.end());
  e.lo = percentile(stats, 0.025);
  e.hi = percentile(stats, 0.975);
  return e;
}

}  // namespace gammarl::experiments
