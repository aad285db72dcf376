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
// final performance is the metric's mean over its last 10% of episodes. Paired statistics:
// every strategy minus the best fixed one (highest mean final performance among fixed-*), over
// the seeds both ran: mean difference, its 95% t-interval and tests at alpha = 0.05
// ("equivalent": TOST, the 90% interval inside -+ margin_fraction x |best fixed mean|;
// "better" / "worse": one-sided, the 90% interval above / below 0), in table.csv, table.md and
// report.md. The headline verdict is the paired one (issue 34): adaptive "REACHED" the best
// fixed gamma when non-inferiority is shown (difference > -margin, one-sided at 0.05).
// Across the experiments (tasks), OUT/aggregate.csv, OUT/profile.csv and report.md's last
// section hold the aggregates of Agarwal et al. 2021 (aggregate.hpp): IQM of normalised
// scores and probability of improvement with stratified-bootstrap 95% intervals, and the
// performance profiles (OUT/profile.png).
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
  std::string verdict;         // one line: adaptive against the best fixed gamma, paired, tested
  std::string paired_verdict;  // one line: the paired TOST verdicts of the non-fixed strategies
  std::vector<std::string> files;
};

std::vector<ExperimentSummary> write_report(const std::string& dir, const ReportOptions& options);

}  // namespace gammarl::experiments
