#include "gammarl/experiments/report.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/toml_parse.hpp"
#include "gammarl/experiments/aggregate.hpp"

extern char** environ;

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kMaxPoints = 400;  // per curve in the CSVs behind the figures

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  std::vector<double> numbers(int column) const {
    std::vector<double> out;
    out.reserve(rows.size());
    for (const auto& row : rows) {
      const std::string& cell = static_cast<size_t>(column) < row.size() ? row[column] : "";
      out.push_back(cell.empty() ? kNaN : std::stod(cell));
    }
    return out;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  if (!in) return csv;
  std::string line;
  if (!std::getline(in, line)) return csv;
  csv.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) {
      auto row = split(line);
      if (row.size() == csv.header.size()) csv.rows.push_back(std::move(row));  // skip a torn line
    }
  return csv;
}

struct Run {
  uint64_t seed = 0;
  bool finished = false;
  std::vector<double> metric;                      // per episode
  std::vector<double> env_steps, gamma, gamma_hi;  // per update
  double final_gamma = kNaN;
  int64_t frozen_at_update = -1;
};

struct StrategyData {
  std::string name;
  std::vector<Run> runs;
};

struct Sweep {
  fs::path dir;
  std::string name, scale, metric, curve;
  std::vector<std::string> strategies;
  std::vector<uint64_t> seeds;
};

Sweep read_sweep(const fs::path& dir) {
  const std::string record = (dir / "sweep.toml").string();
  const toml::table root = parse_toml_file(record, record);
  Sweep s;
  s.dir = dir;
  s.name = root["sweep"]["name"].value_or(std::string());
  s.scale = root["sweep"]["scale"].value_or(std::string());
  s.metric = root["sweep"]["metric"].value_or(std::string());
  s.curve = root["sweep"]["curve"].value_or(std::string("per-episode"));
  if (const auto* a = root["sweep"]["strategies"].as_array())
    for (const auto& item : *a) s.strategies.push_back(item.value_or(std::string()));
  if (const auto* a = root["sweep"]["seeds"].as_array())
    for (const auto& item : *a) s.seeds.push_back(static_cast<uint64_t>(item.value_or(int64_t{0})));
  if (s.name.empty() || s.metric.empty() || s.strategies.empty() || s.seeds.empty())
    throw UsageError(fmt::format("{}: not a sweep record (name, metric, strategies, seeds)",
                                 (dir / "sweep.toml").string()));
  return s;
}

Run read_run(const fs::path& dir, const std::string& metric, uint64_t seed) {
  Run run;
  run.seed = seed;
  const Csv episodes = read_csv(dir / "episodes.csv");
  const int m = episodes.column(metric);
  if (!episodes.header.empty() && m < 0)
    throw UsageError(fmt::format("{}: no column '{}' (the sweep's metric)",
                                 (dir / "episodes.csv").string(), metric));
  if (m >= 0) run.metric = episodes.numbers(m);
  const Csv updates = read_csv(dir / "updates.csv");
  if (updates.column("gamma") >= 0) {
    run.env_steps = updates.numbers(updates.column("env_steps"));
    run.gamma = updates.numbers(updates.column("gamma"));
    if (updates.column("gamma_hi") >= 0) run.gamma_hi = updates.numbers(updates.column("gamma_hi"));
  }
  if (!run.gamma.empty()) run.final_gamma = run.gamma.back();
  if (fs::exists(dir / "summary.toml")) {
    run.finished = true;
    const std::string path = (dir / "summary.toml").string();
    const toml::table summary = parse_toml_file(path, path);
    run.final_gamma = summary["gamma"].value_or(run.final_gamma);
    run.frozen_at_update = summary["frozen_at_update"].value_or(int64_t{-1});
  }
  return run;
}

std::string number(double v, int digits = 3) {
  if (std::isnan(v)) return "";
  return fmt::format("{:.{}f}", v, digits);
}

// Every k-th index so that at most kMaxPoints remain, always including the last.
std::vector<size_t> thin(size_t n) {
  std::vector<size_t> index;
  const size_t step = std::max<size_t>(1, (n + kMaxPoints - 1) / kMaxPoints);
  for (size_t i = 0; i < n; i += step) index.push_back(i);
  if (n > 0 && index.back() != n - 1) index.push_back(n - 1);
  return index;
}

