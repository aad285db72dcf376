#pragma once
// The aggregates across the experiments (tasks) of one report, after Agarwal et al., NeurIPS
// 2021 ("Deep RL at the Edge of the Statistical Precipice"; the statistics themselves are in
// aggregate.hpp): per run, the normalised score (0 = the task's worst fixed gamma's mean
// final, 1 = its best's); per strategy, the IQM of all its runs pooled and the probability of
// improvement over each task's best fixed gamma, both with 95% stratified-bootstrap
// intervals; the performance profiles.
#include <filesystem>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace gammarl::experiments {

// One experiment's finals, for the aggregates across tasks.
struct TaskFinals {
  std::string name, best_fixed;
  double worst = std::numeric_limits<double>::quiet_NaN();  // mean final of the worst fixed gamma
  double best = std::numeric_limits<double>::quiet_NaN();   // and of the best
  std::map<std::string, std::vector<double>> finals;  // strategy -> its runs' finals
  // For the gamma benchmark (landscape.hpp): finals and ending gammas by seed, for pairing.
  std::map<std::string, std::map<uint64_t, double>> final_by_seed, gamma_by_seed;
  double run_seconds = 0;  // the sweep's runs' wall time, summed (sweep_timing.csv)
  std::string metric;
};

// Writes out/aggregate.csv and out/profile.csv and returns report.md's section on them; ""
// when no task has fixed gammas that end apart. Strategies that lack a task are left out.
std::string across_tasks(const std::vector<TaskFinals>& tasks, const std::filesystem::path& out);

}  // namespace gammarl::experiments
