// The corridor registered with one call and trained through the library API:
//
//   ./train_corridor [OUT]
//
// It trains PPO with a fixed discount of 0.99 for 20k steps and prints the mean return of
// the first and the last 20 episodes.
#include <gammarl/core/registry.hpp>
#include <gammarl/train/run_config.hpp>
#include <gammarl/train/trainer.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "corridor.hpp"

int main(int argc, char** argv) {
  gammarl::register_env({"corridor", "a corridor of cells: walk right to the end",
                         [](const gammarl::Options& options) {
                           return std::make_unique<corridor::Corridor>(
                               corridor::Config::from_options(options));
                         }});
  // A config is TOML text (or a file: load_run_config); fields not given take their defaults.
  const std::string config_text = R"(
[run]
algo = "ppo"
env = "corridor"
total_steps = 20000
[env]
length = 8
[discount]
kind = "fixed"
gamma = 0.99
)";
  gammarl::train::TrainOptions options;
  options.run_dir = argc > 1 ? argv[1] : "runs/corridor";
  options.progress = false;
  try {
    const auto config = gammarl::train::parse_run_config(config_text, "train_corridor.cpp");
    const auto summary = gammarl::train::train(config, options);
    std::printf("trained %lld steps, %lld episodes, finished: %s\n",
                static_cast<long long>(summary.env_steps), static_cast<long long>(summary.episodes),
                summary.finished ? "yes" : "no");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "train_corridor: %s\n", e.what());
    return 1;
  }
  // episodes.csv: episode, env_steps, env, return, length, terminated, ...
  std::ifstream csv(options.run_dir + "/episodes.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<double> returns;
  while (std::getline(csv, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (int column = 0; column < 4 && std::getline(cells, cell, ','); ++column)
      if (column == 3) returns.push_back(std::stod(cell));
  }
  if (returns.size() < 40) return 1;
  double first = 0, last = 0;
  for (size_t i = 0; i < 20; ++i) first += returns[i] / 20, last += returns[returns.size() - 1 - i] / 20;
  std::printf("mean return: first 20 episodes %.3f, last 20 %.3f (best possible %.3f)\n", first,
              last, 1.0 - 0.01 * 6);
  return 0;
}
