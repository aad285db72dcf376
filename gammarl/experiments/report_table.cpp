#include "gammarl/experiments/report_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gammarl::experiments {
namespace fs = std::filesystem;

std::string number(double v, int digits) {
  if (std::isnan(v)) return "";
  return fmt::format("{:.{}f}", v, digits);
}

bool is_fixed(const std::string& strategy) { return strategy.rfind("fixed-", 0) == 0; }

// One line of the table of final performance.
Row table_row(const StrategyData& d) {
  Row row;
  row.strategy = d.name;
  row.runs = static_cast<int64_t>(d.runs.size());
  std::vector<double> finals, gammas, frozen;
  double episode_sum = 0, episode_count = 0;
  for (const Run& r : d.runs) {
    row.finished += r.finished ? 1 : 0;
    const double f = final_value(r.metric, 0.1);
    finals.push_back(f);
    row.final_by_seed[r.seed] = f;
    if (std::isnan(row.best_final) || f > row.best_final) {
      row.best_final = f;
      row.best_seed = r.seed;
    }
    for (double v : r.metric) {
      if (std::isnan(row.max_episode) || v > row.max_episode) row.max_episode = v;
      episode_sum += v;
      episode_count += 1;
    }
    if (!std::isnan(r.final_gamma)) {
      gammas.push_back(r.final_gamma);
      row.gamma_by_seed[r.seed] = r.final_gamma;
    }
    // Fixed schedules are frozen from the start; only the adaptive one stops adapting.
    if (d.name == "adaptive" && r.frozen_at_update >= 0)
      frozen.push_back(static_cast<double>(r.frozen_at_update));
  }
  row.final = mean_interval(finals);
  row.mean_episode = episode_count > 0 ? episode_sum / episode_count : kNaN;
  row.gamma_end = mean_interval(gammas);
  if (!gammas.empty()) {
    row.gamma_min = *std::min_element(gammas.begin(), gammas.end());
    row.gamma_max = *std::max_element(gammas.begin(), gammas.end());
  }
  if (!frozen.empty()) row.frozen_at = mean_interval(frozen).mean;
  return row;
}

// The fixed strategy with the highest mean final performance (nullptr: no fixed runs).
const Row* best_fixed(const std::vector<Row>& rows) {
  const Row* best = nullptr;
  for (const Row& r : rows)
    if (r.runs > 0 && is_fixed(r.strategy) && (!best || r.final.mean > best->final.mean)) best = &r;
  return best;
}

namespace {
// Paired by seed: only the seeds both strategies ran (same seed = same environment seeds), so
// the seed-to-seed spread they share cancels out of the difference.
PairedDifference paired_by_seed(const Row& strategy, const Row& reference) {
  std::vector<double> a, b;
  for (const auto& [seed, value] : strategy.final_by_seed)
    if (const auto it = reference.final_by_seed.find(seed); it != reference.final_by_seed.end()) {
      a.push_back(value);
      b.push_back(it->second);
    }
  return paired_difference(a, b);
}

}  // namespace

// `best` points into `rows` (whose size does not change here).
void add_paired(std::vector<Row>& rows, const Row* best, double margin) {
  if (!best) return;
  for (Row& r : rows) {
    if (r.runs == 0) continue;
    r.paired = true;
    r.is_reference = &r == best;
    if (r.is_reference) continue;
    r.difference = paired_by_seed(r, *best);
    r.verdict = paired_verdict(r.difference, margin);
  }
}

namespace {
// "-0.590 [-0.900, -0.280]", or "-0.590 (no interval: 1 seed)".
std::string difference_text(const PairedDifference& d) {
  if (d.n == 0) return "no seeds in common";
  if (d.n < 2) return fmt::format("{} (no interval: 1 seed)", number(d.mean));
  return fmt::format("{} [{}, {}]", number(d.mean), number(d.lo95), number(d.hi95));
}

// What the tests at alpha = 0.05 read: "-0.590, 90% [-0.850, -0.330]".
std::string tested_text(const PairedDifference& d) {
  if (d.n < 2) return difference_text(d);
  return fmt::format("{}, 90% [{}, {}]", number(d.mean), number(d.lo90), number(d.hi90));
}

// table.csv's columns, filled by name (a strategy without a paired comparison leaves those
// cells empty).
const std::vector<std::string> kTableColumns = {
    "strategy",         "runs",         "finished",       "final_mean",    "final_std",
    "ci95_lo",          "ci95_hi",      "best_seed",      "best_final",    "max_episode",
    "mean_episode",     "gamma_end_mean", "gamma_end_min", "gamma_end_max", "frozen_at_update",
    "paired_reference", "paired_n",     "diff_mean",      "diff_ci95_lo",  "diff_ci95_hi",
    "diff_ci90_lo",     "diff_ci90_hi", "margin",         "tost",          "direction"};

}  // namespace

