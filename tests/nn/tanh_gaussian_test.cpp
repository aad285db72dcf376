#include "reference_tanh_gaussian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gammarl::nn {
namespace {

// The density of a = tanh(u) computed numerically: the Gaussian density of u times
// |du/da|, with du/da from a central finite difference of atanh.
double numerical_log_density(double mean, double std, double u) {
  const double a = std::tanh(u), h = 1e-6 * (1 - a * a);
  const double du_da = (std::atanh(a + h) - std::atanh(a - h)) / (2 * h);
  const double z = (u - mean) / std;
  const double gaussian = -0.5 * z * z - std::log(std) - 0.5 * std::log(2 * std::numbers::pi);
  return gaussian + std::log(std::abs(du_da));
}

TEST(TanhGaussian, LogProbMatchesTheNumericalChangeOfVariables) {
  const std::vector<double> means{0.0, 0.7, -1.3}, stds{0.5, 1.0, 2.0}, us{-2.0, -0.1, 0.4, 1.9};
  for (double m : means)
    for (double s : stds)
      for (double u : us) {
        const auto lp = tanh_gaussian_log_prob(torch::tensor({{m}}, torch::kFloat64),
                                               torch::tensor({{std::log(s)}}, torch::kFloat64),
                                               torch::tensor({{u}}, torch::kFloat64));
        EXPECT_NEAR(lp.item<double>(), numerical_log_density(m, s, u), 1e-6)
            << m << " " << s << " " << u;
      }
}

TEST(TanhGaussian, SumsOverDimensionsAndStaysFiniteWhereTanhSaturates) {
  const auto mean = torch::tensor({{0.2, -0.4}}, torch::kFloat64);
  const auto log_std = torch::tensor({{-0.5, 0.3}}, torch::kFloat64);
  const auto u = torch::tensor({{0.5, -1.0}}, torch::kFloat64);
  const double expected = numerical_log_density(0.2, std::exp(-0.5), 0.5) +
                          numerical_log_density(-0.4, std::exp(0.3), -1.0);
  EXPECT_NEAR(tanh_gaussian_log_prob(mean, log_std, u).item<double>(), expected, 1e-6);
  // At u = 20, float32 tanh is exactly 1 and log(1 - tanh^2) would be -inf.
  const auto far = tanh_gaussian_log_prob(torch::zeros({1, 1}), torch::zeros({1, 1}),
                                          torch::full({1, 1}, 20.0f));
  EXPECT_TRUE(std::isfinite(far.item<float>()));
}

TEST(TanhGaussian, SamplesAreSquashedAndReparameterised) {
  torch::manual_seed(0);
  const auto mean = torch::zeros({256, 3}, torch::requires_grad());
  const auto log_std = torch::zeros({256, 3}, torch::requires_grad());
  const auto noise = 3.0 * torch::randn({256, 3});
  const SquashedSample s = tanh_gaussian_sample(mean, log_std, noise);
  EXPECT_LE(s.action.abs().max().item<float>(), 1.0f);  // float32 tanh rounds to 1 beyond |u| ~ 9
  EXPECT_TRUE(torch::isfinite(s.log_prob).all().item<bool>());
  EXPECT_EQ(s.log_prob.sizes(), (std::vector<int64_t>{256}));
  s.action.sum().backward();  // gradients reach both parameters through the sample
  EXPECT_GT(mean.grad().abs().sum().item<float>(), 0.0f);
  EXPECT_GT(log_std.grad().abs().sum().item<float>(), 0.0f);
}

}  // namespace
}  // namespace gammarl::nn
