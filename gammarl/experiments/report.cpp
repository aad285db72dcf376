#include "gammarl/experiments/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/experiments/aggregate.hpp"
#include "gammarl/experiments/landscape.hpp"
#include "gammarl/experiments/process.hpp"
#include "gammarl/experiments/report_across_tasks.hpp"
#include "gammarl/experiments/report_runs.hpp"
#include "gammarl/experiments/report_table.hpp"
#include "gammarl/experiments/sweep_spec.hpp"

extern char** environ;

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

constexpr size_t kMaxPoints = 400;  // per curve in the CSVs behind the figures


// Every k-th index so that at most kMaxPoints remain, always including the last.
std::vector<size_t> thin(size_t n) {
  std::vector<size_t> index;
  const size_t step = std::max<size_t>(1, (n + kMaxPoints - 1) / kMaxPoints);
  for (size_t i = 0; i < n; i += step) index.push_back(i);
  if (n > 0 && index.back() != n - 1) index.push_back(n - 1);
  return index;
}


std::string metric_label(const Sweep& s) {
  return s.curve == "ratio-last-10" ? s.metric + " ratio over the last 10 episodes" : s.metric;
}


// Curves: per run (ratio) and smoothed, then mean and interval over seeds.
void write_curves(const std::vector<StrategyData>& data, const Sweep& sweep, const fs::path& path) {
  std::ofstream curves(path);
  curves << "strategy,episode,mean,lo,hi,runs\n";
  for (const StrategyData& d : data) {
    if (d.runs.empty()) continue;
    size_t length = std::numeric_limits<size_t>::max();
    for (const Run& r : d.runs) length = std::min(length, r.metric.size());
    const int64_t window = std::max<int64_t>(1, static_cast<int64_t>(length) / 50);
    std::vector<std::vector<double>> smoothed;
    for (const Run& r : d.runs) {
      std::vector<double> curve(r.metric.begin(), r.metric.begin() + static_cast<long>(length));
      if (sweep.curve == "ratio-last-10") curve = moving_average(curve, 10);
      smoothed.push_back(moving_average(curve, window));
    }
    for (size_t i : thin(length)) {
      std::vector<double> at;
      for (const auto& c : smoothed) at.push_back(c[i]);
      const MeanInterval mi = mean_interval(at);
      curves << fmt::format("{},{},{},{},{},{}\n", d.name, i + 1, mi.mean, mi.lo, mi.hi, mi.n);
    }
  }
}

// Gamma over environment steps, mean over seeds (all share the update grid).
void write_gamma(const std::vector<StrategyData>& data, const fs::path& path) {
  std::ofstream gamma(path);
  gamma << "strategy,env_steps,gamma,gamma_hi\n";
  for (const StrategyData& d : data) {
    if (d.runs.empty()) continue;
    size_t length = std::numeric_limits<size_t>::max();
    for (const Run& r : d.runs) length = std::min(length, r.gamma.size());
    for (size_t i : thin(length)) {
      double g = 0, hi = 0;
      bool has_hi = true;
      for (const Run& r : d.runs) {
        g += r.gamma[i] / static_cast<double>(d.runs.size());
        if (r.gamma_hi.size() > i && !std::isnan(r.gamma_hi[i]))
          hi += r.gamma_hi[i] / static_cast<double>(d.runs.size());
        else
          has_hi = false;
      }
      gamma << fmt::format("{},{},{},{}\n", d.name, d.runs.front().env_steps[i], g,
                           has_hi ? fmt::format("{}", hi) : "");
    }
  }
}

