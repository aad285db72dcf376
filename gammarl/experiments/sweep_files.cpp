#include "gammarl/experiments/sweep_files.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "gammarl/core/files.hpp"
#include "gammarl/core/toml_parse.hpp"

namespace gammarl::experiments {
namespace fs = std::filesystem;

// Throws std::runtime_error naming the file when it cannot be read or has no usable gamma.
FrozenSource read_frozen_source(const fs::path& adaptive_dir) {
  FrozenSource source;
  source.summary = adaptive_dir / "summary.toml";
  const std::string path = source.summary.string();
  toml::table summary;
  try {
    summary = parse_toml_file(path, path);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot read {}: {}", path, e.what()));
  }
  const std::optional<double> gamma = summary["gamma"].value<double>();
  if (!gamma || !(*gamma > 0 && *gamma < 1))
    throw std::runtime_error(
        fmt::format("{}: 'gamma' is missing or not in (0, 1): no gamma to train at", path));
  source.gamma = *gamma;
  source.frozen = summary["frozen"].value_or(false);
  source.frozen_at_update = summary["frozen_at_update"].value_or(int64_t{-1});
  return source;
}

// frozen_from.toml in the run's folder: where its gamma came from (config.toml has the gamma).
void write_frozen_from(const fs::path& run_dir, const FrozenSource& source) {
  std::ofstream out(run_dir / "frozen_from.toml");
  out << "# frozen-control: trained at the gamma where the same seed's adaptive run ended\n"
      << fmt::format("gamma = {}\nfrozen = {}\nfrozen_at_update = {}\nsource = {}\n",
                     source.gamma, source.frozen ? "true" : "false", source.frozen_at_update,
                     toml_string(source.summary.string()));
}

namespace {
// The seeds of an earlier sweep.toml in the folder (none if there is none): a folder run with
// --seeds 1-5 and then --seeds 6-10 holds, and reports, all ten.
std::vector<uint64_t> recorded_seeds(const fs::path& record) {
  std::vector<uint64_t> seeds;
  if (!fs::exists(record)) return seeds;
  const toml::table root = parse_toml_file(record.string(), record.string());
  if (const auto* array = root["sweep"]["seeds"].as_array())
    for (const auto& item : *array)
      if (const auto seed = item.value<int64_t>(); seed && *seed >= 0)
        seeds.push_back(static_cast<uint64_t>(*seed));
  return seeds;
}

}  // namespace

void write_sweep_record(const SweepSpec& spec, const SweepOptions& options) {
  const fs::path record = fs::path(options.out_dir) / "sweep.toml";
  std::vector<uint64_t> seed_list = recorded_seeds(record);
  seed_list.insert(seed_list.end(), spec.seeds.begin(), spec.seeds.end());
  std::sort(seed_list.begin(), seed_list.end());
  seed_list.erase(std::unique(seed_list.begin(), seed_list.end()), seed_list.end());
  SweepSpec recorded = spec;
  recorded.seeds = seed_list;
  const std::vector<RunPlan> plan = plan_runs(recorded, options.scale);
  // Atomic: the tasks of a Slurm array write it at the same time (each the same text).
  std::ostringstream out;
  out << "# what `gammarl report` needs to read this sweep's runs\n[sweep]\n"
      << fmt::format("name = {}\nsource = {}\nconfig = {}\nscale = {}\n", toml_string(spec.name),
                     toml_string(spec.source), toml_string(spec.config), toml_string(options.scale))
      << fmt::format("metric = {}\ncurve = {}\n", toml_string(spec.metric), toml_string(spec.curve));
  std::vector<std::string> strategies, seeds, dirs;
  for (const auto& s : spec.strategies) strategies.push_back(toml_string(s.name));
  for (uint64_t s : seed_list) seeds.push_back(std::to_string(s));
  for (const auto& r : plan) dirs.push_back(toml_string(r.dir));
  out << fmt::format("strategies = [{}]\nseeds = [{}]\nruns = [{}]\n", fmt::join(strategies, ", "),
                     fmt::join(seeds, ", "), fmt::join(dirs, ", "));
  write_file_atomically(record, out.str());
}

}  // namespace gammarl::experiments
