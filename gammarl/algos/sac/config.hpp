#pragma once
// SAC hyperparameters. Defaults are Stable-Baselines3's SAC (Haarnoja et al. 2018 with
// automatic entropy tuning) unless a config file says otherwise.
#include <cstdint>

#include "gammarl/core/fields.hpp"
#include <string>
#include <vector>

namespace gammarl::sac {

struct SacConfig {
  int64_t num_envs = 1;                   // parallel environments feeding one replay buffer
  int64_t buffer_size = 1000000;          // replay capacity (transitions)
  int64_t learning_starts = 100;          // env steps of uniform random actions before learning
  int64_t batch_size = 256;               // transitions per gradient step
  int64_t train_freq = 1;                 // vector-env steps between training phases
  int64_t gradient_steps = 1;             // gradient steps per training phase
  double learning_rate = 3e-4;            // Adam step size (actor, critics, temperature)
  double tau = 0.005;                     // Polyak factor of the target critics
  std::vector<int64_t> hidden{256, 256};  // widths of the actor's and each critic's layers
  bool relu = true;                       // activation: relu (SB3) or tanh
  double init_alpha = 1.0;                // starting entropy temperature
  bool auto_alpha = true;                 // tune alpha towards the target entropy
  double target_entropy_per_dim = -1.0;   // target entropy = this x action dimensions
  double log_std_min = -20.0;             // clamp of the actor's log standard deviation
  double log_std_max = 2.0;
  int64_t adapt_every = 1000;  // env steps per iteration: schedule update, log row, checkpoint unit
  bool save_replay = true;     // put the replay buffer in checkpoints (exact resume; can be large)
  // Measure the agent's A(gamma) (updates.csv's adv_lo) even for a controller that does not
  // observe it (fixed, progressive): two critic passes more per gradient step.
  bool log_advantage = false;
  // Hindsight Experience Replay (algos/sac/her.hpp), for goal-conditioned environments.
  bool her = false;
  int64_t her_k = 4;                     // relabelled goals per real one: relabel k/(k+1)
  std::string her_strategy = "future";  // future | final | episode
};

// Every field: its [sac] name, doc and what it allows (core/fields.hpp).
void visit_fields(SacConfig& config, FieldVisitor& visitor);
// Throws UsageError naming the bad field.
void validate(const SacConfig& config);
// The config of a SAC that only acts (evaluation, play, export): no replay memory, no HER.
SacConfig for_acting(SacConfig config);

}  // namespace gammarl::sac
