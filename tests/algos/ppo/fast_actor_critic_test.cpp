// The fast path (ppo/fast_actor_critic, nn/fast_torso, nn/conv) against LibTorch: the same
// network, loss, gradient clip and Adam, step for step, for every kind of network.
#include "gammarl/algos/ppo/fast_actor_critic.hpp"

#include <gtest/gtest.h>

#include "gammarl/algos/ppo/loss.hpp"
#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/algos/ppo/value_probe.hpp"
#include "gammarl/core/registry.hpp"

#include <filesystem>

namespace gammarl::ppo {
namespace {

using nn::ActorCritic;
using nn::NetworkConfig;

const std::vector<int64_t>& obs_shape_of(const NetworkConfig& config) {
  static const std::vector<int64_t> flat{5}, image{2, 7, 5};  // odd sizes: stride-2 edges
  return config.torso == "cnn" ? image : flat;
}

ActorCritic make_net(const NetworkConfig& config, int64_t heads) {
  torch::manual_seed(7);
  return ActorCritic(obs_shape_of(config), int64_t{3}, heads, config);
}

// A random minibatch whose advantages and returns make every branch of the loss occur:
// ratios inside and outside the clip range, value clipping on and off.
struct Batch {
  int64_t size = 64;
  torch::Tensor obs, actions, old_log_probs, advantages, returns, old_values;
  Batch(ActorCritic& net, int64_t heads, const std::vector<int64_t>& obs_shape) {
    torch::manual_seed(11);
    std::vector<int64_t> shape{size};
    shape.insert(shape.end(), obs_shape.begin(), obs_shape.end());
    obs = torch::randn(shape);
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
                const PpoConfig& config, LossTerms& terms) {
  const auto out = net->forward(b.obs);
  terms =
      ppo_loss(out.logits, out.values,
                    {b.actions, b.old_log_probs, b.advantages, b.returns, b.old_values}, config);
  optimizer.zero_grad();
  terms.total.backward();
  torch::nn::utils::clip_grad_norm_(net->parameters(), config.max_grad_norm);
  optimizer.step();
}

void expect_same_after_steps(const NetworkConfig& network, int64_t heads, PpoConfig config) {
  ActorCritic reference = make_net(network, heads);
  ActorCritic fast_net = make_net(network, heads);
  torch::optim::Adam optimizer(reference->parameters(),
                               torch::optim::AdamOptions(1e-3).eps(config.adam_eps));
  FastActorCritic fast(fast_net, obs_shape_of(network), network, config.adam_eps);
  const Batch b(reference, heads, obs_shape_of(network));
  const MinibatchArrays arrays{b.actions.data_ptr<int64_t>(), b.old_log_probs.data_ptr<float>(),
                               b.advantages.data_ptr<float>(), b.returns.data_ptr<float>(),
                               b.old_values.data_ptr<float>(), b.size};
  for (int step = 0; step < 5; ++step) {
    LossTerms terms;
    torch_step(reference, optimizer, b, config, terms);
    const auto stats = fast.ppo_step(b.obs.data_ptr<float>(), arrays, config, 1e-3);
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

TEST(FastActorCritic, MlpMatchesLibTorchAutogradClipAndAdamTanh) {
  NetworkConfig network;
  network.hidden = {16, 8};
  expect_same_after_steps(network, 1, PpoConfig{});
}

TEST(FastActorCritic, MlpMatchesWithReluTwoHeadsAndNoValueClip) {
  NetworkConfig network;
  network.hidden = {12};
  network.activation = "relu";
  PpoConfig config;
  config.clip_value = false;
  config.entropy_coef = 0.05;
  config.max_grad_norm = 0.05;  // the clip is active
  expect_same_after_steps(network, 2, config);
}

TEST(FastActorCritic, SharedMlpMatches) {
  NetworkConfig network;
  network.hidden = {16, 8};
  network.shared = true;
  expect_same_after_steps(network, 2, PpoConfig{});
}

// The Tetris network's kind: shared cnn torso, strides 1 and 2, relu, a dense layer.
TEST(FastActorCritic, SharedCnnMatches) {
  NetworkConfig network;
  network.torso = "cnn";
  network.activation = "relu";
  network.shared = true;
  network.conv_channels = {4, 6};
  network.conv_strides = {1, 2};
  network.hidden = {16};
  expect_same_after_steps(network, 2, PpoConfig{});
}

TEST(FastActorCritic, SeparateCnnTanhStride3WithoutDenseLayersMatches) {
  NetworkConfig network;
  network.torso = "cnn";
  network.conv_channels = {3, 5};
  network.conv_strides = {2, 3};
  network.hidden = {};
  PpoConfig config;
  config.max_grad_norm = 0.05;
  expect_same_after_steps(network, 1, config);
}

// A checkpoint of the LibTorch path (a run begun before its network had the fast path) puts
// a fast-path learner on the LibTorch path; a fast-path checkpoint keeps the fast path.
TEST(FastActorCritic, ALibTorchCheckpointPutsTheLearnerOnTheLibTorchPath) {
  NetworkConfig network;
  network.torso = "cnn";
  network.activation = "relu";
  network.shared = true;
  network.conv_channels = {4, 4};
  network.hidden = {16};
  const auto env = make_env("tetris", {});
  const PpoConfig ppo;
  auto learner = [&](bool fast) {
    NetworkConfig n = network;
    n.fast_cnn = fast;
    return std::make_unique<Ppo>(ppo, n, env->observation_space(), env->action_space(), 1, 3);
  };
  const auto base = std::filesystem::temp_directory_path() / "gammarl_ppo_paths";
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base / "torch");
  std::filesystem::create_directories(base / "fast");
  learner(false)->save((base / "torch").string());
  learner(true)->save((base / "fast").string());
  auto from_torch = learner(true);
  EXPECT_TRUE(from_torch->uses_fast_path());
  from_torch->load((base / "torch").string());
  EXPECT_FALSE(from_torch->uses_fast_path());
  auto from_fast = learner(true);
  from_fast->load((base / "fast").string());
  EXPECT_TRUE(from_fast->uses_fast_path());
  std::filesystem::remove_all(base);
}

TEST(FastActorCritic, EnabledByTheFlagOfItsTorso) {
  NetworkConfig config;
  EXPECT_TRUE(fast_path_enabled(config));
  config.fast_mlp = false;
  EXPECT_FALSE(fast_path_enabled(config));
  config.torso = "cnn";
  EXPECT_TRUE(fast_path_enabled(config));
  config.fast_cnn = false;
  EXPECT_FALSE(fast_path_enabled(config));
}

// A rollout of T x N random images with rewards and some episode ends.
struct SyntheticRollout {
  int64_t T = 6, N = 4;
  std::vector<float> obs, rewards, finals, last;
  std::vector<uint8_t> terminated, ended;
  std::vector<int64_t> truncated{5};
  explicit SyntheticRollout(int64_t obs_size) {
    Rng rng(21);
    obs.resize(static_cast<size_t>(T * N * obs_size));
    for (float& v : obs) v = static_cast<float>(rng.normal());
    last.assign(obs.begin(), obs.begin() + N * obs_size);
    finals.assign(obs.begin() + obs_size, obs.begin() + 2 * obs_size);
    for (int64_t k = 0; k < T * N; ++k) {
      rewards.push_back(static_cast<float>(rng.normal()));
      terminated.push_back(k % 7 == 3);
      ended.push_back(k % 7 == 3 || k == 5);
    }
  }
  RolloutView view() const {
    return {T, N, obs, rewards, terminated, ended, truncated, finals, last};
  }
};

// `source` saved and loaded into `fresh`: the next measurement of both is identical.
void expect_resumes_identically(ValueProbes& source, ValueProbes& fresh,
                                const SyntheticRollout& rollout, const std::vector<double>& gammas,
                                const std::string& file) {
  const auto path = std::filesystem::temp_directory_path() / file;
  source.save(path.string());
  fresh.load(path.string());
  const ProbeMeasurement a = source.measure_and_train(rollout.view(), gammas, 1e-3);
  const ProbeMeasurement b = fresh.measure_and_train(rollout.view(), gammas, 1e-3);
  EXPECT_EQ(a.measurement.advantage, b.measurement.advantage);
  EXPECT_EQ(a.value_loss, b.value_loss);
  std::filesystem::remove(path);
}

void expect_probes_match(NetworkConfig network) {
  PpoConfig ppo;
  ppo.minibatches = 2;
  const auto& shape = obs_shape_of(network);
  int64_t obs_size = 1;
  for (int64_t d : shape) obs_size *= d;
  const SyntheticRollout rollout(obs_size);
  network.fast_mlp = network.fast_cnn = false;
  ValueProbes reference(shape, network, ppo, 2, 9);
  network.fast_mlp = network.fast_cnn = true;
  ValueProbes fast(shape, network, ppo, 2, 9);
  const std::vector<double> gammas{0.5, 0.99};
  for (int update = 0; update < 4; ++update) {
    const ProbeMeasurement a = reference.measure_and_train(rollout.view(), gammas, 1e-3);
    const ProbeMeasurement b = fast.measure_and_train(rollout.view(), gammas, 1e-3);
    for (size_t p = 0; p < 2; ++p)
      EXPECT_NEAR(a.measurement.advantage[p], b.measurement.advantage[p], 1e-4) << update;
    EXPECT_NEAR(a.measurement.td_error_sq, b.measurement.td_error_sq, 1e-4) << update;
    EXPECT_NEAR(a.value_loss, b.value_loss, 1e-4) << update;
    EXPECT_GT(a.value_loss, 0.0);
  }
  // A checkpoint of the fast probes continues exactly.
  ValueProbes resumed(shape, network, ppo, 2, 1234);
  expect_resumes_identically(fast, resumed, rollout, gammas, "gammarl_fast_probes.pt");
}

TEST(FastValueProbes, CnnMatchesLibTorchAndResumesExactly) {
  NetworkConfig network;
  network.torso = "cnn";
  network.activation = "relu";
  network.conv_channels = {4, 6};
  network.conv_strides = {1, 2};
  network.hidden = {16};
  expect_probes_match(network);
}

// A run begun on the LibTorch path (before its network had the fast path) resumes on it.
TEST(FastValueProbes, ALibTorchCheckpointContinuesOnTheLibTorchPath) {
  NetworkConfig network;
  network.hidden = {16, 8};
  network.fast_mlp = false;
  PpoConfig ppo;
  ppo.minibatches = 2;
  const SyntheticRollout rollout(5);
  const std::vector<double> gammas{0.5, 0.99};
  ValueProbes old_path({5}, network, ppo, 2, 9);
  old_path.measure_and_train(rollout.view(), gammas, 1e-3);
  network.fast_mlp = true;
  ValueProbes resumed({5}, network, ppo, 2, 9);
  expect_resumes_identically(old_path, resumed, rollout, gammas, "gammarl_torch_probes.pt");
}

TEST(FastValueProbes, MlpMatchesLibTorchAndResumesExactly) {
  NetworkConfig network;
  network.hidden = {16, 8};
  expect_probes_match(network);
}

}  // namespace
}  // namespace gammarl::ppo
