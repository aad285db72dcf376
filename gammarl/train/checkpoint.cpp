#include "gammarl/train/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "gammarl/core/serialize.hpp"

namespace gammarl::train {
namespace fs = std::filesystem;
namespace {

constexpr uint32_t kMagic = 0x47524C43;  // "GRLC"
constexpr uint32_t kVersion = 1;

void write_file_atomically(const fs::path& path, const std::vector<uint8_t>& bytes) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", tmp.string()));
  }
  fs::rename(tmp, path);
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
  write_file_atomically(tmp / "state.bin", out.data());

  fs::remove_all(final_dir);
  fs::rename(tmp, final_dir);
  const std::string pointer = name + "\n";
  write_file_atomically(root / "latest", std::vector<uint8_t>(pointer.begin(), pointer.end()));

  // Keep the newest `keep` checkpoints.
  std::vector<fs::path> all;
  for (const auto& entry : fs::directory_iterator(root))
    if (entry.is_directory() && entry.path().filename().string().rfind("update-", 0) == 0 &&
        entry.path().extension() != ".tmp")
      all.push_back(entry.path());
  std::sort(all.begin(), all.end());
  for (size_t i = 0; i + static_cast<size_t>(keep) < all.size(); ++i) fs::remove_all(all[i]);
  return final_dir.string();
}

std::optional<std::string> latest_checkpoint(const std::string& run_dir) {
  const fs::path root = fs::path(run_dir) / "checkpoints";
  std::ifstream in(root / "latest");
  std::string name;
  if (!(in >> name)) return std::nullopt;
  const fs::path dir = root / name;
  if (!fs::exists(dir / "state.bin")) return std::nullopt;
  return dir.string();
}

TrainerState read_trainer_state(const std::string& checkpoint_dir) {
  std::ifstream file(fs::path(checkpoint_dir) / "state.bin", std::ios::binary);
  if (!file) throw std::runtime_error(fmt::format("cannot read '{}/state.bin'", checkpoint_dir));
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                                   std::istreambuf_iterator<char>());
  StateReader in(bytes);
  if (in.read<uint32_t>() != kMagic)
    throw std::runtime_error(fmt::format("'{}' is not a gammarl checkpoint", checkpoint_dir));
  if (in.read<uint32_t>() != kVersion)
    throw std::runtime_error(fmt::format("'{}' has another checkpoint version", checkpoint_dir));
  TrainerState state;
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
  return state;
}

}  // namespace gammarl::train
