// `gammarl report DIR`: figures, tables and verdicts from sweeps.
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/experiments/compare_runs.hpp"
#include "gammarl/experiments/report.hpp"

#ifndef GAMMARL_SCRIPTS_DIR
#error "GAMMARL_SCRIPTS_DIR must name the repository's scripts/ folder"
#endif

namespace gammarl::cli {
namespace {

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string metric = "return";
  std::string out;
  bool no_figures = false;
  double margin_fraction = 0.1;
};

// Debian's interpreter, where python3-matplotlib lives (another python3 may come first in
// PATH); GAMMARL_PYTHON overrides it.
std::string python() {
  const char* python = std::getenv("GAMMARL_PYTHON");
  return python                                        ? python
         : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                       : "python3";
}

// Run folders side by side (experiments/compare_runs).
int run_compare(const ReportArgs& args) {
  experiments::CompareOptions options;
  options.out_dir = args.out.empty() ? "gammarl-report" : args.out;
  options.metric = args.metric;
  options.figures = !args.no_figures;
  options.python = python();
  options.plot_script = std::string(GAMMARL_SCRIPTS_DIR) + "/plot_curves.py";
  const auto rows = experiments::compare_runs(args.dirs, options);
  fmt::print("{}", experiments::runs_table(rows, args.metric));
  fmt::print("report: {}/report.md (runs.csv{})\n", options.out_dir,
             options.figures ? ", curves.png against episodes and env steps, gamma" : "");
  return 0;
}

int run_report(const ReportArgs& args) {
  if (args.dirs.size() > 1 || experiments::is_run_folder(args.dirs.front())) return run_compare(args);
  if (args.metric != "return")
    throw UsageError("--metric applies to run folders; a sweep's metric is its file's sweep.metric");
  experiments::ReportOptions options;
  options.out_dir = args.out;
  options.figures = !args.no_figures;
  options.margin_fraction = args.margin_fraction;
  options.python = python();
  options.plot_script = std::string(GAMMARL_SCRIPTS_DIR) + "/plot_report.py";
  const std::string& dir = args.dirs.front();
  const auto summaries = experiments::write_report(dir, options);
  const std::string out = args.out.empty() ? dir + "/report" : args.out;
  for (const auto& s : summaries) fmt::print("{}\n{}\n", s.verdict, s.paired_verdict);
  fmt::print("report: {}/report.md ({} experiment(s): figures, tables, verdicts)\n", out,
             summaries.size());
  return 0;
}

}  // namespace

Command add_report_command(CLI::App& parent) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* app = parent.add_subcommand("report", summary_of("report"));
  app->add_option("dirs", args->dirs, "A sweep's output folder, or run folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_option("--out", args->out,
                  "Where to write the report (default: DIR/report for a sweep, ./gammarl-report "
                  "for run folders)");
  app->add_option("--metric", args->metric,
                  "Run folders: the episodes.csv column to compare (return, lines_cleared, ...)")
      ->capture_default_str();
  app->add_option("--margin-fraction", args->margin_fraction,
                  "Equivalence margin of the paired TOST verdicts, as a fraction of the best "
                  "fixed gamma's mean final performance")
      ->capture_default_str();
  app->add_flag("--no-figures", args->no_figures, "Tables and verdicts only (no matplotlib)");
  return {app, [args] { return run_report(*args); }};
}

}  // namespace gammarl::cli
