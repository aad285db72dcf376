#pragma once
// An environment of your own, in C++: a corridor of `length` cells. The agent starts at the
// left end and moves left or right (with probability `slip` the other way); reaching the
// right end pays 1 and ends the episode, every other step costs 0.01. The observation is the
// cell, one-hot. Used by both examples: train_corridor.cpp (the library API) and
// corridor_plugin.cpp (a plug-in for the gammarl command line).
#include <gammarl/core/env.hpp>
#include <gammarl/core/options.hpp>

#include <algorithm>
#include <stdexcept>

namespace corridor {

struct Config {
  int64_t length = 8;
  double slip = 0.1;

  // Every option is checked, with a message naming it (gammarl's OptionReader), and listed
  // by `gammarl envs corridor`.
  static Config from_options(const gammarl::Options& options) {
    gammarl::OptionReader reader(options, "corridor");
    Config c;
    c.length = reader.get_int("length", c.length, 2, 1000, "cells in the corridor");
    c.slip = reader.get_double("slip", c.slip, 0.0, 1.0, "probability that a move goes the other way");
    reader.finish();
    return c;
  }
};

class Corridor final : public gammarl::Env {
 public:
  explicit Corridor(const Config& config)
      : Env(gammarl::Space::box({config.length}, 0.0f, 1.0f), gammarl::Space::discrete(2),
            4 * config.length),
        config_(config) {}

 protected:
  void reset_impl(std::span<float> observation) override {
    cell_ = 0;
    write(observation);
  }
  gammarl::StepResult step_impl(const gammarl::Action& action, std::span<float> observation) override {
    if (action.index != 0 && action.index != 1) throw std::out_of_range("corridor: action must be 0 or 1");
    int64_t move = action.index == 1 ? 1 : -1;
    if (rng().uniform() < config_.slip) move = -move;  // the Env's own generator: seeded, saved
    cell_ = std::clamp<int64_t>(cell_ + move, 0, config_.length - 1);
    write(observation);
    gammarl::StepResult r;
    r.terminated = cell_ == config_.length - 1;
    r.reward = r.terminated ? 1.0 : -0.01;
    return r;
  }
  // The state a checkpoint needs beyond what the base saves (the generator, the counters).
  void save_impl(gammarl::StateWriter& out) const override { out.write(cell_); }
  void load_impl(gammarl::StateReader& in) override { cell_ = in.read<int64_t>(); }

 private:
  void write(std::span<float> observation) const {
    std::fill(observation.begin(), observation.end(), 0.0f);
    observation[static_cast<size_t>(cell_)] = 1.0f;
  }
  Config config_;
  int64_t cell_ = 0;
};

}  // namespace corridor
