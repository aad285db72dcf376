#pragma once
// PPO hyperparameters. Defaults are CleanRL's ppo.py (Huang et al. 2022, "The 37
// implementation details of PPO") unless a config file says otherwise.
#include <cstdint>

#include "gammarl/core/fields.hpp"

namespace gammarl::ppo {

struct PpoConfig {
  int64_t num_envs = 4;              // parallel agents sharing one network (paper: parallel PPO)
  int64_t rollout_steps = 128;       // steps per env between updates
  int64_t epochs = 4;                // passes over each rollout
  int64_t minibatches = 4;           // minibatches per pass
  double learning_rate = 2.5e-4;     // Adam step size
  bool anneal_lr = true;             // decay the learning rate linearly to 0 over the run
  double adam_eps = 1e-5;            // Adam epsilon
  double gae_lambda = 0.95;          // GAE lambda
  double clip = 0.2;                 // surrogate clipping range
  bool clip_value = true;            // clip the value update to +-clip around the old value
  double value_coef = 0.5;           // weight of the value loss
  double entropy_coef = 0.01;        // weight of the entropy bonus
  double max_grad_norm = 0.5;        // global gradient-norm clipping
  bool normalize_advantages = true;  // per-minibatch advantage normalisation
  double target_kl = 0.0;            // stop an update's epochs when approx KL exceeds this (0: off)
  // ppo/normalization.hpp (CleanRL's ppo_continuous_action normalises both)
  bool normalize_observations = false;  // running mean / std of the observations
  bool normalize_rewards = false;       // scale rewards by the running std of the discounted return
  double clip_observations = 10.0;      // normalised observations are clipped to +-this
  double clip_rewards = 10.0;           // scaled rewards are clipped to +-this
};

// Every field: its [ppo] name, doc and what it allows (core/fields.hpp).
void visit_fields(PpoConfig& config, FieldVisitor& visitor);
// Throws UsageError naming the bad field.
void validate(const PpoConfig& config);

}  // namespace gammarl::ppo
