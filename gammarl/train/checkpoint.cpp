#include "gammarl/train/checkpoint.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "gammarl/core/files.hpp"
#include "gammarl/core/serialize.hpp"

namespace gammarl::train {
namespace fs = std::filesystem;
namespace {

constexpr uint32_t kMagic = 0x47524C43;  // "GRLC"
// 1: no manifest, no CSV checksums or config (still read); 2: manifest.txt required.
constexpr uint32_t kVersion = 2;
constexpr const char* kManifest = "manifest.txt";

// manifest.txt: one line per file, "<xxh3 hex> <bytes> <path relative to the checkpoint>",
// sorted by path; the manifest does not list itself.
std::string manifest_of(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() != kManifest)
      names.push_back(fs::relative(entry.path(), dir).generic_string());
  std::sort(names.begin(), names.end());
  std::string text;
  for (const auto& name : names) {
    const auto bytes = read_file(dir / name);
    text += fmt::format("{:016x} {} {}\n", checksum(bytes), bytes.size(), name);
  }
  return text;
}

uint32_t version_of(const fs::path& dir) {
  const auto bytes = read_file(dir / "state.bin");
  StateReader in(bytes);
  if (in.read<uint32_t>() != kMagic) return 0;
  return in.read<uint32_t>();
}

std::vector<fs::path> checkpoints_newest_first(const fs::path& root) {
  std::vector<fs::path> all;
  if (!fs::is_directory(root)) return all;
  for (const auto& entry : fs::directory_iterator(root))
    if (entry.is_directory() && entry.path().filename().string().rfind("update-", 0) == 0 &&
        entry.path().extension() != ".tmp")
      all.push_back(entry.path());
  std::sort(all.rbegin(), all.rend());
  return all;
}

}  // namespace

std::string write_checkpoint(const std::string& run_dir, const TrainerState& state,
                             const std::function<void(const std::string&)>& save_learner,
                             int64_t keep) {
  const fs::path root = fs::path(run_dir) / "checkpoints";
  fs::create_directories(root);
  const std::string name = fmt::format("update-{:06d}", state.update);
  const fs::path tmp = root / (name + ".tmp");
  const fs::path final_dir = root / name;
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    save_learner(tmp.string());

    StateWriter out;
    out.write(kMagic);
    out.write(kVersion);
    out.write(state.update);
    out.write(state.env_steps);
    out.write(state.episodes);
    out.write(state.frozen_at_update);
    out.write(state.sampler);
    out.write<uint64_t>(state.schedule.size());
    for (const auto& [key, value] : state.schedule) {
      out.write_string(key);
      out.write(value);
    }
    out.write_vector(state.environments);
    out.write(state.episodes_csv_size);
    out.write(state.updates_csv_size);
    out.write(state.episodes_csv_hash);
    out.write(state.updates_csv_hash);
    out.write_string(state.config);
    write_file_atomically(tmp / "state.bin", out.data());
    write_file_atomically(tmp / kManifest, manifest_of(tmp));
    sync_directory(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);  // leave no half checkpoint behind (a full disk, say)
    throw;
  }

  fs::remove_all(final_dir);
  fs::rename(tmp, final_dir);
  sync_directory(root);
  write_file_atomically(root / "latest", name + "\n");
  sync_directory(root);

  // Keep the newest `keep` checkpoints.
  const auto all = checkpoints_newest_first(root);
  for (size_t i = static_cast<size_t>(std::max<int64_t>(keep, 1)); i < all.size(); ++i)
    fs::remove_all(all[i]);
  return final_dir.string();
}

