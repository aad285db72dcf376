#pragma once
// `gammarl report DIR`: from the runs of one or more sweeps, the learning-curve and gamma
// figures, the tables of final performance and a verdict per experiment, tied together in
// report.md.
//
// DIR is a sweep's output folder (it holds sweep.toml) or a folder of such folders. For each
// experiment, in OUT/<name>/: curves.csv (mean over seeds and 95% interval per episode and
// strategy), gamma.csv (gamma and, for adaptive, gamma_hi over environment steps),
// table.csv and table.md, and curve.png/.svg and gamma.png/.svg drawn by matplotlib
// (scripts/plot_report.py). OUT/report.md holds every table, verdict and figure.
//
// Definitions (docs/paper-reproduction.md): a run's curve is its metric per episode (or,
// for curve = "ratio-last-10", the metric's mean over the last 10 episodes), smoothed by a
// trailing moving average over 2% of the episodes; the strategy's curve is the mean over
// seeds at each episode index that every seed reached, with a t-based 95% interval. A run's
// final performance is the metric's mean over its last 10% of episodes. Adaptive "reached"
// the best fixed gamma if its mean final performance is at least the lower end of the best
// fixed strategy's 95% interval.
#include <string>
#include <vector>

namespace gammarl::experiments {

struct ReportOptions {
  std::string out_dir;      // default: DIR/report
  std::string python;       // interpreter with matplotlib (default /usr/bin/python3)
  std::string plot_script;  // scripts/plot_report.py
  bool figures = true;
};

struct ExperimentSummary {
  std::string name;
  std::string verdict;  // one line
  std::vector<std::string> files;
};

std::vector<ExperimentSummary> write_report(const std::string& dir, const ReportOptions& options);

}  // namespace gammarl::experiments
