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
// fixed strategy's 95% interval. Paired statistics: every strategy minus the best fixed one
// (highest mean final performance among fixed-*), over the seeds both ran: mean difference,
// its 95% t-interval and a TOST verdict at alpha = 0.05 ("equivalent" when the 90% interval
// lies inside -+ margin_fraction x |best fixed mean|; "better" / "worse" when the 95% interval
// excludes 0), in table.csv, table.md and report.md beside the verdict.
#include <string>
#include <vector>

namespace gammarl::experiments {

struct ReportOptions {
  std::string out_dir;      // default: DIR/report
  std::string python;       // interpreter with matplotlib (default /usr/bin/python3)
  std::string plot_script;  // scripts/plot_report.py
  bool figures = true;
  double margin_fraction = 0.1;  // TOST's equivalence margin, a fraction of |best fixed mean|
};

struct ExperimentSummary {
  std::string name;
  std::string verdict;         // one line: adaptive against the best fixed gamma's interval
  std::string paired_verdict;  // one line: the paired TOST verdicts of the non-fixed strategies
  std::vector<std::string> files;
};

std::vector<ExperimentSummary> write_report(const std::string& dir, const ReportOptions& options);

}  // namespace gammarl::experiments
