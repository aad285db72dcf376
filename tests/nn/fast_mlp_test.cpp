#include "gammarl/nn/fast_mlp.hpp"

#include <gtest/gtest.h>

#include "gammarl/algos/ppo/loss.hpp"

namespace gammarl::nn {
namespace {

ActorCritic make_net(const NetworkConfig& config, int64_t heads) {
  torch::manual_seed(7);
  return ActorCritic(std::vector<int64_t>{5}, int64_t{3}, heads, config);
}

// A random minibatch whose advantages and returns make every branch of the loss occur:
// ratios inside and outside the clip range, value clipping on and off.
struct Batch {
  int64_t size = 64;
  torch::Tensor obs, actions, old_log_probs, advantages, returns, old_values;
  Batch(ActorCritic& net, int64_t heads) {
    torch::manual_seed(11);
    obs = torch::randn({size, 5});
    actions = torch::randint(0, 3, {size}, torch::kInt64);
    torch::NoGradGuard no_grad;
    const auto out = net->forward(obs);
    // Old policy = current one perturbed, so ratios spread around 1 (some beyond 1 +- 0.2).
    old_log_probs = (torch::log_softmax(out.logits, -1).gather(1, actions.unsqueeze(1)).squeeze(1) +
                     0.3 * torch::randn({size}))
                        .contiguous();
    advantages = torch::randn({size});
    returns = torch::randn({size, heads});
    old_values = (out.values + 0.5 * torch::randn({size, heads})).contiguous();
  }
};

void torch_step(ActorCritic& net, torch::optim::Adam& optimizer, const Batch& b,
                const ppo::PpoConfig& config, ppo::LossTerms& terms) {
  const auto out = net->forward(b.obs);
  terms =
      ppo::ppo_loss(out.logits, out.values,
                    {b.actions, b.old_log_probs, b.advantages, b.returns, b.old_values}, config);
  optimizer.zero_grad();
  terms.total.backward();
  torch::nn::utils::clip_grad_norm_(net->parameters(), config.max_grad_norm);
  optimizer.step();
}

void expect_same_after_steps(const NetworkConfig& network, int64_t heads, ppo::PpoConfig config) {
  ActorCritic reference = make_net(network, heads);
  ActorCritic fast_net = make_net(network, heads);
  torch::optim::Adam optimizer(reference->parameters(),
                               torch::optim::AdamOptions(1e-3).eps(config.adam_eps));
  FastMlpActorCritic fast(fast_net, network, config.adam_eps);
  const Batch b(reference, heads);
  for (int step = 0; step < 5; ++step) {
    ppo::LossTerms terms;
    torch_step(reference, optimizer, b, config, terms);
    const auto stats = fast.ppo_step(b.obs.data_ptr<float>(), b.actions.data_ptr<int64_t>(),
                                     b.old_log_probs.data_ptr<float>(),
                                     b.advantages.data_ptr<float>(), b.returns.data_ptr<float>(),
                                     b.old_values.data_ptr<float>(), b.size, config, 1e-3);
    EXPECT_NEAR(stats.policy, terms.policy.item<double>(), 1e-5) << step;
    EXPECT_NEAR(stats.value, terms.value.item<double>(), 1e-5) << step;
    EXPECT_NEAR(stats.entropy, terms.entropy.item<double>(), 1e-5) << step;
    EXPECT_NEAR(stats.approx_kl, terms.approx_kl.item<double>(), 1e-5) << step;
    EXPECT_NEAR(stats.clip_fraction, terms.clip_fraction.item<double>(), 1e-6) << step;
    const auto a = reference->parameters(), f = fast_net->parameters();
    for (size_t p = 0; p < a.size(); ++p)
      ASSERT_TRUE(torch::allclose(a[p], f[p], 1e-4, 1e-6))
          << "parameter " << p << " after step " << step;
  }
  // The weights did move, and the forward pass agrees with LibTorch's.
  ActorCritic untouched = make_net(network, heads);
  EXPECT_FALSE(torch::allclose(untouched->parameters()[0], fast_net->parameters()[0]));
  fast.forward(b.obs.data_ptr<float>(), b.size);
  torch::NoGradGuard no_grad;
  const auto out = fast_net->forward(b.obs);
  EXPECT_TRUE(torch::allclose(torch::from_blob(const_cast<float*>(fast.logits()), {b.size, 3}),
                              out.logits, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(torch::from_blob(const_cast<float*>(fast.values()), {b.size, heads}),
                              out.values, 1e-5, 1e-6));
}

TEST(FastMlp, MatchesLibTorchAutogradClipAndAdamTanh) {
  NetworkConfig network;
  network.hidden = {16, 8};
  expect_same_after_steps(network, 1, ppo::PpoConfig{});
}

TEST(FastMlp, MatchesWithReluTwoHeadsAndNoValueClip) {
  NetworkConfig network;
  network.hidden = {12};
  network.activation = "relu";
  ppo::PpoConfig config;
  config.clip_value = false;
  config.entropy_coef = 0.05;
  config.max_grad_norm = 0.05;  // the clip is active
  expect_same_after_steps(network, 2, config);
}

TEST(FastMlp, SupportsOnlySeparateMlps) {
  NetworkConfig config;
  EXPECT_TRUE(FastMlpActorCritic::supports(config));
  config.shared = true;
  EXPECT_FALSE(FastMlpActorCritic::supports(config));
  config.shared = false;
  config.torso = "cnn";
  EXPECT_FALSE(FastMlpActorCritic::supports(config));
}

}  // namespace
}  // namespace gammarl::nn
