// `gammarl report DIR`: figures, tables and verdicts from sweeps.
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>

#include "gammarl/cli/commands.hpp"
#include "gammarl/experiments/report.hpp"

#ifndef GAMMARL_SCRIPTS_DIR
#error "GAMMARL_SCRIPTS_DIR must name the repository's scripts/ folder"
#endif

namespace gammarl::cli {
namespace {

struct ReportArgs {
  std::string dir;
  std::string out;
  bool no_figures = false;
  double margin_fraction = 0.1;
};

int run_report(const ReportArgs& args) {
  experiments::ReportOptions options;
  options.out_dir = args.out;
  options.figures = !args.no_figures;
  options.margin_fraction = args.margin_fraction;
  // Debian's interpreter, where python3-matplotlib lives (another python3 may come first in
  // PATH); GAMMARL_PYTHON overrides it.
  const char* python = std::getenv("GAMMARL_PYTHON");
  options.python = python                                        ? python
                   : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                 : "python3";
  options.plot_script = std::string(GAMMARL_SCRIPTS_DIR) + "/plot_report.py";
  const auto summaries = experiments::write_report(args.dir, options);
  const std::string out = args.out.empty() ? args.dir + "/report" : args.out;
  for (const auto& s : summaries) fmt::print("{}\n{}\n", s.verdict, s.paired_verdict);
  fmt::print("report: {}/report.md ({} experiment(s): figures, tables, verdicts)\n", out,
             summaries.size());
  return 0;
}

}  // namespace

Command add_report_command(CLI::App& parent) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* app = parent.add_subcommand(
      "report", "Figures, tables and verdicts from a sweep folder (or a folder of sweeps)");
  app->add_option("dir", args->dir, "Sweep output folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_option("--out", args->out, "Where to write the report (default: DIR/report)");
  app->add_option("--margin-fraction", args->margin_fraction,
                  "Equivalence margin of the paired TOST verdicts, as a fraction of the best "
                  "fixed gamma's mean final performance")
      ->capture_default_str();
  app->add_flag("--no-figures", args->no_figures, "Tables and verdicts only (no matplotlib)");
  return {app, [args] { return run_report(*args); }};
}

}  // namespace gammarl::cli
