#include "gammarl/train/summary.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <sstream>

#include "gammarl/core/files.hpp"
#include "gammarl/core/build_info.hpp"

namespace gammarl::train {

void write_summary(const std::string& run_dir, const TrainSummary& summary,
                   const discount::Controller& controller, bool stopped_at_freeze, int ranks) {
  std::ostringstream out;
  out << "# written when the run reached run.total_steps\n"
      << fmt::format("updates = {}\nenv_steps = {}\nepisodes = {}\nschedule = \"{}\"\n",
                     summary.updates, summary.env_steps, summary.episodes, summary.schedule)
      << fmt::format("gamma = {}\nfrozen = {}\nfrozen_at_update = {}\n", summary.gamma,
                     summary.frozen ? "true" : "false", summary.frozen_at_update)
      << fmt::format("stopped_at_freeze = {}\n", stopped_at_freeze ? "true" : "false");
  if (ranks > 1) out << fmt::format("ranks = {}\n", ranks);
  for (const auto& [key, value] : controller.summary_values())
    out << fmt::format("{} = {}\n", key, value);
  out << build_info_toml();  // a table: after every top-level key
  write_file_atomically(std::filesystem::path(run_dir) / "summary.toml", out.str());
}

}  // namespace gammarl::train
