#include "gammarl/experiments/report_runs.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/toml_parse.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Cells of one CSV line (a trailing comma ends with an empty cell).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// One run folder: its metric per episode, gamma per update, and whether it finished.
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
  // wall_s restarts at 0 in each process that trained the run (a resumed run appends rows).
  const Csv timing = read_csv(dir / "timing.csv");
  if (timing.column("wall_s") >= 0) {
    double last = 0;
    for (double wall : timing.numbers(timing.column("wall_s"))) {
      if (std::isnan(wall)) continue;
      if (wall < last) run.train_seconds += last;
      last = wall;
    }
    run.train_seconds += last;
  }
  if (fs::exists(dir / "summary.toml")) {
    run.finished = true;
    const std::string path = (dir / "summary.toml").string();
    const toml::table summary = parse_toml_file(path, path);
    run.final_gamma = summary["gamma"].value_or(run.final_gamma);
    run.frozen_at_update = summary["frozen_at_update"].value_or(int64_t{-1});
  }
  return run;
}

}  // namespace

int Csv::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

std::vector<double> Csv::numbers(int column) const {
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& row : rows) {
    const std::string& cell = static_cast<size_t>(column) < row.size() ? row[column] : "";
    out.push_back(cell.empty() ? kNaN : std::stod(cell));
  }
  return out;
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

std::vector<StrategyData> read_strategies(const Sweep& sweep) {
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
  return data;
}

}  // namespace gammarl::experiments