struct Row {
  std::string strategy;
  int64_t runs = 0, finished = 0;
  MeanInterval final;
  uint64_t best_seed = 0;
  double best_final = kNaN, max_episode = kNaN, mean_episode = kNaN;
  MeanInterval gamma_end;
  double gamma_min = kNaN, gamma_max = kNaN;
  double frozen_at = kNaN;  // mean update at which adaptive froze (runs that froze)
};

int run_python(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawnp(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string metric_label(const Sweep& s) {
  return s.curve == "ratio-last-10" ? s.metric + " ratio over the last 10 episodes" : s.metric;
}

ExperimentSummary report_sweep(const Sweep& sweep, const fs::path& out,
                               const ReportOptions& options, std::ostringstream& markdown) {
  ExperimentSummary summary;
  summary.name = sweep.name;
  fs::create_directories(out);
  std::vector<StrategyData> data;
  for (const auto& strategy : sweep.strategies) {
    StrategyData d;
    d.name = strategy;
    for (uint64_t seed : sweep.seeds) {
      const fs::path run_dir = sweep.dir / strategy / fmt::format("seed{}", seed);
      if (!fs::exists(run_dir / "episodes.csv")) continue;
      Run run = read_run(run_dir, sweep.metric, seed);
      if (!run.metric.empty()) d.runs.push_back(std::move(run));
    }
    data.push_back(std::move(d));
  }

  // Curves: per run (ratio) and smoothed, then mean and interval over seeds.
  std::ofstream curves(out / "curves.csv");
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
  curves.close();

  // Gamma over environment steps, mean over seeds (all share the update grid).
  std::ofstream gamma(out / "gamma.csv");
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
  gamma.close();

  // Table of final performance.
  std::vector<Row> rows;
  for (const StrategyData& d : data) {
    Row row;
    row.strategy = d.name;
    row.runs = static_cast<int64_t>(d.runs.size());
    std::vector<double> finals, gammas, frozen;
    double episode_sum = 0, episode_count = 0;
    for (const Run& r : d.runs) {
      row.finished += r.finished ? 1 : 0;
      const double f = final_value(r.metric, 0.1);
      finals.push_back(f);
      if (std::isnan(row.best_final) || f > row.best_final) {
        row.best_final = f;
        row.best_seed = r.seed;
      }
      for (double v : r.metric) {
        if (std::isnan(row.max_episode) || v > row.max_episode) row.max_episode = v;
        episode_sum += v;
        episode_count += 1;
      }
      if (!std::isnan(r.final_gamma)) gammas.push_back(r.final_gamma);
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
    rows.push_back(row);
  }
  std::ofstream table_csv(out / "table.csv");
  table_csv << "strategy,runs,finished,final_mean,final_std,ci95_lo,ci95_hi,best_seed,best_final,"
               "max_episode,mean_episode,gamma_end_mean,gamma_end_min,gamma_end_max,"
               "frozen_at_update\n";
  std::ostringstream table_md;
  table_md << fmt::format(
      "| strategy | runs | final {} (mean) | std | 95% interval | best run | max per episode | "
      "mean per episode | gamma at the end |\n|---|---|---|---|---|---|---|---|---|\n",
      sweep.metric);
  for (const Row& r : rows) {
    table_csv << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.strategy, r.runs, r.finished,
        number(r.final.mean, 6), number(r.final.std, 6), number(r.final.lo, 6),
        number(r.final.hi, 6), r.best_seed, number(r.best_final, 6), number(r.max_episode, 6),
        number(r.mean_episode, 6), number(r.gamma_end.mean, 6), number(r.gamma_min, 6),
        number(r.gamma_max, 6), number(r.frozen_at, 1));
    if (r.runs == 0) {
      table_md << fmt::format("| {} | 0 | | | | | | | |\n", r.strategy);
      continue;
    }
    std::string gamma_end = number(r.gamma_end.mean, 3);
    if (r.gamma_max - r.gamma_min > 5e-4)
      gamma_end += fmt::format(" ({}-{})", number(r.gamma_min, 3), number(r.gamma_max, 3));
    if (!std::isnan(r.frozen_at)) gamma_end += fmt::format(", froze at update {:.0f}", r.frozen_at);
    table_md << fmt::format(
        "| {} | {}{} | {} | {} | [{}, {}] | {} (seed {}) | {} | {} | {} |\n", r.strategy, r.runs,
        r.finished < r.runs ? fmt::format(" ({} finished)", r.finished) : "", number(r.final.mean),
        number(r.final.std), number(r.final.lo), number(r.final.hi), number(r.best_final),
        r.best_seed, number(r.max_episode), number(r.mean_episode), gamma_end);
  }
  table_csv.close();
  std::ofstream(out / "table.md") << table_md.str();

  // Verdict: adaptive against the best fixed gamma.
  const Row* best = nullptr;
  const Row* adaptive = nullptr;
  for (const Row& r : rows) {
    if (r.runs == 0) continue;
    if (r.strategy.rfind("fixed-", 0) == 0 && (!best || r.final.mean > best->final.mean)) best = &r;
    if (r.strategy == "adaptive") adaptive = &r;
  }
  if (best && adaptive) {
    const bool reached = adaptive->final.mean >= best->final.lo;
    summary.verdict = fmt::format(
        "{}: adaptive {} the best fixed gamma's final performance ({} {} [{}, {}]; adaptive {} "
        "[{}, {}]); its gamma ended at {}{}",
        sweep.name, reached ? "REACHED" : "did NOT reach", best->strategy, number(best->final.mean),
        number(best->final.lo), number(best->final.hi), number(adaptive->final.mean),
        number(adaptive->final.lo), number(adaptive->final.hi), number(adaptive->gamma_end.mean),
        std::isnan(adaptive->frozen_at)
            ? " (still adapting at the end)"
            : fmt::format(" (range {}-{}), frozen at update {:.0f} on average",
                          number(adaptive->gamma_min), number(adaptive->gamma_max),
                          adaptive->frozen_at));
  } else {
    summary.verdict =
        fmt::format("{}: no verdict (needs finished adaptive and fixed runs)", sweep.name);
  }

  // Figures.
  summary.files = {"curves.csv", "gamma.csv", "table.csv", "table.md"};
  if (options.figures) {
    const int code =
        run_python({options.python, options.plot_script, out.string(), "--title",
                    sweep.name + " (" + sweep.scale + " scale)", "--ylabel", metric_label(sweep)});
    if (code != 0)
      throw std::runtime_error(fmt::format(
          "drawing the figures failed ({} {} exited with {}); is python3-matplotlib installed?",
          options.python, options.plot_script, code));
    for (const char* f : {"curve.png", "curve.svg", "gamma.png", "gamma.svg"})
      summary.files.push_back(f);
  }

  // The experiment's part of report.md.
  double core_seconds = 0;
  const Csv timing = read_csv(sweep.dir / "sweep_timing.csv");
  if (timing.column("wall_s") >= 0)
    for (double w : timing.numbers(timing.column("wall_s"))) core_seconds += std::isnan(w) ? 0 : w;
  markdown << fmt::format("## {} ({} scale)\n\n**Verdict.** {}\n\n", sweep.name, sweep.scale,
                          summary.verdict);
  markdown << fmt::format(
      "Metric: `{}` per episode{}; final = mean over each run's last 10% of episodes; "
      "{} seeds per strategy. Training time of all runs (sum of run wall times, "
      "sweep_timing.csv): {:.1f} min.\n\n",
      sweep.metric,
      sweep.curve == "ratio-last-10" ? " (curve: its ratio over the last 10 episodes)" : "",
      sweep.seeds.size(), core_seconds / 60.0);
  markdown << table_md.str() << "\n";
  if (options.figures)
    markdown << fmt::format("![learning curves]({0}/curve.png)\n![gamma]({0}/gamma.png)\n\n",
                            sweep.name);
  return summary;
}

}  // namespace

std::vector<ExperimentSummary> write_report(const std::string& dir, const ReportOptions& options) {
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
  for (const fs::path& s : sweeps) {
    const Sweep sweep = read_sweep(s);
    summaries.push_back(report_sweep(sweep, out / sweep.name, options, body));
    verdicts.push_back(summaries.back().verdict);
  }
  markdown << "# Reproduction report\n\n";
  for (const auto& v : verdicts) markdown << "- " << v << "\n";
  markdown << "\n" << body.str();
  markdown << "Definitions and the choices behind them: docs/paper-reproduction.md. Produced by "
              "`gammarl report`.\n";
  std::ofstream(out / "report.md") << markdown.str();
  return summaries;
}

}  // namespace gammarl::experiments
