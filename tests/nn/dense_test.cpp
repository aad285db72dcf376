// nn/dense: the layers' backward pass and Adam against LibTorch.
#include "gammarl/nn/dense.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace gammarl::nn {
namespace {

class DenseBackward : public ::testing::TestWithParam<Activation> {};

// y = Mlp(x); L = sum(y * c) for a fixed c: weight gradients and dL/dx against autograd.
TEST_P(DenseBackward, MatchesAutograd) {
  Rng rng(5);
  Mlp mlp(3, {5, 4}, 2, GetParam(), rng);
  const int64_t B = 7;
  std::vector<float> x(static_cast<size_t>(B * 3)), c(static_cast<size_t>(B * 2));
  for (float& v : x) v = static_cast<float>(rng.normal());
  for (float& v : c) v = static_cast<float>(rng.normal());
  mlp.forward(x.data(), B);
  std::vector<float> d_input(x.size());
  mlp.backward(x.data(), c.data(), B, true, d_input.data());

  std::vector<torch::Tensor> params;
  torch::Tensor input = torch::tensor(x).view({B, 3}).set_requires_grad(true);
  torch::Tensor h = input;
  for (size_t l = 0; l < mlp.num_layers(); ++l) {
    const DenseLayer& layer = mlp.layer(l);
    params.push_back(
        torch::from_blob(layer.weight, {layer.out, layer.in}).clone().set_requires_grad(true));
    params.push_back(torch::from_blob(layer.bias, {layer.out}).clone().set_requires_grad(true));
    h = torch::addmm(params[params.size() - 1], h, params[params.size() - 2].t());
    if (l + 1 < mlp.num_layers())
      h = GetParam() == Activation::relu ? torch::relu(h) : torch::tanh(h);
  }
  for (int64_t k = 0; k < B * 2; ++k)
    EXPECT_NEAR(mlp.output()[k], h.flatten()[k].item<float>(), 1e-5);
  (h * torch::tensor(c).view({B, 2})).sum().backward();
  std::vector<torch::Tensor> grads;
  for (const auto& p : params) grads.push_back(p.grad().flatten());
  const torch::Tensor expected = torch::cat(grads);
  ASSERT_EQ(expected.numel(), static_cast<int64_t>(mlp.gradients().size()));
  for (int64_t k = 0; k < expected.numel(); ++k)
    EXPECT_NEAR(mlp.gradients()[static_cast<size_t>(k)], expected[k].item<float>(), 1e-5) << k;
  const torch::Tensor dx = input.grad().flatten();
  for (int64_t k = 0; k < dx.numel(); ++k)
    EXPECT_NEAR(d_input[static_cast<size_t>(k)], dx[k].item<float>(), 1e-5) << k;

  // The input gradient of the last columns alone (SAC's dQ/da), weights left as they are.
  const std::vector<float> before(mlp.gradients().begin(), mlp.gradients().end());
  std::vector<float> d_last(static_cast<size_t>(B * 2), -1.0f);
  mlp.backward(x.data(), c.data(), B, false, d_last.data(), 1);
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < 2; ++i)
      EXPECT_NEAR(d_last[static_cast<size_t>(b * 2 + i)], dx[b * 3 + 1 + i].item<float>(), 1e-5);
  EXPECT_EQ(std::vector<float>(mlp.gradients().begin(), mlp.gradients().end()), before);
}

