#include "gammarl/experiments/aggregate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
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

}  // namespace gammarl::experiments
