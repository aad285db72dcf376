#include "gammarl/algos/ppo/config.hpp"

#include <fmt/format.h>

#include <limits>

#include "gammarl/core/error.hpp"

namespace gammarl::ppo {

void visit_fields(PpoConfig& p, FieldVisitor& v) {
  const Allowed positive = above(0.0, "a positive number");
  v.section("ppo", "PPO with parallel agents (defaults: CleanRL's ppo.py)");
  v.field("num_envs", p.num_envs, "parallel agents sharing one network", positive_integer());
  v.field("rollout_steps", p.rollout_steps, "steps per environment between updates",
          positive_integer());
  v.field("epochs", p.epochs, "passes over each rollout", positive_integer());
  v.field("minibatches", p.minibatches, "minibatches per pass",
          at_least(1, "an integer in [1, num_envs x rollout_steps]"));
  v.field("learning_rate", p.learning_rate, "Adam step size",
          {"a positive number that fits a float",
           [](double x) { return x > 0 && x <= std::numeric_limits<float>::max(); },
           {}});
  v.field("anneal_lr", p.anneal_lr, "decay the learning rate linearly to 0 over the run");
  v.field("adam_eps", p.adam_eps, "Adam epsilon", positive);
  v.field("gae_lambda", p.gae_lambda, "GAE lambda", in_range(0, 1, true, "a number in [0, 1]"));
  v.field("clip", p.clip, "surrogate clipping range", positive);
  v.field("clip_value", p.clip_value, "clip the value update around the old value");
  v.field("value_coef", p.value_coef, "weight of the value loss", at_least(0, "a number >= 0"));
  v.field("entropy_coef", p.entropy_coef, "weight of the entropy bonus",
          at_least(0, "a number >= 0"));
  v.field("max_grad_norm", p.max_grad_norm, "global gradient-norm clip", positive);
  v.field("normalize_advantages", p.normalize_advantages, "normalise advantages per minibatch");
  v.field("target_kl", p.target_kl, "stop an update's epochs when approx KL exceeds this (0: off)",
          at_least(0, "a number >= 0 (0: off)"));
  v.field("normalize_observations", p.normalize_observations,
          "normalise observations by their running mean and std (saved in checkpoints)");
  v.field("normalize_rewards", p.normalize_rewards,
          "scale rewards by the running std of the discounted return (at the learning gamma)");
  v.field("clip_observations", p.clip_observations, "clip normalised observations to +-this",
          positive);
  v.field("clip_rewards", p.clip_rewards, "clip scaled rewards to +-this", positive);
}

void validate(const PpoConfig& c) {
  check_fields(c, visit_fields);
  if (c.minibatches > c.num_envs * c.rollout_steps)
    throw FieldError("ppo.minibatches",
                     fmt::format("ppo.minibatches = {} is invalid: expected an integer in [1, "
                                 "num_envs x rollout_steps]",
                                 c.minibatches));
}

}  // namespace gammarl::ppo