std::string verify_checkpoint(const std::string& checkpoint_dir,
                              const std::set<std::string>& may_be_missing) {
  const fs::path dir(checkpoint_dir);
  try {
    if (!fs::exists(dir / "state.bin")) return "state.bin is missing";
    if (!fs::exists(dir / kManifest))
      return version_of(dir) == 1 ? "" : "manifest.txt is missing";  // version 1 had none
    const auto stored = read_file(dir / kManifest);
    std::istringstream lines(std::string(stored.begin(), stored.end()));
    std::set<std::string> listed;
    std::string line;
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      std::string hash, size, name;
      if (!(fields >> hash >> size) || !std::getline(fields >> std::ws, name) || name.empty())
        return "manifest.txt is garbled";
      listed.insert(name);
      if (!fs::exists(dir / name)) {
        if (may_be_missing.contains(name)) continue;
        return fmt::format("{} is missing", name);
      }
      const auto bytes = read_file(dir / name);
      if (fmt::format("{:016x} {}", checksum(bytes), bytes.size()) != hash + " " + size)
        return fmt::format("{} does not match its checksum or size", name);
    }
    for (const auto& entry : fs::recursive_directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename() != kManifest &&
          !listed.contains(fs::relative(entry.path(), dir).generic_string()))
        return fmt::format("it holds {}, which its manifest does not list",
                           fs::relative(entry.path(), dir).generic_string());
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::optional<std::string> latest_checkpoint(const std::string& run_dir,
                                             const std::set<std::string>& may_be_missing) {
  const fs::path root = fs::path(run_dir) / "checkpoints";
  std::vector<fs::path> candidates;
  if (fs::exists(root / "latest")) {
    const auto bytes = read_file(root / "latest");
    std::string name(bytes.begin(), bytes.end());
    name.erase(std::remove_if(name.begin(), name.end(), [](char c) { return c == '\n'; }),
               name.end());
    if (!name.empty() && name.find('/') == std::string::npos && fs::is_directory(root / name))
      candidates.push_back(root / name);
  }
  for (const auto& dir : checkpoints_newest_first(root))
    if (std::find(candidates.begin(), candidates.end(), dir) == candidates.end())
      candidates.push_back(dir);
  if (candidates.empty()) return std::nullopt;
  std::vector<std::string> damaged;
  for (const auto& dir : candidates) {
    const std::string problem = verify_checkpoint(dir.string(), may_be_missing);
    if (problem.empty()) {
      if (!damaged.empty())
        fmt::print(stderr, "gammarl: warning: checkpoint {}; using '{}'\n",
                   fmt::join(damaged, "; "), dir.string());
      return dir.string();
    }
    damaged.push_back(fmt::format("'{}' is damaged ({})", dir.string(), problem));
  }
  throw std::runtime_error(
      fmt::format("no intact checkpoint in '{}': {}", root.string(), fmt::join(damaged, "; ")));
}

TrainerState read_trainer_state(const std::string& checkpoint_dir) {
  const auto bytes = read_file(fs::path(checkpoint_dir) / "state.bin");
  StateReader in(bytes);
  if (in.read<uint32_t>() != kMagic)
    throw std::runtime_error(fmt::format("'{}' is not a gammarl checkpoint", checkpoint_dir));
  const auto version = in.read<uint32_t>();
  if (version != 1 && version != kVersion)
    throw std::runtime_error(fmt::format("'{}' has another checkpoint version", checkpoint_dir));
  TrainerState state;
  try {
    state.update = in.read<int64_t>();
    state.env_steps = in.read<int64_t>();
    state.episodes = in.read<int64_t>();
    state.frozen_at_update = in.read<int64_t>();
    state.sampler = in.read<Rng::State>();
    const auto entries = in.read<uint64_t>();
    for (uint64_t i = 0; i < entries; ++i) {
      std::string key = in.read_string();
      state.schedule[key] = in.read<double>();
    }
    state.environments = in.read_vector<uint8_t>();
    state.episodes_csv_size = in.read<int64_t>();
    state.updates_csv_size = in.read<int64_t>();
    if (version >= 2) {
      state.episodes_csv_hash = in.read<uint64_t>();
      state.updates_csv_hash = in.read<uint64_t>();
      state.config = in.read_string();
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("'{}/state.bin': {}", checkpoint_dir, e.what()));
  }
  return state;
}

}  // namespace gammarl::train
