#pragma once
// A run's metric files, written by rank 0 as the training goes (docs/cli.md, "run folder"):
// episodes.csv (one row per finished episode), updates.csv (one row per update: the
// learner's metrics, then the discount columns) and timing.csv (wall-clock figures, apart
// from the reproducible ones). Cells are filled by column name, never by position.
//
// The discount columns are the same for every controller, so that runs of different
// strategies line up in one report: gamma, gamma_hi, adv_lo, adv_hi, adv_se, moved, sigma,
// frozen (empty where a controller has no such value). adv_lo and adv_hi are the
// measurement's (A of the first and second discount measured); the rest are the
// controller's log_values(). A controller's other values get columns after these.
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/csv_log.hpp"
#include "gammarl/train/observers.hpp"

namespace gammarl::train {

class RunLogs final : public Observer {
 public:
  // resumed: the checkpoint's state (the files are cut back to what it saw), or none for a
  // new run. env_metrics: the environment's per-episode metrics; learner_metrics: the
  // learner's metric_names(); controller: its log_values() name the extra columns.
  RunLogs(const std::string& run_dir, const std::vector<std::string>& env_metrics,
          const std::vector<std::string>& learner_metrics, const discount::Controller& controller,
          const TrainerState* resumed);
  void on_episode(const EpisodeEvent& e) override;
  void on_update(const UpdateEvent& u) override;
  // The files' sizes and checksums, for a checkpoint.
  void record_in(TrainerState& state) const;

  static const std::vector<std::string> kDiscountColumns;

 private:
  std::string run_dir_;
  std::vector<std::string> learner_metrics_, discount_columns_;
  std::optional<CsvLog> episodes_, updates_;
  std::ofstream timing_;
};

}  // namespace gammarl::train
