#include "gammarl/experiments/compare_runs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "gammarl/core/error.hpp"
#include "gammarl/experiments/process.hpp"
#include "gammarl/experiments/report_runs.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

double mean_of(const std::vector<double>& v, size_t begin, size_t end) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = begin; i < end; ++i)
    if (std::isfinite(v[i])) sum += v[i], ++n;
  return n ? sum / static_cast<double>(n) : std::nan("");
}

// What the run trained, from its resolved config.toml (read as TOML, not validated: the
// environment may be a plug-in's or Python's, not registered in this process).
void read_config(const fs::path& dir, RunRow& row) {
  try {
    const toml::table config = toml::parse_file((dir / "config.toml").string());
    row.algo = config["run"]["algo"].value_or(std::string("?"));
    row.env = config["run"]["env"].value_or(std::string("?"));
    const std::string kind = config["discount"]["kind"].value_or(std::string("?"));
    row.discount = kind == "fixed"
                       ? fmt::format("fixed {}", config["discount"]["gamma"].value_or(0.99))
                       : kind;
  } catch (const toml::parse_error& e) {
    throw UsageError(fmt::format("'{}' is not a run's config: {}", (dir / "config.toml").string(),
                                 e.description()));
  }
}

}  // namespace

bool is_run_folder(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / "config.toml", ec) &&
         fs::is_regular_file(fs::path(dir) / "episodes.csv", ec);
}

std::vector<RunRow> compare_runs(const std::vector<std::string>& dirs, const CompareOptions& options) {
  std::vector<RunRow> rows;
  std::map<std::string, int> names;
  for (const auto& d : dirs) {
    if (!is_run_folder(d))
      throw UsageError(fmt::format(
          "'{}' is not a run folder (no config.toml and episodes.csv): give run folders, or one "
          "sweep folder",
          d));
    ++names[fs::path(d).lexically_normal().filename().string()];
  }
  for (const auto& d : dirs) {
    const fs::path dir(d);
    RunRow row;
    row.path = d;
    row.label = dir.lexically_normal().filename().string();
    if (names[row.label] > 1) row.label = dir.lexically_normal().string();
    read_config(dir, row);
    row.finished = fs::exists(dir / "summary.toml");
    const Csv episodes = read_csv(dir / "episodes.csv");
    const int metric = episodes.column(options.metric);
    if (metric < 0)
      throw UsageError(fmt::format("{}: no column '{}'; it has {}", episodes.path.string(),
                                   options.metric, fmt::join(episodes.header, ", ")));
    const std::vector<double> values = episodes.numbers(metric);
    const size_t n = values.size(), tenth = std::max<size_t>(1, n / 10);
    row.episodes = static_cast<double>(n);
    row.first = n ? mean_of(values, 0, std::min(n, tenth)) : std::nan("");
    row.last = n ? mean_of(values, n - std::min(n, tenth), n) : std::nan("");
    const Csv updates = read_csv(dir / "updates.csv");
    const auto steps = updates.numbers(updates.column("env_steps"));
    const auto gammas = updates.numbers(updates.column("gamma"));
    row.env_steps = steps.empty() ? 0 : steps.back();
    row.gamma = gammas.empty() ? std::nan("") : gammas.back();
    rows.push_back(row);
  }

  const fs::path out(options.out_dir);
  fs::create_directories(out);
  {
    std::ofstream csv(out / "runs.csv");
    csv << "run,path,algo,env,discount,finished,env_steps,episodes," << options.metric << "_first_tenth,"
        << options.metric << "_last_tenth,gamma_end\n";
    for (const auto& r : rows)
      csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.label, r.path, r.algo, r.env,
                         r.discount, r.finished ? 1 : 0, r.env_steps, r.episodes, r.first, r.last,
                         r.gamma);
  }
  std::string figure;
  if (options.figures) {
    std::vector<std::string> args{options.python, options.plot_script, "--metric", options.metric,
                                  "--x", "both", "--gamma", "--window", "20", "--out",
                                  (out / "curves").string()};
    for (const auto& r : rows) args.push_back(r.label + "=" + r.path);
    const int code = run_and_wait(args);
    if (code != 0)
      throw std::runtime_error(fmt::format(
          "drawing the curves failed ({} {} exited with {}); is python3-matplotlib installed? "
          "(--no-figures for the table alone)",
          options.python, options.plot_script, code));
    figure = "\n![learning curves](curves.png)\n";
  }
  std::ofstream md(out / "report.md");
  md << fmt::format("# {} run(s)\n\n{} per episode: the mean over the first and the last tenth of "
                    "each run's episodes; gamma at its last update.\n\n{}{}",
                    rows.size(), options.metric, runs_table(rows, options.metric), figure);
  return rows;
}

std::string runs_table(const std::vector<RunRow>& rows, const std::string& metric) {
  std::string t = fmt::format(
      "| run | algo | env | discount | env steps | episodes | {m} first tenth | {m} last tenth | "
      "gamma at end | finished |\n|---|---|---|---|---:|---:|---:|---:|---:|---|\n",
      fmt::arg("m", metric));
  for (const auto& r : rows)
    t += fmt::format("| {} | {} | {} | {} | {:.0f} | {:.0f} | {:.3f} | {:.3f} | {:.4f} | {} |\n", r.label,
                     r.algo, r.env, r.discount, r.env_steps, r.episodes, r.first, r.last, r.gamma,
                     r.finished ? "yes" : "no");
  return t;
}

}  // namespace gammarl::experiments
