#include "gammarl/experiments/landscape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <set>

#include "gammarl/experiments/aggregate.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLowBest = 0.9, kHighBest = 0.97;  // the two classes of variant

std::string number(double v, int digits = 3) {
  if (std::isnan(v)) return "";
  return fmt::format("{:.{}f}", v, digits);
}

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double log_horizon(double gamma) { return -std::log1p(-gamma); }

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    // Equal up to rounding counts as a tie: a mean of ten 0.85s and one of five differ in
    // the last bit, and a fixed gamma must not look as if it varied.
    const double tolerance = 1e-9 * std::max(1.0, std::abs(v[order[i]]));
    while (j + 1 < order.size() && v[order[j + 1]] - v[order[i]] <= tolerance) ++j;
    const double mean_rank = (static_cast<double>(i + j) / 2.0) + 1.0;
    for (size_t k = i; k <= j; ++k) r[order[k]] = mean_rank;
    i = j + 1;
  }
  return r;
}

// One variant's grid: its fixed gammas in increasing order, with their strategies.
struct Variant {
  const TaskFinals* task = nullptr;
  std::vector<std::pair<double, std::string>> grid;
  double best_gamma = kNaN, worst_gamma = kNaN, far_gamma = kNaN;
  std::string best, worst, far;
  PairedDifference difference;
  bool separated = false;
};

std::string class_of(double best_gamma) {
  return best_gamma <= kLowBest ? "low" : best_gamma >= kHighBest ? "high" : "middle";
}

// The grid's best gamma per task (highest mean final) from resampled fixed-gamma finals:
// fixed[k][task] are gamma grid[k]'s finals on that task.
std::vector<double> best_per_task(const std::vector<ScoresByTask>& fixed,
                                  const std::vector<double>& grid, size_t tasks) {
  std::vector<double> best(tasks, kNaN);
  for (size_t t = 0; t < tasks; ++t) {
    double top = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < grid.size(); ++k) {
      const double m = mean_of(fixed[k][t]);
      if (m > top) {
        top = m;
        best[t] = grid[k];
      }
    }
  }
  return best;
}

}  // namespace

double fixed_gamma(const std::string& strategy) {
  if (strategy.rfind("fixed-", 0) != 0) return kNaN;
  const char* text = strategy.c_str() + 6;
  char* end = nullptr;
  const double g = std::strtod(text, &end);
  return (end != text && *end == '\0') ? g : kNaN;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3) return kNaN;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mx = mean_of(rx), my = mean_of(ry);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0 || syy == 0) return kNaN;  // a constant list: one tie group
  return sxy / std::sqrt(sxx * syy);
}

double far_end(const std::vector<double>& grid, double best) {
  double far = kNaN, distance = -1;
  for (double g : grid) {
    const double d = std::abs(log_horizon(g) - log_horizon(best));
    if (d > distance) {
      distance = d;
      far = g;
    }
  }
  return far;
}

