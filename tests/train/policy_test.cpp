// TrainedPolicy's values and log-probabilities (Python's Policy.act(return_info=True))
// against the checkpoint's network run through LibTorch here, for a categorical and a
// Gaussian policy whose learning head is not head 0 (the bandit discount keeps one value head
// per arm): the head must be the one the checkpointed schedule learned from last.
#include "gammarl/train/policy.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/torch_io.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "tiny_runs.hpp"

namespace gammarl::train {
namespace {

namespace fs = std::filesystem;

void expect_network_values(RunConfig c, const std::string& name) {
  c.discount.kind = "bandit";
  const fs::path dir = fs::temp_directory_path() / ("gammarl_policy_" + name);
  fs::remove_all(dir);
  ASSERT_TRUE(train(c, tiny::quiet(dir.string())).finished);

  TrainedPolicy policy(dir.string(), 7);
  const std::string checkpoint = policy.checkpoint();
  const auto controller = discount::make_controller(c.discount);
  controller->load_state(read_trainer_state(checkpoint).schedule);
  const int64_t head = controller->learning_head();
  EXPECT_DOUBLE_EQ(policy.gamma(), controller->gamma()) << name;

  const auto env = make_env(c.env);
  const int64_t O = env->observation_space().size(), B = 64;
  const bool gaussian = !env->action_space().is_discrete();
  const int64_t A = gaussian ? env->action_space().size() : env->action_space().n();
  Rng rng(3);
  std::vector<float> obs(static_cast<size_t>(B * O));
  for (float& x : obs) x = static_cast<float>(rng.normal());
  std::vector<int64_t> index(static_cast<size_t>(gaussian ? 0 : B));
  std::vector<float> actions(static_cast<size_t>(gaussian ? B * A : 0)), values(B), log_probs(B);
  policy.act(obs, B, /*greedy=*/false, index, actions, values, log_probs);

  nn::ActorCritic net(env->observation_space().shape(), A,
                      discount::critic_layout(*controller).heads, c.network, gaussian);
  nn::load_torch(net, checkpoint + "/model.pt");
  torch::NoGradGuard no_grad;
  const auto out = net->forward(torch::from_blob(obs.data(), {B, O}, torch::kFloat32));
  ASSERT_GT(out.values.size(1), head);
  ASSERT_NE(head, 0) << name << ": the test needs a learning head other than 0; change the seed";
  int64_t checked = 0;
  for (int64_t b = 0; b < B; ++b) {
    EXPECT_NEAR(values[b], out.values[b][head].item<float>(), 1e-5) << name << " row " << b;
    double expected = 0;
    if (!gaussian) {
      expected = torch::log_softmax(out.logits[b], 0)[index[b]].item<double>();
    } else {
      // The log-density of the sample; only rows whose action was not clipped show it.
      const Space& space = env->action_space();
      bool clipped = false;
      for (int64_t j = 0; j < A; ++j) {
        const float a = actions[b * A + j];
        clipped = clipped || a <= space.low()[j] || a >= space.high()[j];
        const double mu = out.logits[b][j].item<double>();
        const double log_std = net->log_std()[j].item<double>();
        expected += -0.5 * std::pow((a - mu) / std::exp(log_std), 2) - log_std -
                    0.5 * std::log(2 * M_PI);
      }
      if (clipped) continue;
    }
    EXPECT_NEAR(log_probs[b], expected, 1e-4) << name << " row " << b;
    ++checked;
  }
  EXPECT_GT(checked, B / 2) << name;
  fs::remove_all(dir);
}

TEST(TrainedPolicy, ValuesAndLogProbsAreTheCheckpointedNetworks) {
  expect_network_values(tiny::tiny_cartpole(), "categorical");
  RunConfig pendulum = tiny::tiny_ppo_pendulum();
  pendulum.ppo.normalize_observations = false;  // the network sees the observations as given
  pendulum.total_steps = 25 * 4 * 32;  // episodes of 200 steps must end for the bandit to play other arms
  expect_network_values(pendulum, "gaussian");
}

TEST(TrainedPolicy, SacRefusesValuesAndLogProbs) {
  const fs::path dir = fs::temp_directory_path() / "gammarl_policy_sac";
  fs::remove_all(dir);
  ASSERT_TRUE(train(tiny::tiny_sac(), tiny::quiet(dir.string())).finished);
  TrainedPolicy policy(dir.string());
  std::vector<float> obs(3, 0.1f), action(1), value(1), log_prob(1);
  std::vector<int64_t> none;
  policy.act(obs, 1, true, none, action);  // the actions alone are fine
  EXPECT_THROW(policy.act(obs, 1, true, none, action, value, log_prob), UsageError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gammarl::train
