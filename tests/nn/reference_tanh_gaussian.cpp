#include "reference_tanh_gaussian.hpp"

#include <cmath>
#include <numbers>

namespace gammarl::nn {

torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std,
                                     const torch::Tensor& u) {
  const double half_log_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
  const torch::Tensor z = (u - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = -0.5 * z.pow(2) - log_std - half_log_2pi;
  const torch::Tensor log_det = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  return (gaussian - log_det).sum(-1);
}

SquashedSample tanh_gaussian_sample(const torch::Tensor& mean, const torch::Tensor& log_std,
                                    const torch::Tensor& noise) {
  const torch::Tensor u = mean + torch::exp(log_std) * noise;
  return {torch::tanh(u), tanh_gaussian_log_prob(mean, log_std, u)};
}

}  // namespace gammarl::nn
