#pragma once
// `gammarl report RUN RUN ...`: any run folders side by side, without a sweep file: one row
// each (what it trained, how far, its metric early and late, its gamma at the end), written
// to DIR/runs.csv and DIR/report.md, and their learning curves against episodes and against
// environment steps, with gamma over training (scripts/plot_curves.py --x both --gamma).
#include <string>
#include <vector>

namespace gammarl::experiments {

struct CompareOptions {
  std::string out_dir;       // where runs.csv, report.md and the figure go
  std::string metric = "return";  // an episodes.csv column
  std::string python;        // interpreter with matplotlib
  std::string plot_script;   // scripts/plot_curves.py
  bool figures = true;
};

struct RunRow {
  std::string label;  // the folder's name (its path where two names clash)
  std::string path, algo, env, discount;
  bool finished = false;
  double env_steps = 0, episodes = 0;
  double first = 0, last = 0;  // metric: mean over the first and the last tenth of episodes
  double gamma = 0;            // at the last update
};

// Whether `dir` is a run folder (config.toml and episodes.csv).
bool is_run_folder(const std::string& dir);

// Throws UsageError for a folder that is not a run folder (naming it), or an episodes.csv
// without the metric's column (listing those it has).
std::vector<RunRow> compare_runs(const std::vector<std::string>& dirs, const CompareOptions& options);

// The rows as a Markdown table.
std::string runs_table(const std::vector<RunRow>& rows, const std::string& metric);

}  // namespace gammarl::experiments
