// The fast path (ppo/fast_actor_critic, nn/fast_torso, nn/conv) against LibTorch: the same
// network, loss, gradient clip and Adam, step for step, for every kind of network.
#include "gammarl/algos/ppo/fast_actor_critic.hpp"

#include <gtest/gtest.h>

#include "reference_loss.hpp"
#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/algos/ppo/value_probe.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <functional>
#include <numeric>

namespace gammarl::ppo {
namespace {

using nn::ActorCritic;
using nn::NetworkConfig;

const std::vector<int64_t>& obs_shape_of(const NetworkConfig& config) {
  static const std::vector<int64_t> flat{5}, image{2, 7, 5};  // odd sizes: stride-2 edges
  return config.torso == "cnn" ? image : flat;
}

ActorCritic make_net(const NetworkConfig& config, int64_t heads, bool gaussian = false) {
  torch::manual_seed(7);
  return ActorCritic(obs_shape_of(config), int64_t{3}, heads, config, gaussian);
}

// A random minibatch whose advantages and returns make every branch of the loss occur:
// ratios inside and outside the clip range, value clipping on and off.
struct Batch {
  int64_t size = 64;
  torch::Tensor obs, actions, old_log_probs, advantages, returns, old_values;
  torch::Tensor continuous_actions;  // a Gaussian policy's samples (B x 3)
  Batch(ActorCritic& net, int64_t heads, const std::vector<int64_t>& obs_shape) {
    torch::manual_seed(11);
    std::vector<int64_t> shape{size};
    shape.insert(shape.end(), obs_shape.begin(), obs_shape.end());
    obs = torch::randn(shape);
    actions = torch::randint(0, 3, {size}, torch::kInt64);
    torch::NoGradGuard no_grad;
    const auto out = net->forward(obs);
    // Old policy = current one perturbed, so ratios spread around 1 (some beyond 1 +- 0.2).
    const bool gaussian = net->log_std().defined();
    continuous_actions = (out.logits + torch::randn({size, 3})).contiguous();
    const torch::Tensor log_probs =
        gaussian ? gaussian_log_prob(out.logits, net->log_std(), continuous_actions)
                 : torch::log_softmax(out.logits, -1).gather(1, actions.unsqueeze(1)).squeeze(1);
    old_log_probs = (log_probs + 0.3 * torch::randn({size})).contiguous();
    advantages = torch::randn({size});
    returns = torch::randn({size, heads});
    old_values = (out.values + 0.5 * torch::randn({size, heads})).contiguous();
  }
};

void torch_step(ActorCritic& net, torch::optim::Adam& optimizer, const Batch& b,
                const PpoConfig& config, LossTerms& terms) {
  const auto out = net->forward(b.obs);
  const Minibatch batch{b.actions, b.old_log_probs, b.advantages, b.returns, b.old_values};
  terms = net->log_std().defined()
              ? ppo_gaussian_loss(out.logits, net->log_std(), out.values, b.continuous_actions, batch, config)
              : ppo_loss(out.logits, out.values, batch, config);
  optimizer.zero_grad();
  terms.total.backward();
  torch::nn::utils::clip_grad_norm_(net->parameters(), config.max_grad_norm);
  optimizer.step();
}

void expect_same_after_steps(const NetworkConfig& network, int64_t heads, PpoConfig config,
                             bool gaussian = false) {
  ActorCritic reference = make_net(network, heads, gaussian);
  ActorCritic fast_net = make_net(network, heads, gaussian);
  torch::optim::Adam optimizer(reference->parameters(),
                               torch::optim::AdamOptions(1e-3).eps(config.adam_eps));
  FastActorCritic fast(fast_net, obs_shape_of(network), network, config.adam_eps);
  const Batch b(reference, heads, obs_shape_of(network));
  MinibatchArrays arrays{b.actions.data_ptr<int64_t>(), b.old_log_probs.data_ptr<float>(),
                         b.advantages.data_ptr<float>(), b.returns.data_ptr<float>(),
                         b.old_values.data_ptr<float>(), b.size};
  if (gaussian) arrays.continuous_actions = b.continuous_actions.data_ptr<float>();
  ASSERT_EQ(fast.gaussian(), gaussian);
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
  // The weights did move (the log-std too), and the forward pass agrees with LibTorch's.
  ActorCritic untouched = make_net(network, heads, gaussian);
  EXPECT_FALSE(torch::allclose(untouched->parameters()[0], fast_net->parameters()[0]));
  if (gaussian) {
    EXPECT_FALSE(torch::allclose(untouched->log_std(), fast_net->log_std()));
  }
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

// Issue 38: a diagonal Gaussian policy (means from the head, a state-independent log-std).
TEST(FastActorCritic, GaussianPolicyMatchesLibTorchAutogradClipAndAdam) {
  NetworkConfig network;
  network.hidden = {16, 8};
  PpoConfig config;
  config.entropy_coef = 0.02;
  expect_same_after_steps(network, 1, config, /*gaussian=*/true);
  network.shared = true;
  network.activation = "relu";
  expect_same_after_steps(network, 2, config, /*gaussian=*/true);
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

// A checkpoint of the removed LibTorch training path (optimizer.pt) is refused by name; the
// one path's checkpoint loads.
TEST(FastActorCritic, ALibTorchPathCheckpointIsRefusedByName) {
  NetworkConfig network;
  network.hidden = {16};
  const auto env = make_env("CartPole-v1", {});
  const PpoConfig ppo;
  Ppo learner(ppo, network, env->observation_space(), env->action_space(), 1, 3);
  const auto dir = std::filesystem::temp_directory_path() / "gammarl_ppo_paths";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  learner.save(dir.string());
  learner.load(dir.string());
  std::filesystem::rename(dir / "optimizer_fast.pt", dir / "optimizer.pt");
  try {
    learner.load(dir.string());
    FAIL() << "a LibTorch-path checkpoint loaded";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("LibTorch training path"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b80bb05"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  network.fast_mlp = false;
  EXPECT_THROW(Ppo(ppo, network, env->observation_space(), env->action_space(), 1, 3), UsageError);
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

// The probes' LibTorch reference, written here: their modules loaded from a probes.pt, valued
// and trained with autograd, clip_grad_norm_ and torch::optim::Adam on the same rollout.
struct ReferenceProbes {
  std::vector<nn::Torso> torsos;
  std::vector<torch::nn::Linear> heads;
  std::vector<std::unique_ptr<torch::optim::Adam>> adams;
  std::vector<int64_t> shape;

  ReferenceProbes(const std::string& file, const std::vector<int64_t>& obs_shape,
                  const NetworkConfig& network, const PpoConfig& ppo, int64_t count)
      : shape(obs_shape) {
    torch::serialize::InputArchive archive;
    archive.load_from(file);
    for (int64_t p = 0; p < count; ++p) {
      torsos.emplace_back(obs_shape, network);
      heads.emplace_back(torsos.back()->out_dim(), 1);
      torch::serialize::InputArchive torso, head;
      archive.read(fmt::format("torso{}", p), torso);
      archive.read(fmt::format("head{}", p), head);
      torsos.back()->load(torso);
      heads.back()->load(head);
      std::vector<torch::Tensor> params = torsos.back()->parameters();
      for (const auto& t : heads.back()->parameters()) params.push_back(t);
      adams.push_back(std::make_unique<torch::optim::Adam>(
          params, torch::optim::AdamOptions(1e-3).eps(ppo.adam_eps)));
    }
  }
  torch::Tensor values(size_t p, std::span<const float> obs) {
    std::vector<int64_t> s{static_cast<int64_t>(obs.size()) /
                           std::accumulate(shape.begin(), shape.end(), int64_t{1},
                                           std::multiplies<>())};
    s.insert(s.end(), shape.begin(), shape.end());
    const torch::Tensor x = torch::from_blob(const_cast<float*>(obs.data()), s);
    return heads[p]->forward(torsos[p]->forward(x)).squeeze(1);
  }
  // One update: the measurement from the values before training, then `epochs` full-batch
  // steps of 0.5 MSE to each probe's GAE returns (ppo.minibatches = 1: the order is moot).
  ProbeMeasurement update(const SyntheticRollout& r, const std::vector<double>& gammas,
                          const PpoConfig& ppo) {
    const auto B = static_cast<size_t>(r.T * r.N), P = heads.size();
    std::vector<float> v(B * P), next(B * P), adv(B * P), ret(B * P);
    for (size_t p = 0; p < P; ++p) {
      torch::NoGradGuard no_grad;
      const torch::Tensor all = values(p, r.obs).contiguous(), last = values(p, r.last).contiguous(),
                          finals = values(p, r.finals).contiguous();
      std::copy_n(all.data_ptr<float>(), B, v.data() + p * B);
      assemble_next_values(r.view(),
                           {std::span<const float>(v).subspan(p * B, B),
                            {last.data_ptr<float>(), static_cast<size_t>(r.N)},
                            {finals.data_ptr<float>(), r.truncated.size()}},
                           std::span(next).subspan(p * B, B));
    }
    ProbeMeasurement out;
    out.measurement = measure_advantages(r.view(), v, next, gammas, ppo.gae_lambda, adv, ret,
                                         dist::solo_process());
    int64_t steps = 0;
    for (int64_t epoch = 0; epoch < ppo.epochs; ++epoch)
      for (size_t p = 0; p < P; ++p) {
        const torch::Tensor target = torch::from_blob(ret.data() + p * B, {static_cast<int64_t>(B)});
        const torch::Tensor loss = 0.5 * (values(p, r.obs) - target).pow(2).mean();
        adams[p]->zero_grad();
        loss.backward();
        std::vector<torch::Tensor> params = torsos[p]->parameters();
        for (const auto& t : heads[p]->parameters()) params.push_back(t);
        torch::nn::utils::clip_grad_norm_(params, ppo.max_grad_norm);
        adams[p]->step();
        out.value_loss += loss.item<double>();
        ++steps;
      }
    out.value_loss /= static_cast<double>(steps);
    return out;
  }
};

void expect_probes_match(const NetworkConfig& network) {
  PpoConfig ppo;
  ppo.minibatches = 1;
  ppo.max_grad_norm = 0.1;  // the clip is active
  const auto& shape = obs_shape_of(network);
  int64_t obs_size = 1;
  for (int64_t d : shape) obs_size *= d;
  const SyntheticRollout rollout(obs_size);
  ValueProbes fast(shape, network, ppo, 2, 9);
  // A file per network kind: CTest runs the mlp and cnn cases at once (ctest -j2).
  const auto file = std::filesystem::temp_directory_path() /
                    ("gammarl_reference_probes_" + network.torso + ".pt");
  fast.save(file.string());
  ReferenceProbes reference(file.string(), shape, network, ppo, 2);
  const std::vector<double> gammas{0.5, 0.99};
  for (int update = 0; update < 4; ++update) {
    const ProbeMeasurement a = reference.update(rollout, gammas, ppo);
    const ProbeMeasurement b = fast.measure_and_train(rollout.view(), gammas, 1e-3);
    for (size_t p = 0; p < 2; ++p)
      EXPECT_NEAR(a.measurement.advantage[p], b.measurement.advantage[p], 1e-4) << update;
    EXPECT_NEAR(a.measurement.td_error_sq, b.measurement.td_error_sq, 1e-4) << update;
    EXPECT_NEAR(a.value_loss, b.value_loss, 1e-4) << update;
    EXPECT_GT(a.value_loss, 0.0);
  }
  // The weights after four updates agree with autograd's.
  fast.save(file.string());
  ReferenceProbes trained(file.string(), shape, network, ppo, 2);
  for (size_t p = 0; p < 2; ++p) {
    const auto x = trained.torsos[p]->parameters(), y = reference.torsos[p]->parameters();
    for (size_t k = 0; k < x.size(); ++k) EXPECT_TRUE(torch::allclose(x[k], y[k], 1e-4, 1e-5)) << p;
    EXPECT_TRUE(torch::allclose(trained.heads[p]->weight, reference.heads[p]->weight, 1e-4, 1e-5));
  }
  std::filesystem::remove(file);
  // A checkpoint of the probes continues exactly.
  ValueProbes resumed(shape, network, ppo, 2, 1234);
  expect_resumes_identically(fast, resumed, rollout, gammas,
                             "gammarl_fast_probes_" + network.torso + ".pt");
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

TEST(FastValueProbes, MlpMatchesLibTorchAndResumesExactly) {
  NetworkConfig network;
  network.hidden = {16, 8};
  expect_probes_match(network);
}

}  // namespace
}  // namespace gammarl::ppo
