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
  // strategy -> seed -> its run's final, and the gamma it ended at (seeds pair runs).
  std::map<std::string, std::map<uint64_t, double>> final_by_seed, gamma_by_seed;
  double run_seconds = 0;  // the runs' training time, summed (each run's timing.csv)
  std::string metric;

  bool has(const std::string& strategy) const { return final_by_seed.count(strategy) > 0; }
  // A strategy's finals (or ending gammas) in seed order; empty when it has none.
  std::vector<double> finals(const std::string& strategy) const {
    return values(final_by_seed, strategy);
  }
  std::vector<double> gammas(const std::string& strategy) const {
    return values(gamma_by_seed, strategy);
  }

 private:
  static std::vector<double> values(const std::map<std::string, std::map<uint64_t, double>>& m,
                                    const std::string& strategy) {
    std::vector<double> out;
    if (const auto it = m.find(strategy); it != m.end())
      for (const auto& [seed, value] : it->second) out.push_back(value);
    return out;
  }
};

// Writes out/aggregate.csv and out/profile.csv and returns report.md's section on them; ""
// when no task has fixed gammas that end apart. Strategies that lack a task are left out.
std::string across_tasks(const std::vector<TaskFinals>& tasks, const std::filesystem::path& out);

}  // namespace gammarl::experiments