// S(x) = sum_b,o w_bo (d y_bo / d theta . t) for a parameter direction t; dS/dx (the last two
// input columns) against autograd's double backward: grad_theta of sum(w y) with a graph,
// dotted with t, differentiated with respect to x.
TEST_P(DenseBackward, TangentInputGradientMatchesDoubleBackward) {
  Rng rng(8);
  Mlp mlp(3, {5, 4}, 2, GetParam(), rng);
  const int64_t B = 6;
  std::vector<float> x(static_cast<size_t>(B * 3)), w(static_cast<size_t>(B * 2)),
      t(mlp.parameters().size());
  for (float& v : x) v = static_cast<float>(rng.normal());
  for (float& v : w) v = static_cast<float>(rng.normal());
  for (float& v : t) v = static_cast<float>(rng.normal());
  std::vector<float> ours(static_cast<size_t>(B * 2));
  mlp.tangent_input_gradient(x.data(), t, w.data(), B, ours.data(), 1);

  const auto f64 = torch::kFloat64;
  torch::Tensor input = torch::tensor(x, f64).view({B, 3}).set_requires_grad(true);
  std::vector<torch::Tensor> params;
  torch::Tensor h = input;
  for (size_t l = 0; l < mlp.num_layers(); ++l) {
    const DenseLayer& layer = mlp.layer(l);
    params.push_back(torch::from_blob(layer.weight, {layer.out, layer.in}).to(f64).set_requires_grad(true));
    params.push_back(torch::from_blob(layer.bias, {layer.out}).to(f64).set_requires_grad(true));
    h = torch::addmm(params[params.size() - 1], h, params[params.size() - 2].t());
    if (l + 1 < mlp.num_layers())
      h = GetParam() == Activation::relu ? torch::relu(h) : torch::tanh(h);
  }
  const torch::Tensor out = (h * torch::tensor(w, f64).view({B, 2})).sum();
  const std::vector<torch::Tensor> g = torch::autograd::grad({out}, params, {}, true, true);
  torch::Tensor s = torch::zeros({}, f64);
  int64_t offset = 0;
  for (const auto& gk : g) {
    const int64_t n = gk.numel();
    s = s + (gk.flatten() * torch::tensor(t, f64).slice(0, offset, offset + n)).sum();
    offset += n;
  }
  const torch::Tensor dx = torch::autograd::grad({s}, {input})[0];
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < 2; ++i)
      EXPECT_NEAR(ours[static_cast<size_t>(b * 2 + i)], dx[b][1 + i].item<double>(), 1e-4)
          << b << " " << i;
}

INSTANTIATE_TEST_SUITE_P(Activations, DenseBackward,
                         ::testing::Values(Activation::relu, Activation::tanh),
                         [](const auto& info) {
                           return info.param == Activation::relu ? "relu" : "tanh";
                         });

TEST(Dense, CopiesOwnTheirParameters) {
  Rng rng(1);
  Mlp a(2, {3}, 1, Activation::relu, rng);
  Mlp b = a;
  b.parameters()[0] += 1.0f;
  EXPECT_NE(a.parameters()[0], b.parameters()[0]);
  const std::vector<float> x{0.5f, -0.25f};
  a.forward(x.data(), 1);
  const float before = a.output()[0];
  b = a;
  b.forward(x.data(), 1);
  EXPECT_FLOAT_EQ(b.output()[0], before);
}

// Five Adam steps with the same gradients give LibTorch's torch::optim::Adam weights.
TEST(Dense, AdamMatchesTorchOptimAdam) {
  std::vector<float> w{0.5f, -1.0f, 2.0f};
  torch::Tensor tw = torch::tensor(w).set_requires_grad(true);
  torch::optim::Adam reference({tw}, torch::optim::AdamOptions(0.01).eps(1e-8));
  Adam adam(3, 1e-8);
  for (int step = 0; step < 5; ++step) {
    const std::vector<float> g{0.1f * static_cast<float>(step + 1), -0.3f, 0.05f};
    adam.step(w, g, 0.01);
    reference.zero_grad();
    tw.mutable_grad() = torch::tensor(g);
    reference.step();
  }
  for (int64_t k = 0; k < 3; ++k) EXPECT_NEAR(w[static_cast<size_t>(k)], tw[k].item<float>(), 1e-6);
  StateWriter out;
  adam.save_state(out);
  Adam restored(3);
  StateReader in(out.data());
  restored.load_state(in);
  EXPECT_EQ(restored.steps(), 5);
}

}  // namespace
}  // namespace gammarl::nn