void write_table_csv(const std::vector<Row>& rows, const Row* best, double margin,
                     const fs::path& path) {
  std::ofstream table_csv(path);
  table_csv << fmt::format("{}\n", fmt::join(kTableColumns, ","));
  for (const Row& r : rows) {
    std::map<std::string, std::string> c = {
        {"strategy", r.strategy},
        {"runs", std::to_string(r.runs)},
        {"finished", std::to_string(r.finished)},
        {"final_mean", number(r.final.mean, 6)},
        {"final_std", number(r.final.std, 6)},
        {"ci95_lo", number(r.final.lo, 6)},
        {"ci95_hi", number(r.final.hi, 6)},
        {"best_seed", std::to_string(r.best_seed)},
        {"best_final", number(r.best_final, 6)},
        {"max_episode", number(r.max_episode, 6)},
        {"mean_episode", number(r.mean_episode, 6)},
        {"gamma_end_mean", number(r.gamma_end.mean, 6)},
        {"gamma_end_min", number(r.gamma_min, 6)},
        {"gamma_end_max", number(r.gamma_max, 6)},
        {"frozen_at_update", number(r.frozen_at, 1)}};
    if (r.paired && r.is_reference) {
      c["paired_reference"] = r.strategy;
      c["paired_n"] = std::to_string(r.runs);
      c["margin"] = number(margin, 6);
      c["tost"] = "reference";
    } else if (r.paired) {
      const PairedDifference& d = r.difference;
      c["paired_reference"] = best->strategy;
      c["paired_n"] = std::to_string(d.n);
      c["diff_mean"] = d.n > 0 ? number(d.mean, 6) : "";
      c["diff_ci95_lo"] = number(d.lo95, 6);
      c["diff_ci95_hi"] = number(d.hi95, 6);
      c["diff_ci90_lo"] = number(d.lo90, 6);
      c["diff_ci90_hi"] = number(d.hi90, 6);
      c["margin"] = number(margin, 6);
      c["tost"] = r.verdict.equivalent ? "equivalent" : "not shown equivalent";
      c["direction"] = r.verdict.better ? "better" : r.verdict.worse ? "worse" : "";
    }
    std::vector<std::string> cells;
    for (const std::string& column : kTableColumns) cells.push_back(c[column]);
    table_csv << fmt::format("{}\n", fmt::join(cells, ","));
  }
}

std::string table_markdown(const std::vector<Row>& rows, const Sweep& sweep, const Row* best,
                           double margin) {
  std::ostringstream md;
  md << fmt::format(
      "| strategy | runs | final {} (mean) | std | 95% interval | best run | max per episode | "
      "mean per episode | gamma at the end | minus {} (paired) [95%] | at alpha = 0.05 (TOST; "
      "better / worse: one-sided), margin {} |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n",
      sweep.metric, best ? best->strategy : "best fixed", best ? "±" + number(margin) : "");
  for (const Row& r : rows) {
    if (r.runs == 0) {
      md << fmt::format("| {} | 0 | | | | | | | | | |\n", r.strategy);
      continue;
    }
    std::string gamma_end = number(r.gamma_end.mean, 3);
    if (r.gamma_max - r.gamma_min > 5e-4)
      gamma_end += fmt::format(" ({}-{})", number(r.gamma_min, 3), number(r.gamma_max, 3));
    if (!std::isnan(r.frozen_at)) gamma_end += fmt::format(", froze at update {:.0f}", r.frozen_at);
    std::string paired = " | ";
    if (r.paired && r.is_reference)
      paired = "(reference) | ";
    else if (r.paired)
      paired = fmt::format("{} ({} seeds) | {}", difference_text(r.difference), r.difference.n,
                           verdict_words(r.verdict));
    md << fmt::format("| {} | {}{} | {} | {} | [{}, {}] | {} (seed {}) | {} | {} | {} | {} |\n",
                      r.strategy, r.runs,
                      r.finished < r.runs ? fmt::format(" ({} finished)", r.finished) : "",
                      number(r.final.mean), number(r.final.std), number(r.final.lo),
                      number(r.final.hi), number(r.best_final), r.best_seed, number(r.max_episode),
                      number(r.mean_episode), gamma_end, paired);
  }
  return md.str();
}

