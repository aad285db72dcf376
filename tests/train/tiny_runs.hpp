#pragma once
// Tiny runs shared by the trainer and reliability tests: a few updates each, so a test that
// trains, interrupts and resumes takes well under a second.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gammarl/train/trainer.hpp"

namespace gammarl::train::tiny {

inline std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A tiny CartPole run: 6 updates of 4 envs x 32 steps, adaptive discount (two value heads).
inline RunConfig tiny_cartpole() {
  RunConfig c;
  c.env = "CartPole-v1";
  c.total_steps = 6 * 4 * 32;
  c.env_threads = 1;
  c.checkpoint_every = 2;
  c.ppo.rollout_steps = 32;
  c.ppo.minibatches = 2;
  c.ppo.epochs = 2;
  c.network.hidden = {16};
  c.discount.kind = "adaptive";
  return c;
}

// A tiny PPO run on Pendulum (a diagonal Gaussian policy): 6 updates of 4 envs x 32 steps,
// adaptive discount, observations and rewards normalised (their statistics are checkpointed).
inline RunConfig tiny_ppo_pendulum() {
  RunConfig c = tiny_cartpole();
  c.env = "Pendulum-v1";
  c.network.shared = false;
  c.ppo.normalize_observations = true;
  c.ppo.normalize_rewards = true;
  return c;
}

// A tiny SAC run on Pendulum: 6 iterations of 100 steps, learning from step 100, adaptive
// discount (two Q heads per critic).
inline RunConfig tiny_sac(const std::string& env = "Pendulum-v1") {
  RunConfig c;
  c.algo = "sac";
  c.env = env;
  c.total_steps = 600;
  c.env_threads = 1;
  c.checkpoint_every = 2;
  c.sac.adapt_every = 100;
  c.sac.learning_starts = 100;
  c.sac.batch_size = 32;
  c.sac.buffer_size = 1000;
  c.sac.hidden = {16, 16};
  c.discount.kind = "adaptive";
  return c;
}

// Options of a quiet run in `dir`, stopping (with a checkpoint) after `stop_after` updates.
inline TrainOptions quiet(const std::string& dir, int64_t stop_after = -1) {
  TrainOptions o;
  o.run_dir = dir;
  o.progress = false;
  o.stop_after_updates = stop_after;
  return o;
}

}  // namespace gammarl::train::tiny
