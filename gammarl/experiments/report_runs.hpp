#pragma once
// What `gammarl report` reads from a sweep's output folder: its record (sweep.toml) and, per
// strategy and seed, the run's episodes.csv, updates.csv and summary.toml.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace gammarl::experiments {

// A CSV file as text cells, with its header; rows of another length (a line being written
// when it was read) are left out.
struct Csv {
  std::filesystem::path path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int64_t> lines;                 // each row's line number in the file (1: header)
  int column(const std::string& name) const;  // -1 if absent
  // NaN for empty cells (and for every row when column is -1); a cell that is not wholly a
  // number (`abc`, `5x`, `1e999`) is a UsageError naming the file, line, column and cell.
  std::vector<double> numbers(int column) const;
};
Csv read_csv(const std::filesystem::path& path);  // empty if the file is absent

struct Run {
  uint64_t seed = 0;
  bool finished = false;                           // it has summary.toml
  std::vector<double> metric;                      // per episode
  std::vector<double> env_steps, gamma, gamma_hi;  // per update
  double final_gamma = std::numeric_limits<double>::quiet_NaN();
  int64_t frozen_at_update = -1;
  double train_seconds = 0;  // its trainings' wall time (timing.csv; every process of a resumed run)
};

struct StrategyData {
  std::string name;
  std::vector<Run> runs;  // the seeds with a non-empty episodes.csv
};

// A sweep record (sweep.toml, written by `gammarl sweep`).
struct Sweep {
  std::filesystem::path dir;
  std::string name, scale, metric, curve;
  std::vector<std::string> strategies;
  std::vector<uint64_t> seeds;
};

// Throws UsageError naming the file when it is not a sweep record.
Sweep read_sweep(const std::filesystem::path& dir);

// Every strategy of the sweep, in its order, with the runs found in DIR/<strategy>/seed<N>/.
// Throws UsageError when an episodes.csv lacks the sweep's metric.
std::vector<StrategyData> read_strategies(const Sweep& sweep);

}  // namespace gammarl::experiments
