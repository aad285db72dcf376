#pragma once
// The live progress line on stderr: update, steps, speed, the recent mean return and
// environment metrics, gamma, and the time left. On a terminal it rewrites one line;
// otherwise (a log file) it prints one line every 10 s and at the end.
#include <chrono>
#include <deque>
#include <string>
#include <vector>

#include "gammarl/train/observers.hpp"

namespace gammarl::train {

class Progress final : public Observer {
 public:
  Progress(bool enabled, std::vector<std::string> metric_names);
  void on_episode(const EpisodeEvent& e) override;
  void on_update(const UpdateEvent& u) override;

 private:
  static constexpr size_t kWindow = 20;
  bool enabled_, tty_;
  std::vector<std::string> metric_names_;
  std::deque<double> returns_;
  std::deque<std::vector<double>> recent_metrics_;
  std::chrono::steady_clock::time_point last_print_{};
};

}  // namespace gammarl::train
