#pragma once
// The statistics of the reports: means over seeds with 95% intervals, smoothing, final values.
#include <cstdint>
#include <span>
#include <vector>

namespace gammarl::experiments {

// The 0.975 quantile of Student's t with `dof` degrees of freedom (dof >= 1; 1.96 beyond 30).
double t_quantile_975(int64_t dof);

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

}  // namespace gammarl::experiments
