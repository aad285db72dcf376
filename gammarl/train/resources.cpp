#include "gammarl/train/resources.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gammarl/core/error.hpp"
#include "gammarl/train/learner.hpp"

namespace gammarl::train {
namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

int64_t mem_available_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  int64_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<int64_t>(pages) * page : -1;
}

int64_t virtual_bytes() {
  std::ifstream in("/proc/self/statm");
  int64_t pages = 0;
  in >> pages;
  return pages * static_cast<int64_t>(sysconf(_SC_PAGESIZE));
}

int64_t available_from_machine() {
  int64_t available = mem_available_bytes();
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const int64_t room = static_cast<int64_t>(limit.rlim_cur) - virtual_bytes();
    available = available < 0 ? room : std::min(available, room);
  }
  return available;
}

// Parameters of a stack of dense layers in -> widths... -> out.
int64_t dense_parameters(int64_t in, const std::vector<int64_t>& widths, int64_t out) {
  int64_t total = 0, from = in;
  for (int64_t w : widths) total += (from + 1) * w, from = w;
  return total + (from + 1) * out;
}

// A size for a message: KiB below a MiB, MiB below a GiB, else GiB.
std::string size_text(double bytes) {
  if (bytes < 1024.0 * 1024.0) return fmt::format("{:.0f} KiB", bytes / 1024.0);
  if (bytes < kGiB) return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0));
  return fmt::format("{:.1f} GiB", bytes / kGiB);
}

}  // namespace

int64_t max_threads() {
  return std::max<int64_t>(4, 4 * static_cast<int64_t>(std::thread::hardware_concurrency()));
}

void check_threads(const std::string& field, int64_t threads) {
  if (threads < 1)
    throw FieldError(field, fmt::format("{} = {} is invalid: expected at least 1", field, threads));
  if (threads > max_threads())
    throw FieldError(
        field,
        fmt::format("{} = {} is invalid: expected at most {} (4 x the {} cores of this machine)",
                    field, threads, max_threads(), std::thread::hardware_concurrency()));
}

void check_env_memory(const std::string& field, int64_t num_envs, int64_t per_env_bytes,
                      const std::string& env_name, int64_t available_bytes) {
  if (num_envs < 1)
    throw FieldError(field,
                     fmt::format("{} = {} is invalid: expected at least 1", field, num_envs));
  const double per_env = static_cast<double>(std::max<int64_t>(per_env_bytes, 0));
  const double total = static_cast<double>(num_envs) * per_env;
  const int64_t available = available_bytes >= 0 ? available_bytes : available_from_machine();
  if (available < 0 || total <= static_cast<double>(available)) return;
  throw FieldError(
      field,
      fmt::format(
          "{} = {} asks for about {} (about {} per {} environment), but {} is available: lower {}",
          field, num_envs, size_text(total), size_text(per_env), env_name,
          size_text(static_cast<double>(available)), field));
}

int64_t resident_bytes() {
  std::ifstream in("/proc/self/statm");
  int64_t size = 0, resident = 0;
  in >> size >> resident;
  return resident * static_cast<int64_t>(sysconf(_SC_PAGESIZE));
}

int64_t env_bytes_since(int64_t resident_before) {
  return std::max<int64_t>(resident_bytes() - resident_before, 64 * 1024);
}

void check_thread_counts(const RunConfig& config) {
  for (const auto& [field, value] : {std::pair{"run.env_threads", config.env_threads},
                                     std::pair{"run.torch_threads", config.torch_threads}})
    check_threads(field, value);
}

void check_resources(const RunConfig& config, int64_t observation_size, int64_t action_size,
                     int64_t per_env_bytes, int64_t available_bytes) {
  check_thread_counts(config);

  const int64_t envs = num_envs(config);
  const int64_t available = available_bytes >= 0 ? available_bytes : available_from_machine();
  // The environments alone first (the rule the Python VectorEnv applies), then the whole run.
  check_env_memory(fmt::format("{}.num_envs", config.algo), envs, per_env_bytes, config.env,
                   available);
  const double floats = 4.0;
  std::vector<std::pair<std::string, double>> parts;  // field, bytes
  parts.emplace_back(fmt::format("{}.num_envs = {}", config.algo, envs),
                     static_cast<double>(envs) * static_cast<double>(std::max<int64_t>(per_env_bytes, 0)));
  if (config.algo == "sac") {
    const auto& s = config.sac;
    const double row = static_cast<double>(2 * observation_size + action_size + 2) * floats;
    // The buffer, and its copy in a checkpoint being written (save_replay).
    parts.emplace_back(fmt::format("sac.buffer_size = {}", s.buffer_size),
                       static_cast<double>(s.buffer_size) * row * (s.save_replay ? 2.0 : 1.0));
    const int64_t actor = dense_parameters(observation_size, s.hidden, 2 * action_size);
    const int64_t critic = dense_parameters(observation_size + action_size, s.hidden, 2);
    // Parameters, gradients and Adam's two moments; the twins, their targets and probes.
    parts.emplace_back("sac.hidden", static_cast<double>(actor + 6 * critic) * 4.0 * floats);
  } else {
    const auto& p = config.ppo;
    parts.emplace_back(
        fmt::format("ppo.rollout_steps = {} x ppo.num_envs = {}", p.rollout_steps, p.num_envs),
        static_cast<double>(p.rollout_steps) * static_cast<double>(p.num_envs) *
            static_cast<double>(observation_size + 8) * floats * 2.0);
    parts.emplace_back("network.hidden",
                       static_cast<double>(dense_parameters(observation_size, config.network.hidden,
                                                            action_size + 2)) *
                           4.0 * floats);
  }
  double total = 0;
  for (const auto& [field, bytes] : parts) total += bytes;
  if (available < 0 || total <= static_cast<double>(available)) return;
  const auto largest = std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) {
    return a.second < b.second;
  });
  throw UsageError(fmt::format(
      "the run needs about {:.2f} GiB, {:.2f} GiB of it for {}, but {:.2f} GiB is available: "
      "lower that field",
      total / kGiB, largest->second / kGiB, largest->first, static_cast<double>(available) / kGiB));
}

}  // namespace gammarl::train
