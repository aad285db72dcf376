// nn/conv: a convolution + activation, forward and backward, against LibTorch's conv2d and
// autograd, over strides, odd image sizes and both activations.
#include "gammarl/nn/conv.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <tuple>

namespace gammarl::nn {
namespace {

std::vector<float> floats(const torch::Tensor& t) {
  const torch::Tensor p = t.contiguous();
  return std::vector<float>(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
}

class ConvAgainstLibTorch : public ::testing::TestWithParam<std::tuple<int64_t, Activation>> {};

TEST_P(ConvAgainstLibTorch, ForwardAndEveryGradientMatch) {
  const auto [stride, activation] = GetParam();
  torch::manual_seed(3);
  const int64_t B = 3, C = 2, H = 7, W = 5, O = 4;
  ConvShape shape{C, H, W, O, 3, stride, 1};
  torch::Tensor x = torch::randn({B, C, H, W}).set_requires_grad(true);
  torch::Tensor weight = torch::randn({O, C, 3, 3}).set_requires_grad(true);
  torch::Tensor bias = torch::randn({O}).set_requires_grad(true);
  torch::Tensor y = torch::conv2d(x, weight, bias, stride, 1);
  y = activation == Activation::relu ? torch::relu(y) : torch::tanh(y);
  ASSERT_EQ(y.size(2), shape.out_height());
  ASSERT_EQ(y.size(3), shape.out_width());
  const torch::Tensor d_y = torch::randn(y.sizes());
  (y * d_y).sum().backward();

  std::vector<float> w(weight.data_ptr<float>(), weight.data_ptr<float>() + weight.numel());
  std::vector<float> b(bias.data_ptr<float>(), bias.data_ptr<float>() + O);
  std::vector<float> gw(w.size()), gb(b.size());
  ConvLayer conv(w.data(), b.data(), gw.data(), gb.data(), shape, activation);
  const std::vector<float> input = floats(x.detach());
  conv.forward(input.data(), B);
  const std::vector<float> expected = floats(y.detach());
  for (size_t k = 0; k < expected.size(); ++k) ASSERT_NEAR(conv.output()[k], expected[k], 1e-5) << k;

  std::vector<float> d_out = floats(d_y), d_in(input.size());
  conv.backward(d_out.data(), B, d_in.data());
  const float* tw = weight.grad().data_ptr<float>();
  for (size_t k = 0; k < gw.size(); ++k) EXPECT_NEAR(gw[k], tw[k], 1e-4) << "weight " << k;
  for (int64_t o = 0; o < O; ++o) EXPECT_NEAR(gb[o], bias.grad()[o].item<float>(), 1e-4);
  const std::vector<float> tx = floats(x.grad());
  for (size_t k = 0; k < tx.size(); ++k) EXPECT_NEAR(d_in[k], tx[k], 1e-4) << "input " << k;
}

INSTANTIATE_TEST_SUITE_P(Strides, ConvAgainstLibTorch,
                         ::testing::Combine(::testing::Values(1, 2, 3),
                                            ::testing::Values(Activation::relu, Activation::tanh)));

}  // namespace
}  // namespace gammarl::nn