std::string landscape(const std::vector<TaskFinals>& tasks, const fs::path& out) {
  std::vector<Variant> variants;
  for (const TaskFinals& t : tasks) {
    Variant v;
    v.task = &t;
    for (const auto& [strategy, by_seed] : t.final_by_seed)
      if (!std::isnan(fixed_gamma(strategy)) && !by_seed.empty())
        v.grid.emplace_back(fixed_gamma(strategy), strategy);
    if (v.grid.size() < 3) continue;
    std::sort(v.grid.begin(), v.grid.end());
    double best_mean = -std::numeric_limits<double>::infinity();
    double worst_mean = std::numeric_limits<double>::infinity();
    for (const auto& [g, s] : v.grid) {
      const double m = mean_of(t.finals(s));
      if (m > best_mean) best_mean = m, v.best_gamma = g, v.best = s;
      if (m < worst_mean) worst_mean = m, v.worst_gamma = g, v.worst = s;
    }
    std::vector<double> gammas;
    for (const auto& [g, s] : v.grid) gammas.push_back(g);
    v.far_gamma = far_end(gammas, v.best_gamma);
    for (const auto& [g, s] : v.grid)
      if (g == v.far_gamma) v.far = s;
    // Paired by seed, best minus far end; "separated" is the one-sided test at alpha 0.05
    // (the 90% interval's lower end above 0), as the report's other one-sided verdicts.
    std::vector<double> best_runs, far_runs;
    const auto& far_by_seed = t.final_by_seed.at(v.far);
    for (const auto& [seed, value] : t.final_by_seed.at(v.best))
      if (far_by_seed.count(seed)) {
        best_runs.push_back(value);
        far_runs.push_back(far_by_seed.at(seed));
      }
    v.difference = paired_difference(best_runs, far_runs);
    v.separated = v.best != v.far && paired_verdict(v.difference, 0.0).better;
    variants.push_back(v);
  }
  if (variants.empty()) return "";

  std::ofstream land(out / "landscape.csv"), var(out / "variants.csv"), scores(out / "scores.csv"),
      rank(out / "rank.csv"), finals(out / "finals.csv");
  // Every run's final and ending gamma: enough to score a new method against this landscape
  // (and to redo every statistic here) without the run folders.
  finals << "variant,strategy,seed,final,gamma_end\n";
  for (const Variant& v : variants)
    for (const auto& [strategy, by_seed] : v.task->final_by_seed)
      for (const auto& [seed, value] : by_seed) {
        const auto g = v.task->gamma_by_seed.find(strategy);
        const double gamma =
            g != v.task->gamma_by_seed.end() && g->second.count(seed) ? g->second.at(seed) : kNaN;
        finals << fmt::format("{},{},{},{},{}\n", v.task->name, strategy, seed, number(value, 6),
                              number(gamma, 6));
      }
  land << "variant,gamma,strategy,runs,mean,lo,hi,best\n";
  var << "variant,metric,best_gamma,best_mean,worst_gamma,worst_mean,far_gamma,far_mean,"
         "pairs,difference,lo90,hi90,separated,class,run_seconds\n";
  scores << "variant,strategy,runs,mean_final,normalised,regret,normalised_regret,gamma_end,"
            "gamma_end_min,gamma_end_max\n";
  rank << "strategy,variants,spearman,lo,hi,resamples,seed\n";
  int low = 0, low_separated = 0, high = 0, high_separated = 0, middle = 0;
  double total_seconds = 0;
  std::string table =
      "| variant | best fixed gamma | its mean final | far end | best - far end (paired) [90%] | "
      "shown above it (one-sided, alpha 0.05) | worst fixed gamma | training time (s, summed) |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const Variant& v : variants) {
    const TaskFinals& t = *v.task;
    for (const auto& [g, s] : v.grid) {
      const MeanInterval m = mean_interval(t.finals(s));
      land << fmt::format("{},{},{},{},{},{},{},{}\n", t.name, g, s, m.n, number(m.mean, 6),
                          number(m.lo, 6), number(m.hi, 6), s == v.best ? 1 : 0);
    }
    const double best_mean = mean_of(t.finals(v.best)), worst_mean = mean_of(t.finals(v.worst));
    const std::string cls = class_of(v.best_gamma);
    (cls == "low" ? low : cls == "high" ? high : middle) += 1;
    if (cls == "low" && v.separated) ++low_separated;
    if (cls == "high" && v.separated) ++high_separated;
    total_seconds += t.run_seconds;
    var << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t.name, t.metric,
                       v.best_gamma, number(best_mean, 6), v.worst_gamma, number(worst_mean, 6),
                       v.far_gamma, number(mean_of(t.finals(v.far)), 6), v.difference.n,
                       number(v.difference.mean, 6), number(v.difference.lo90, 6),
                       number(v.difference.hi90, 6), v.separated ? 1 : 0, cls,
                       number(t.run_seconds, 1));
    table += fmt::format("| {} | {} | {} | {} | {} [{}, {}] ({} seeds) | {} | {} | {} |\n", t.name,
                         v.best_gamma, number(best_mean), v.far_gamma, number(v.difference.mean),
                         number(v.difference.lo90), number(v.difference.hi90), v.difference.n,
                         v.separated ? "yes" : "no", v.worst_gamma, number(t.run_seconds, 0));
    for (const auto& [strategy, by_seed] : t.final_by_seed) {
      const std::vector<double> finals = t.finals(strategy), gammas = t.gammas(strategy);
      const double m = mean_of(finals);
      const double norm = normalised_score(m, worst_mean, best_mean);
      scores << fmt::format(
          "{},{},{},{},{},{},{},{},{},{}\n", t.name, strategy, finals.size(), number(m, 6),
          number(norm, 6), number(best_mean - m, 6), number(1.0 - norm, 6),
          number(mean_of(gammas), 6),
          gammas.empty() ? "" : number(*std::min_element(gammas.begin(), gammas.end()), 6),
          gammas.empty() ? "" : number(*std::max_element(gammas.begin(), gammas.end()), 6));
    }
  }

  // Rank correlation per strategy present in every variant, over a grid common to all.
  std::set<double> common;
  for (const auto& [g, s] : variants.front().grid) common.insert(g);
  for (const Variant& v : variants) {
    std::set<double> here;
    for (const auto& [g, s] : v.grid) here.insert(g);
    std::set<double> both;
    std::set_intersection(common.begin(), common.end(), here.begin(), here.end(),
                          std::inserter(both, both.begin()));
    common = both;
  }
  const std::vector<double> grid(common.begin(), common.end());
  std::string ranks_md =
      "| strategy | mean normalised score over variants | mean normalised regret | Spearman "
      "rank correlation, ending gamma vs best fixed gamma [95%] |\n|---|---|---|---|\n";
  for (const auto& [strategy, unused] : variants.front().task->final_by_seed) {
    if (!std::all_of(variants.begin(), variants.end(),
                     [&](const Variant& v) { return !v.task->finals(strategy).empty(); }))
      continue;
    // Over the variants where the grid's finals differ at all (else no score is defined).
    std::vector<double> norms;
    for (const Variant& v : variants) {
      const TaskFinals& t = *v.task;
      const double n = normalised_score(mean_of(t.finals(strategy)), mean_of(t.finals(v.worst)),
                                        mean_of(t.finals(v.best)));
      if (std::isfinite(n)) norms.push_back(n);
    }
    const double norm_mean = mean_of(norms);
    // Groups: the strategy's ending gammas per variant, then each common grid gamma's finals.
    std::vector<ScoresByTask> groups(1 + grid.size());
    bool has_gammas = true;
    for (const Variant& v : variants) {
      const TaskFinals& t = *v.task;
      groups[0].push_back(t.gammas(strategy));
      if (groups[0].back().empty()) has_gammas = false;
      for (size_t k = 0; k < grid.size(); ++k)
        for (const auto& [g, s] : v.grid)
          if (g == grid[k]) groups[1 + k].push_back(t.finals(s));
    }
    BootstrapEstimate rho;
    if (has_gammas && grid.size() >= 3) {
      const size_t n = variants.size();
      rho = stratified_bootstrap(groups, [&](const std::vector<ScoresByTask>& g) {
        std::vector<double> ending(n);
        for (size_t t = 0; t < n; ++t) ending[t] = mean_of(g[0][t]);
        const std::vector<ScoresByTask> fixed(g.begin() + 1, g.end());
        return spearman(ending, best_per_task(fixed, grid, n));
      });
    }
    rank << fmt::format("{},{},{},{},{},{},{}\n", strategy, variants.size(), number(rho.estimate, 6),
                        number(rho.lo, 6), number(rho.hi, 6), kBootstrapResamples, kBootstrapSeed);
    const std::string rho_text =
        std::isnan(rho.estimate)
            ? (variants.size() < 3 ? "n/a (fewer than 3 variants)"
                                   : "n/a (its ending gamma does not vary)")
            : fmt::format("{} [{}, {}]", number(rho.estimate), number(rho.lo), number(rho.hi));
    ranks_md += fmt::format("| {} | {} | {} | {} |\n", strategy, number(norm_mean),
                            number(1.0 - norm_mean), rho_text);
  }

  return fmt::format(
             "## The gamma benchmark ({} variants with a grid of fixed gammas)\n\n"
             "Spread of the landscape: the best fixed gamma is <= {} in {} variants ({} of them "
             "shown above the far end of the grid), >= {} in {} ({} shown), in between in {}. "
             "Far end: the grid's gamma farthest from the best in log-horizon, log 1/(1 - "
             "gamma); shown above it: the paired difference's 90% interval lies above 0 (a "
             "one-sided test at alpha 0.05). Run time, all variants: {} s of training (the "
             "runs' timing.csv, summed; at 2 runs at a time, about half that in wall time). Files: landscape.csv, "
             "variants.csv, scores.csv (per variant and strategy: normalised score, regret, "
             "ending gamma), rank.csv, finals.csv (every run's final and ending gamma).\n\n",
             variants.size(), kLowBest, low, low_separated, kHighBest, high, high_separated,
             middle, number(total_seconds, 0)) +
         table +
         "\nPer strategy, across variants: the mean of its normalised score (0 = the "
         "variant's worst fixed gamma, 1 = its best), and Spearman's rank correlation between "
         "the gamma it ends at (mean over its runs) and the variant's best fixed gamma; 1: it "
         "ends higher exactly where a higher gamma is best. [95%]: stratified bootstrap, runs "
         "redrawn within each variant (the best fixed gamma recomputed in each resample), " +
         fmt::format("{} resamples, seed {}.\n\n", kBootstrapResamples, kBootstrapSeed) +
         ranks_md + "\n";
}

}  // namespace gammarl::experiments
