#include "gammarl/experiments/report_across_tasks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "gammarl/experiments/aggregate.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

std::string number(double v, int digits = 3) {  // as the report's tables write numbers
  if (std::isnan(v)) return "";
  return fmt::format("{:.{}f}", v, digits);
}

}  // namespace

std::string across_tasks(const std::vector<TaskFinals>& all, const fs::path& out) {
  std::vector<const TaskFinals*> tasks;
  for (const TaskFinals& t : all)
    if (!std::isnan(normalised_score(t.best, t.worst, t.best))) tasks.push_back(&t);
  if (tasks.empty()) return "";
  const auto scores_of = [&](const std::string& strategy) {
    ScoresByTask scores;
    for (const TaskFinals* t : tasks) {
      scores.emplace_back();
      for (double f : t->finals(strategy))
        scores.back().push_back(normalised_score(f, t->worst, t->best));
    }
    return scores;
  };
  ScoresByTask reference;  // each task's best fixed gamma
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (!tasks[i]->has(tasks[i]->best_fixed)) return "";
    reference.emplace_back();
    for (double f : tasks[i]->finals(tasks[i]->best_fixed))
      reference.back().push_back(normalised_score(f, tasks[i]->worst, tasks[i]->best));
  }
  std::ofstream csv(out / "aggregate.csv"), profile(out / "profile.csv");
  csv << "strategy,tasks,runs,iqm,iqm_lo,iqm_hi,p_improvement,p_improvement_lo,"
         "p_improvement_hi,resamples,seed\n";
  profile << "strategy,tau,fraction,lo,hi\n";
  std::string md = fmt::format(
      "## Across tasks ({} experiments)\n\nNormalised final score per run: 0 = the task's worst "
      "fixed gamma's mean final, 1 = its best's. IQM: the mean of the middle 50% of all runs "
      "of all tasks, pooled; P(improvement): the probability that a run of the strategy ends "
      "above a run of the task's best fixed gamma (Mann-Whitney U / (n m)), averaged over "
      "tasks; [95%]: stratified bootstrap (runs redrawn within each task), {} resamples, seed "
      "{} (Agarwal et al. 2021). Performance profiles: profile.csv.\n\n"
      "| strategy | runs | IQM normalised [95%] | P(improvement over the best fixed) [95%] |\n"
      "|---|---|---|---|\n",
      tasks.size(), kBootstrapResamples, kBootstrapSeed);
  for (const auto& [strategy, unused] : tasks.front()->final_by_seed) {
    if (!std::all_of(tasks.begin(), tasks.end(),
                     [&](const TaskFinals* t) { return t->has(strategy); }))
      continue;
    const ScoresByTask scores = scores_of(strategy);
    size_t runs = 0;
    for (const auto& task : scores) runs += task.size();
    const BootstrapEstimate iqm = stratified_bootstrap(
        {scores}, [](const std::vector<ScoresByTask>& g) { return pooled_iqm(g[0]); });
    const BootstrapEstimate improvement = stratified_bootstrap(
        {scores, reference},
        [](const std::vector<ScoresByTask>& g) { return probability_of_improvement(g[0], g[1]); });
    csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", strategy, tasks.size(), runs,
                       number(iqm.estimate, 6), number(iqm.lo, 6), number(iqm.hi, 6),
                       number(improvement.estimate, 6), number(improvement.lo, 6),
                       number(improvement.hi, 6), kBootstrapResamples, kBootstrapSeed);
    md += fmt::format("| {} | {} | {} [{}, {}] | {} [{}, {}] |\n", strategy, runs,
                      number(iqm.estimate), number(iqm.lo), number(iqm.hi),
                      number(improvement.estimate), number(improvement.lo), number(improvement.hi));
    for (int i = 0; i <= 60; ++i) {  // tau from -1 to 2 in steps of 0.05
      const double tau = -1.0 + 0.05 * i;
      const BootstrapEstimate p = stratified_bootstrap(
          {scores},
          [tau](const std::vector<ScoresByTask>& g) { return profile_fraction(g[0], tau); });
      profile << fmt::format("{},{},{},{},{}\n", strategy, number(tau, 2), number(p.estimate, 6),
                             number(p.lo, 6), number(p.hi, 6));
    }
  }
  return md + "\n";
}

}  // namespace gammarl::experiments
