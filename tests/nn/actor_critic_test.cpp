#include "gammarl/nn/actor_critic.hpp"

#include <gtest/gtest.h>

#include "gammarl/core/error.hpp"

namespace gammarl::nn {
namespace {

int64_t count_parameters(torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

TEST(ActorCritic, MlpShapesAndOneValueHeadPerDiscount) {
  NetworkConfig config;  // 64 x 64 tanh, separate torsos
  ActorCritic net(std::vector<int64_t>{4}, int64_t{2}, int64_t{2}, config);
  const auto out = net->forward(torch::zeros({5, 4}));
  EXPECT_EQ(out.logits.sizes(), (std::vector<int64_t>{5, 2}));
  EXPECT_EQ(out.values.sizes(), (std::vector<int64_t>{5, 2}));
  // Two torsos (4*64+64 + 64*64+64 each) + policy (64*2+2) + two value heads (64*2+2).
  EXPECT_EQ(count_parameters(*net), 2 * (4 * 64 + 64 + 64 * 64 + 64) + (64 * 2 + 2) + (64 * 2 + 2));
  config.shared = true;
  ActorCritic shared(std::vector<int64_t>{4}, int64_t{2}, int64_t{1}, config);
  EXPECT_EQ(count_parameters(*shared), (4 * 64 + 64 + 64 * 64 + 64) + (64 * 2 + 2) + (64 + 1));
}

TEST(ActorCritic, CnnTorsoOnTheTetrisObservation) {
  NetworkConfig config;
  config.torso = "cnn";
  config.activation = "relu";
  config.hidden = {128};
  config.conv_channels = {16, 16};
  config.conv_strides = {1, 2};
  ActorCritic net(std::vector<int64_t>{2, 20, 10}, int64_t{36}, int64_t{1}, config);
  const auto out = net->forward(torch::rand({3, 2, 20, 10}));
  EXPECT_EQ(out.logits.sizes(), (std::vector<int64_t>{3, 36}));
  EXPECT_EQ(out.values.sizes(), (std::vector<int64_t>{3, 1}));
}

// Orthogonal rows scaled by the gain: W W^T = gain^2 I for a wide matrix.
TEST(ActorCritic, OrthogonalInitialisationWithGains) {
  torch::nn::Linear policy(64, 2), torso(4, 64);
  orthogonal_init(*policy, 0.01);
  orthogonal_init(*torso, std::sqrt(2.0));
  EXPECT_TRUE(
      torch::allclose(policy->weight.matmul(policy->weight.t()), 1e-4 * torch::eye(2), 1e-5, 1e-7));
  EXPECT_TRUE(
      torch::allclose(torso->weight.t().matmul(torso->weight), 2.0 * torch::eye(4), 1e-4, 1e-5));
  EXPECT_EQ(policy->bias.abs().sum().item<float>(), 0.0f);
}

TEST(ActorCritic, BadConfigNamesTheField) {
  NetworkConfig config;
  config.activation = "gelu";
  EXPECT_THROW(ActorCritic(std::vector<int64_t>{4}, int64_t{2}, int64_t{1}, config), UsageError);
  config.activation = "tanh";
  config.torso = "cnn";
  EXPECT_THROW(ActorCritic(std::vector<int64_t>{4}, int64_t{2}, int64_t{1}, config),
               UsageError);  // needs (C, H, W)
}

}  // namespace
}  // namespace gammarl::nn
