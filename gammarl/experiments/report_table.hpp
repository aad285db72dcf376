#pragma once
// The report's table of final performance (report.cpp's part for each sweep): one Row per
// strategy, the paired statistics against the best fixed gamma, table.csv and table.md, the
// headline and paired verdicts, and each task's finals for the aggregates across tasks.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "gammarl/experiments/aggregate.hpp"
#include "gammarl/experiments/report_across_tasks.hpp"
#include "gammarl/experiments/report_runs.hpp"
#include "gammarl/experiments/sweep_spec.hpp"

namespace gammarl::experiments {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  std::string strategy;
  int64_t runs = 0, finished = 0;
  MeanInterval final;
  std::map<uint64_t, double> final_by_seed;  // for the paired statistics
  std::map<uint64_t, double> gamma_by_seed;  // the gamma each run ended at
  uint64_t best_seed = 0;
  double best_final = kNaN, max_episode = kNaN, mean_episode = kNaN;
  MeanInterval gamma_end;
  double gamma_min = kNaN, gamma_max = kNaN;
  double frozen_at = kNaN;  // mean update at which adaptive froze (runs that froze)
  // Paired against the best fixed gamma (set by add_paired; not when there is none).
  bool paired = false, is_reference = false;
  PairedDifference difference;
  PairedVerdict verdict;
};

// v with `digits` decimals; "" for NaN.
std::string number(double v, int digits = 3);
bool is_fixed(const std::string& strategy);

Row table_row(const StrategyData& d);
// The fixed strategy with the highest mean final performance (nullptr: no fixed runs).
const Row* best_fixed(const std::vector<Row>& rows);
// `best` points into `rows` (whose size does not change here).
void add_paired(std::vector<Row>& rows, const Row* best, double margin);
void write_table_csv(const std::vector<Row>& rows, const Row* best, double margin,
                     const std::filesystem::path& path);
std::string table_markdown(const std::vector<Row>& rows, const Sweep& sweep, const Row* best,
                           double margin);
std::string headline_verdict(const Sweep& sweep, const Row* best, const Row* adaptive,
                             double margin);
std::string paired_verdict_line(const Sweep& sweep, const std::vector<Row>& rows, const Row* best,
                                double margin);
std::string paired_paragraph(const std::vector<Row>& rows, const Row* best, double margin,
                             double margin_fraction);
TaskFinals task_finals(const Sweep& sweep, const std::vector<Row>& rows, const Row* best);

}  // namespace gammarl::experiments