ExperimentSummary report_sweep(const Sweep& sweep, const fs::path& out,
                               const ReportOptions& options, std::ostringstream& markdown,
                               std::vector<TaskFinals>& tasks) {
  ExperimentSummary summary;
  summary.name = sweep.name;
  fs::create_directories(out);
  const std::vector<StrategyData> data = read_strategies(sweep);
  write_curves(data, sweep, out / "curves.csv");
  write_gamma(data, out / "gamma.csv");

  std::vector<Row> rows;
  for (const StrategyData& d : data) rows.push_back(table_row(d));
  const Row* best = best_fixed(rows);
  const double margin = best ? equivalence_margin(best->final.mean, options.margin_fraction) : 0;
  add_paired(rows, best, margin);
  tasks.push_back(task_finals(sweep, rows, best));
  // From each run's own timing.csv, not the sweep's sweep_timing.csv: runs trained by another
  // machine, or restored from an archive, are in the first and not the second.
  double core_seconds = 0;
  int timed_runs = 0;
  for (const auto& strategy : data)
    for (const auto& run : strategy.runs) {
      core_seconds += run.train_seconds;
      timed_runs += run.train_seconds > 0;
    }
  tasks.back().run_seconds = core_seconds;
  write_table_csv(rows, best, margin, out / "table.csv");
  const std::string table_md = table_markdown(rows, sweep, best, margin);
  std::ofstream(out / "table.md") << table_md;

  const auto adaptive = std::find_if(rows.begin(), rows.end(), [](const Row& r) {
    return r.strategy == "adaptive" && r.runs > 0;
  });
  summary.verdict =
      headline_verdict(sweep, best, adaptive == rows.end() ? nullptr : &*adaptive, margin);
  summary.paired_verdict = paired_verdict_line(sweep, rows, best, margin);

  // Figures.
  summary.files = {"curves.csv", "gamma.csv", "table.csv", "table.md"};
  if (options.figures) {
    const int code =
        run_and_wait({options.python, options.plot_script, out.string(), "--title",
                    sweep.name + " (" + sweep.scale + " scale)", "--ylabel", metric_label(sweep)});
    if (code != 0)
      throw std::runtime_error(fmt::format(
          "drawing the figures failed ({} {} exited with {}); is python3-matplotlib installed?",
          options.python, options.plot_script, code));
    for (const char* f : {"curve.png", "curve.svg", "gamma.png", "gamma.svg"})
      summary.files.push_back(f);
  }

  // The experiment's part of report.md.
  markdown << fmt::format("## {} ({} scale)\n\n**Verdict.** {}\n\n**Paired verdict.** {}\n\n",
                          sweep.name, sweep.scale, summary.verdict, summary.paired_verdict);
  markdown << fmt::format(
      "Metric: `{}` per episode{}; final = mean over each run's last 10% of episodes; "
      "{} seeds per strategy. Training time (the sum of {} runs' wall times, each run's "
      "timing.csv): {:.1f} min.\n\n",
      sweep.metric,
      sweep.curve == "ratio-last-10" ? " (curve: its ratio over the last 10 episodes)" : "",
      sweep.seeds.size(), timed_runs, core_seconds / 60.0);
  markdown << table_md << "\n";
  markdown << paired_paragraph(rows, best, margin, options.margin_fraction);
  if (options.figures)
    markdown << fmt::format("![learning curves]({0}/curve.png)\n![gamma]({0}/gamma.png)\n\n",
                            sweep.name);
  return summary;
}

}  // namespace

std::vector<ExperimentSummary> write_report(const std::string& dir, const ReportOptions& options) {
  if (!(options.margin_fraction > 0) || !std::isfinite(options.margin_fraction))
    throw UsageError(fmt::format(
        "--margin-fraction {} is invalid: expected a number > 0 (the equivalence margin as a "
        "fraction of the best fixed gamma's mean final performance; default 0.1)",
        options.margin_fraction));
  const fs::path root(dir);
  std::vector<fs::path> sweeps;
  if (fs::exists(root / "sweep.toml")) {
    sweeps.push_back(root);
  } else if (fs::is_directory(root)) {
    for (const auto& entry : fs::directory_iterator(root))
      if (entry.is_directory() && fs::exists(entry.path() / "sweep.toml"))
        sweeps.push_back(entry.path());
    std::sort(sweeps.begin(), sweeps.end());
  }
  if (sweeps.empty())
    throw UsageError(fmt::format(
        "'{}' holds no sweep (a folder with sweep.toml, or folders of them): run `gammarl "
        "sweep` first",
        dir));
  const fs::path out = options.out_dir.empty() ? root / "report" : fs::path(options.out_dir);
  fs::create_directories(out);
  std::ostringstream markdown;
  std::vector<ExperimentSummary> summaries;
  std::vector<std::string> verdicts;
  std::ostringstream body;
  std::vector<TaskFinals> tasks;
  for (const fs::path& s : sweeps) {
    const Sweep sweep = read_sweep(s);
    summaries.push_back(report_sweep(sweep, out / sweep.name, options, body, tasks));
    verdicts.push_back(summaries.back().verdict);
    verdicts.push_back(summaries.back().paired_verdict);
  }
  markdown << "# Reproduction report\n\n";
  for (const auto& v : verdicts) markdown << "- " << v << "\n";
  std::string aggregates = across_tasks(tasks, out);
  if (!aggregates.empty() && options.figures) {
    const int code = run_and_wait({options.python, options.plot_script, out.string(), "--profile"});
    if (code != 0)
      throw std::runtime_error(
          fmt::format("drawing the performance profiles failed ({} {} "
                      "--profile exited with {})",
                      options.python, options.plot_script, code));
    aggregates += "![performance profiles](profile.png)\n\n";
  }
  std::string benchmark = landscape(tasks, out);
  if (!benchmark.empty() && options.figures) {
    const int code = run_and_wait({options.python, options.plot_script, out.string(), "--landscape"});
    if (code != 0)
      throw std::runtime_error(fmt::format("drawing the gamma landscape failed ({} {} "
                                           "--landscape exited with {})",
                                           options.python, options.plot_script, code));
    benchmark += "![landscape](landscape.png)\n\n![aggregate](aggregate.png)\n\n";
  }
  aggregates += benchmark;
  markdown << "\n" << body.str() << aggregates;
  markdown << "Definitions and the choices behind them: docs/paper-reproduction.md. Produced by "
              "`gammarl report`.\n";
  std::ofstream(out / "report.md") << markdown.str();
  return summaries;
}

}  // namespace gammarl::experiments
