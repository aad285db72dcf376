#pragma once
// The gamma benchmark's statistics (docs/gamma-benchmark.md): for every experiment (task
// variant) whose fixed strategies form a grid of at least three discounts, its landscape (mean
// final against gamma), its best fixed gamma and whether that best is shown above the far end
// of the grid by a paired one-sided test; per strategy and variant, the normalised score,
// the regret against the best fixed gamma and the gamma it ends at; across variants, per
// strategy, Spearman's rank correlation between the gamma it ends at and the variant's best.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gammarl/experiments/report_across_tasks.hpp"

namespace gammarl::experiments {

// The discount of a "fixed-<gamma>" strategy name; NaN for any other name.
double fixed_gamma(const std::string& strategy);

// Spearman's rank correlation (ties, equal up to a relative 1e-9, get their mean rank); NaN
// for fewer than 3 pairs or when either list is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

// The end of the grid farthest from `best` in log-horizon, log(1 / (1 - gamma)): the natural
// scale of a discount (0.5 -> 0.75 doubles the horizon, as 0.99 -> 0.995 does).
double far_end(const std::vector<double>& grid, double best);

// Writes out/landscape.csv, variants.csv, scores.csv, rank.csv and finals.csv and returns the
// report's section on them; "" when no experiment has a grid of three or more fixed gammas.
std::string landscape(const std::vector<TaskFinals>& tasks, const std::filesystem::path& out);

}  // namespace gammarl::experiments
