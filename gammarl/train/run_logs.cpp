#include "gammarl/train/run_logs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"

namespace gammarl::train {
namespace fs = std::filesystem;

const std::vector<std::string> RunLogs::kDiscountColumns = {
    "gamma", "gamma_hi", "adv_lo", "adv_hi", "adv_se", "moved", "sigma", "frozen"};

RunLogs::RunLogs(const std::string& run_dir, const std::vector<std::string>& env_metrics,
                 const std::vector<std::string>& learner_metrics,
                 const discount::Controller& controller, const TrainerState* resumed)
    : run_dir_(run_dir), learner_metrics_(learner_metrics), discount_columns_(kDiscountColumns) {
  for (const auto& [name, value] : controller.log_values())
    if (std::find(discount_columns_.begin(), discount_columns_.end(), name) ==
        discount_columns_.end())
      discount_columns_.push_back(name);
  std::vector<std::string> episode_columns = {"episode", "env_steps", "env",
                                              "return",  "length",    "terminated"};
  episode_columns.insert(episode_columns.end(), env_metrics.begin(), env_metrics.end());
  episode_columns.push_back("gamma");
  std::vector<std::string> update_columns = {"update", "env_steps", "episodes"};
  update_columns.insert(update_columns.end(), learner_metrics_.begin(), learner_metrics_.end());
  update_columns.insert(update_columns.end(), discount_columns_.begin(), discount_columns_.end());
  const fs::path dir(run_dir);
  episodes_.emplace((dir / "episodes.csv").string(), episode_columns,
                    resumed ? resumed->episodes_csv_size : -1,
                    resumed ? resumed->episodes_csv_hash : 0);
  updates_.emplace((dir / "updates.csv").string(), update_columns,
                   resumed ? resumed->updates_csv_size : -1,
                   resumed ? resumed->updates_csv_hash : 0);
  timing_.open(dir / "timing.csv", resumed ? std::ios::app : std::ios::trunc);
  if (!resumed) timing_ << "update,env_steps,wall_s,steps_per_s\n";
}

void RunLogs::on_episode(const EpisodeEvent& e) {
  std::vector<std::string> row = {std::to_string(e.episode),
                                  std::to_string(e.env_steps),
                                  std::to_string(e.record.env_index),
                                  cell(e.record.episode_return),
                                  std::to_string(e.record.length),
                                  e.record.terminated ? "1" : "0"};
  for (double value : e.record.metrics) row.push_back(cell(value));
  row.push_back(cell(e.gamma));
  episodes_->row(row);
}

void RunLogs::on_update(const UpdateEvent& u) {
  std::map<std::string, double> values;
  for (const Metric& m : u.result.metrics) values[m.name] = m.value;
  std::vector<std::string> row = {std::to_string(u.update), std::to_string(u.env_steps),
                                  std::to_string(u.episodes)};
  for (const std::string& name : learner_metrics_) {
    const auto it = values.find(name);
    if (it == values.end())
      throw std::logic_error(fmt::format("updates.csv: the learner reported no '{}'", name));
    row.push_back(cell(it->second));
  }
  values.clear();
  for (const auto& [name, value] : u.controller.log_values()) values[name] = value;
  // The measurement's own columns: A of the first and second discounts measured.
  const discount::Measurement& m = u.result.measurement;
  if (!m.advantage.empty()) values["adv_lo"] = m.advantage[0];
  if (m.advantage.size() > 1) values["adv_hi"] = m.advantage[1];
  for (const std::string& column : discount_columns_) {
    const auto it = values.find(column);
    row.push_back(it == values.end() ? "" : cell(it->second));
  }
  updates_->row(row);
  timing_ << fmt::format("{},{},{:.3f},{:.1f}\n", u.update, u.env_steps, u.wall_s, u.steps_per_s)
          << std::flush;
  if (!timing_) throw io_error("write", fs::path(run_dir_) / "timing.csv", errno);
}

void RunLogs::record_in(TrainerState& state) const {
  state.episodes_csv_size = episodes_->size();
  state.updates_csv_size = updates_->size();
  state.episodes_csv_hash = episodes_->checksum();
  state.updates_csv_hash = updates_->checksum();
}

}  // namespace gammarl::train
