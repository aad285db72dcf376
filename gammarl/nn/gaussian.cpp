#include "gammarl/nn/gaussian.hpp"

#include <cmath>
#include <numbers>


namespace gammarl::nn {
namespace {
constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)
}  // namespace

double gaussian_log_prob(const float* mean, const float* log_std, const float* action, int64_t D) {
  double log_p = 0;
  for (int64_t j = 0; j < D; ++j) {
    const double z = (action[j] - mean[j]) * std::exp(-static_cast<double>(log_std[j]));
    log_p += -0.5 * z * z - log_std[j] - 0.5 * kLog2Pi;
  }
  return log_p;
}

double gaussian_entropy(const float* log_std, int64_t D) {
  double entropy = 0;
  for (int64_t j = 0; j < D; ++j) entropy += log_std[j] + 0.5 * (1.0 + kLog2Pi);
  return entropy;
}


void gaussian_sample(const float* means, const float* log_std, int64_t rows, int64_t D, Rng& rng,
                     float* actions, float* log_probs, bool greedy) {
  for (int64_t r = 0; r < rows; ++r) {
    const float* mu = means + r * D;
    float* a = actions + r * D;
    if (greedy) {
      for (int64_t j = 0; j < D; ++j) a[j] = mu[j];
    } else {
      for (int64_t j = 0; j < D; j += 2) {
        // Box-Muller on (0, 1] x [0, 1): exactly two draws per pair, no rejection.
        const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
        const double radius = std::sqrt(-2.0 * std::log(u1)), angle = 2.0 * std::numbers::pi * u2;
        a[j] = static_cast<float>(mu[j] + std::exp(static_cast<double>(log_std[j])) * radius * std::cos(angle));
        if (j + 1 < D)
          a[j + 1] = static_cast<float>(mu[j + 1] + std::exp(static_cast<double>(log_std[j + 1])) *
                                                        radius * std::sin(angle));
      }
    }
    log_probs[r] = static_cast<float>(gaussian_log_prob(mu, log_std, a, D));
  }
}

}  // namespace gammarl::nn
