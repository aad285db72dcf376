#include "gammarl/algos/sac/config.hpp"

#include <fmt/format.h>

#include <limits>

#include "gammarl/core/error.hpp"

namespace gammarl::sac {

void visit_fields(SacConfig& s, FieldVisitor& v) {
  v.section("sac", "Soft Actor-Critic with experience replay (defaults: Stable-Baselines3)");
  v.field("num_envs", s.num_envs, "parallel environments feeding one replay buffer",
          positive_integer());
  v.field("buffer_size", s.buffer_size, "replay capacity (transitions)", positive_integer());
  v.field("learning_starts", s.learning_starts,
          "environment steps of uniform random actions before learning",
          at_least(0, "an integer >= 0"));
  v.field("batch_size", s.batch_size, "transitions per gradient step", positive_integer());
  v.field("train_freq", s.train_freq, "vector-env steps between training phases",
          positive_integer());
  v.field("gradient_steps", s.gradient_steps, "gradient steps per training phase",
          positive_integer());
  v.field("learning_rate", s.learning_rate, "Adam step size (actor, critics, temperature)",
          {"a positive number that fits a float",
           [](double x) { return x > 0 && x <= std::numeric_limits<float>::max(); },
           {}});
  v.field("tau", s.tau, "Polyak factor of the target critics",
          open_closed(0, 1, "a number in (0, 1]"));
  v.field("hidden", s.hidden, "widths of the actor's and each critic's layers",
          positive_integer());
  v.field("relu", s.relu, "relu activations (else tanh)");
  v.field("init_alpha", s.init_alpha, "starting entropy temperature",
          above(0, "a positive number"));
  v.field("auto_alpha", s.auto_alpha, "tune the temperature towards the target entropy");
  v.field("target_entropy_per_dim", s.target_entropy_per_dim,
          "target entropy = this x action dimensions");
  v.field("log_std_min", s.log_std_min, "lower clamp of the actor's log standard deviation");
  v.field("log_std_max", s.log_std_max, "upper clamp of the actor's log standard deviation");
  v.field("adapt_every", s.adapt_every,
          "environment steps per iteration: one schedule update, log row and checkpoint unit",
          positive_integer());
  v.field("save_replay", s.save_replay,
          "put the replay buffer in checkpoints (exact resume; up to buffer_size x (2 obs + "
          "action + 2) floats)");
  v.field("log_advantage", s.log_advantage,
          "measure the agent's A(gamma) (updates.csv's adv_lo) also for a discount that does "
          "not observe it (fixed, progressive): two critic passes more per gradient step, ~11% "
          "of a 64x64 Pendulum step");
  v.field("her", s.her,
          "Hindsight Experience Replay: relabel sampled transitions with achieved goals "
          "(goal-conditioned environments)");
  v.field("her_k", s.her_k, "HER: relabelled goals per real one (relabel k/(k+1) of a batch)",
          at_least(0, "an integer >= 0"));
  v.field("her_strategy", s.her_strategy, "HER: future, final or episode",
          one_of({"future", "final", "episode"}));
}

void validate(const SacConfig& c) {
  check_fields(c, visit_fields);
  if (!(c.log_std_min < c.log_std_max))
    throw FieldError("sac.log_std_min",
                     fmt::format("sac.log_std_min = {} is invalid: expected a number below "
                                 "sac.log_std_max ({})",
                                 c.log_std_min, c.log_std_max));
  if (c.hidden.empty())
    throw FieldError("sac.hidden", "sac.hidden = [] is invalid: expected at least one layer width");
}

SacConfig for_acting(SacConfig config) {
  config.buffer_size = 1;
  config.her = false;
  return config;
}

}  // namespace gammarl::sac
