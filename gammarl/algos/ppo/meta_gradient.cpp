#include "gammarl/algos/ppo/meta_gradient.hpp"

#include <cmath>
#include <stdexcept>

namespace gammarl::ppo {

void gae_gamma_derivative(const GaeInput& in, double gamma, double lambda,
                          std::span<const float> a, std::span<float> da) {
  const int64_t T = in.steps, N = in.envs;
  const auto size = static_cast<size_t>(T * N);
  if (a.size() != size || da.size() != size || in.next_values.size() != size)
    throw std::invalid_argument("gae_gamma_derivative: every array must hold steps x envs values");
  for (int64_t i = 0; i < N; ++i) {
    double next_a = 0.0, next_da = 0.0;  // A_{t+1}, dA_{t+1}
    for (int64_t t = T - 1; t >= 0; --t) {
      const int64_t k = t * N + i;
      double d = in.terminated[k] ? 0.0 : in.next_values[k];
      if (!in.ended[k]) d += lambda * (next_a + gamma * next_da);
      da[k] = static_cast<float>(d);
      next_a = a[k];
      next_da = d;
    }
  }
}

void normalized_derivative(std::span<const float> a, std::span<const float> da,
                           std::span<float> out) {
  const auto n = static_cast<double>(a.size());
  double mean = 0, d_mean = 0;
  for (size_t k = 0; k < a.size(); ++k) mean += a[k], d_mean += da[k];
  mean /= n;
  d_mean /= n;
  double var = 0, cov = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    var += (a[k] - mean) * (a[k] - mean);
    cov += (a[k] - mean) * da[k];
  }
  const double std = a.size() > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  const double d_std = std > 0 ? cov / ((n - 1) * std) : 0.0;
  const double den = std + 1e-8;
  for (size_t k = 0; k < a.size(); ++k)
    out[k] = static_cast<float>((da[k] - d_mean) / den - (a[k] - mean) * d_std / (den * den));
}

}  // namespace gammarl::ppo
