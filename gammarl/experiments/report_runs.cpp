#include "gammarl/experiments/report_runs.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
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

// A cell that is wholly a number (nan and inf included: from_chars reads them), or nothing.
// std::stod would throw a bare "stod" for `abc` and `1e999`, and read `5x` as 5.
std::optional<double> parse_number(const std::string& cell) {
  double value = 0;
  const char* end = cell.data() + cell.size();
  const auto [stop, error] = std::from_chars(cell.data(), end, value);
  if (stop != end) return {};
  if (error == std::errc()) return value;
  if (error != std::errc::result_out_of_range) return {};
  // Out of range: an overflow is refused; an underflow (a subnormal, 1e-320) is the number
  // strtod rounds it to.
  const double rounded = std::strtod(cell.c_str(), nullptr);
  return std::isfinite(rounded) ? std::optional<double>(rounded) : std::nullopt;
}

// A name from sweep.toml that becomes one folder of a path (the sweep's report folder, a
// strategy's run folders): no separator, no "." or "..", no control characters.
bool is_folder_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         std::none_of(name.begin(), name.end(), [](char c) {
           return c == '/' || (static_cast<unsigned char>(c) < 0x20) || c == 0x7f;
         });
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
  if (fs::is_regular_file(dir / "summary.toml")) {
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
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string& cell = column >= 0 && static_cast<size_t>(column) < rows[i].size()
                                  ? rows[i][static_cast<size_t>(column)]
                                  : std::string();
    if (cell.empty()) {
      out.push_back(kNaN);
      continue;
    }
    const auto value = parse_number(cell);
    if (!value)
      throw UsageError(fmt::format("{}: line {}, column '{}': '{}' is not a number", path.string(),
                                   i < lines.size() ? lines[i] : 0,
                                   header[static_cast<size_t>(column)], cell));
    out.push_back(*value);
  }
  return out;
}

Csv read_csv(const fs::path& path) {
  Csv csv;
  csv.path = path;
  std::ifstream in(path);
  if (!in) return csv;
  std::string line;
  if (!std::getline(in, line)) return csv;
  csv.header = split(line);
  for (int64_t number = 2; std::getline(in, line); ++number)
    if (!line.empty()) {
      auto row = split(line);
      if (row.size() != csv.header.size()) continue;  // skip a torn line
      csv.rows.push_back(std::move(row));
      csv.lines.push_back(number);
    }
  return csv;
}

Sweep read_sweep(const fs::path& dir) {
  const std::string record = (dir / "sweep.toml").string();
  const toml::table root = parse_toml_file(record, record);
  const auto refuse = [&](const std::string& why) {
    return UsageError(fmt::format("{}: not a sweep record: {}", record, why));
  };
  Sweep s;
  s.dir = dir;
  s.name = root["sweep"]["name"].value_or(std::string());
  s.scale = root["sweep"]["scale"].value_or(std::string());
  s.metric = root["sweep"]["metric"].value_or(std::string());
  s.curve = root["sweep"]["curve"].value_or(std::string("per-episode"));
  // The name and the strategies become folders (OUT/<name>, DIR/<strategy>/seed<N>): a damaged
  // record must not lead the report out of its folders, nor count a run twice.
  if (!s.name.empty() && !is_folder_name(s.name))
    throw refuse(
        fmt::format("name {} is not one folder name (no '/', '.', '..' or control "
                    "characters)",
                    toml_string(s.name)));
  if (const auto* a = root["sweep"]["strategies"].as_array())
    for (const auto& item : *a) {
      const auto name = item.value_exact<std::string>();
      if (!name || !is_folder_name(*name) ||
          std::find(s.strategies.begin(), s.strategies.end(), *name) != s.strategies.end())
        throw refuse(
            fmt::format("strategies must be distinct folder names (no '/', '.', '..' or control "
                        "characters); item {} is {}",
                        s.strategies.size() + 1, name ? toml_string(*name) : "not a string"));
      s.strategies.push_back(*name);
    }
  if (const auto* a = root["sweep"]["seeds"].as_array())
    for (const auto& item : *a) {
      const auto seed = item.value_exact<int64_t>();
      if (!seed || *seed < 0 ||
          std::find(s.seeds.begin(), s.seeds.end(), static_cast<uint64_t>(*seed)) != s.seeds.end())
        throw refuse(fmt::format("seeds must be distinct integers >= 0; item {} is not",
                                 s.seeds.size() + 1));
      s.seeds.push_back(static_cast<uint64_t>(*seed));
    }
  if (s.name.empty() || s.metric.empty() || s.strategies.empty() || s.seeds.empty())
    throw UsageError(
        fmt::format("{}: not a sweep record (name, metric, strategies, seeds)", record));
  return s;
}

std::vector<StrategyData> read_strategies(const Sweep& sweep) {
  std::vector<StrategyData> data;
  for (const auto& strategy : sweep.strategies) {
    StrategyData d;
    d.name = strategy;
    for (uint64_t seed : sweep.seeds) {
      const fs::path run_dir = sweep.dir / strategy / fmt::format("seed{}", seed);
      const fs::path episodes = run_dir / "episodes.csv";
      // A run not started yet, or just started, is left out in silence; a finished run
      // without episodes, or an episodes.csv that is no file, is damage: said, then left out.
      const bool finished = fs::is_regular_file(run_dir / "summary.toml");
      if (!fs::is_regular_file(episodes)) {
        if (fs::exists(episodes) || finished)
          fmt::print(stderr, "gammarl: warning: {}: {}; the run is left out\n", run_dir.string(),
                     fs::exists(episodes) ? "episodes.csv is not a file"
                                          : "finished (summary.toml) but has no episodes.csv");
        continue;
      }
      Run run = read_run(run_dir, sweep.metric, seed);
      if (!run.metric.empty())
        d.runs.push_back(std::move(run));
      else if (finished)
        fmt::print(stderr,
                   "gammarl: warning: {}: finished (summary.toml) but episodes.csv has no "
                   "episodes; the run is left out\n",
                   run_dir.string());
    }
    data.push_back(std::move(d));
  }
  return data;
}

}  // namespace gammarl::experiments