// The headline (issue 34): adaptive against the best fixed gamma, paired by seed and tested.
// "Reached" is non-inferiority: the difference > -margin by a one-sided t-test at alpha =
// 0.05 (the 90% interval's lower end above -margin). It replaced an unpaired comparison
// (adaptive's mean against the lower end of the best fixed gamma's 95% interval) that said
// REACHED where the paired test did not.
std::string headline_verdict(const Sweep& sweep, const Row* best, const Row* adaptive,
                             double margin) {
  if (!best || !adaptive || !adaptive->paired)
    return fmt::format("{}: adaptive: no verdict (needs finished adaptive and fixed runs)",
                       sweep.name);
  const PairedDifference& d = adaptive->difference;
  const PairedVerdict& v = adaptive->verdict;
  const char* outcome = d.n < 2          ? "was not tested against"
                        : v.non_inferior ? (v.better ? "REACHED and beat" : "REACHED")
                        : v.inferior     ? "did NOT reach"
                                         : "was not shown to reach";
  return fmt::format(
      "{}: adaptive {} the best fixed gamma ({}): paired over {} seeds, adaptive - {} = {}, "
      "90% [{}, {}] against -{} (non-inferiority, one-sided paired t-test at alpha = 0.05); its "
      "gamma ended at {}{}",
      sweep.name, outcome, best->strategy, d.n, best->strategy, number(d.mean), number(d.lo90),
      number(d.hi90), number(margin), number(adaptive->gamma_end.mean),
      std::isnan(adaptive->frozen_at)
          ? " (still adapting at the end)"
          : fmt::format(" (range {}-{}), frozen at update {:.0f} on average",
                        number(adaptive->gamma_min), number(adaptive->gamma_max),
                        adaptive->frozen_at));
}

// The paired verdict: every strategy that is not a fixed gamma, against the best fixed one.
std::string paired_verdict_line(const Sweep& sweep, const std::vector<Row>& rows, const Row* best,
                                double margin) {
  if (!best) return fmt::format("{}: no paired verdict (needs fixed runs)", sweep.name);
  std::vector<std::string> parts;
  for (const Row& r : rows)
    if (r.paired && !is_fixed(r.strategy))
      parts.push_back(fmt::format("{} {} ({}, {} seeds)", r.strategy, verdict_words(r.verdict),
                                  tested_text(r.difference), r.difference.n));
  if (parts.empty())
    return fmt::format("{}: no paired verdict (no adaptive, progressive or frozen-control runs)",
                       sweep.name);
  return fmt::format(
      "{}: paired against {} (TOST and one-sided t-tests at alpha = 0.05, margin ±{}): {}",
      sweep.name, best->strategy, number(margin), fmt::join(parts, "; "));
}

// Definitions of the paired columns, and adaptive against frozen-control where both ran.
std::string paired_paragraph(const std::vector<Row>& rows, const Row* best, double margin,
                             double margin_fraction) {
  if (!best) return "";
  std::string text = fmt::format(
      "**Paired statistics.** Each strategy minus the best fixed gamma ({}, mean final {}), seed "
      "by seed over the seeds both ran (the same seed: the same environment seeds), with the 95% "
      "t-interval of the mean difference. Every test at alpha = 0.05: \"equivalent\": TOST, the "
      "difference's 90% t-interval lies inside ±{} ({:g}% of |{}|); \"not shown equivalent\" "
      "otherwise; \"better\" / \"worse\": a one-sided paired t-test, the 90% interval lies "
      "above / below 0.",
      best->strategy, number(best->final.mean), number(margin), 100 * margin_fraction,
      number(best->final.mean));
  const auto find = [&](const std::string& name) {
    const auto it = std::find_if(rows.begin(), rows.end(),
                                 [&](const Row& r) { return r.strategy == name && r.runs > 0; });
    return it == rows.end() ? nullptr : &*it;
  };
  const Row* adaptive = find("adaptive");
  const Row* control = find(kFrozenControl);
  if (adaptive && control) {
    const PairedDifference d = paired_by_seed(*adaptive, *control);
    text += fmt::format(
        " Adaptive minus frozen-control (does adapting help, beyond the gamma it ended at?): {} "
        "(90% [{}, {}]) over {} seeds: {}.",
        difference_text(d), number(d.lo90), number(d.hi90), d.n,
        verdict_words(paired_verdict(d, margin)));
  }
  return text + "\n\n";
}

TaskFinals task_finals(const Sweep& sweep, const std::vector<Row>& rows, const Row* best) {
  TaskFinals task;
  task.name = sweep.name;
  task.metric = sweep.metric;
  if (!best) return task;
  task.best_fixed = best->strategy;
  task.best = best->final.mean;
  for (const Row& r : rows) {
    if (r.runs == 0) continue;
    if (is_fixed(r.strategy) && (std::isnan(task.worst) || r.final.mean < task.worst))
      task.worst = r.final.mean;
    task.final_by_seed[r.strategy] = r.final_by_seed;
    task.gamma_by_seed[r.strategy] = r.gamma_by_seed;
  }
  return task;
}

}  // namespace gammarl::experiments
