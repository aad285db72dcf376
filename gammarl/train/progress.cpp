#include "gammarl/train/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <numeric>

#include "gammarl/core/duration.hpp"

namespace gammarl::train {

Progress::Progress(bool enabled, std::vector<std::string> metric_names)
    : enabled_(enabled), tty_(isatty(STDERR_FILENO)), metric_names_(std::move(metric_names)) {}

void Progress::on_episode(const EpisodeEvent& e) {
  returns_.push_back(e.record.episode_return);
  recent_metrics_.push_back(e.record.metrics);
  if (returns_.size() > kWindow) {
    returns_.pop_front();
    recent_metrics_.pop_front();
  }
}

void Progress::on_update(const UpdateEvent& u) {
  if (!enabled_) return;
  const bool final_line = u.update == u.updates;
  const auto now = std::chrono::steady_clock::now();
  if (!tty_ && !final_line && now - last_print_ < std::chrono::seconds(10)) return;
  last_print_ = now;
  std::string line = fmt::format("update {}/{} | steps {} | {:.0f} steps/s", u.update, u.updates,
                                 u.env_steps, u.steps_per_s);
  if (!returns_.empty()) {
    line += fmt::format(" | return {:.2f}",
                        std::accumulate(returns_.begin(), returns_.end(), 0.0) / returns_.size());
    for (size_t m = 0; m < metric_names_.size(); ++m) {
      double sum = 0;
      for (const auto& row : recent_metrics_) sum += row[m];
      line += fmt::format(" | {} {:.2f}", metric_names_[m], sum / recent_metrics_.size());
    }
  }
  line += fmt::format(" | gamma {:.4f} | ETA {}", u.controller.gamma(),
                      format_duration(static_cast<double>(u.total_steps - u.env_steps) /
                                      std::max(u.steps_per_s, 1e-9)));
  fmt::print(stderr, "{}{}{}", tty_ ? "\r\x1b[K" : "", line, tty_ && !final_line ? "" : "\n");
}

}  // namespace gammarl::train
