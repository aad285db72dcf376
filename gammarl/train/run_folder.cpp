#include "gammarl/train/run_folder.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <set>
#include <string>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"

namespace gammarl::train {
namespace fs = std::filesystem;

// A new run writes into a new or empty folder only: never into / or the home folder, and
// never among someone's files (`--out .` in a source tree, say).
void check_new_run_dir(const fs::path& run_dir) {
  std::error_code ec;
  const fs::path where = fs::weakly_canonical(fs::absolute(run_dir), ec);
  const char* home = std::getenv("HOME");
  if (where == where.root_path() ||
      (home != nullptr && *home != '\0' && where == fs::weakly_canonical(home, ec)))
    throw UsageError(fmt::format(
        "--out '{}' is {}: a run needs a folder of its own (e.g. runs/NAME)", run_dir.string(),
        where == where.root_path() ? "the root folder" : "the home folder"));
  if (!fs::exists(run_dir)) return;
  if (!fs::is_directory(run_dir))
    throw UsageError(fmt::format("--out '{}' is a file, not a folder", run_dir.string()));
  if (fs::exists(run_dir / "config.toml"))
    throw UsageError(
        fmt::format("'{}' already holds a run: resume it with --resume, or choose another --out",
                    run_dir.string()));
  // What a sweep puts in a run's folder before it starts the training, and the lock of a
  // training that stopped before it wrote config.toml.
  static const std::set<std::string> kSweepFiles = {"train.log", "frozen_from.toml", ".lock"};
  for (const auto& entry : fs::directory_iterator(run_dir))
    if (!kSweepFiles.contains(entry.path().filename().string()))
      throw UsageError(fmt::format(
          "--out '{}' is a folder with other files in it ({}): choose a new or empty folder",
          run_dir.string(), entry.path().filename().string()));
}

// A new run's folder; one that cannot be made (a read-only disk, no permission) is a
// runtime failure (exit 1) in gammarl's own words, not std::filesystem's.
void create_run_dir(const fs::path& run_dir) {
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  if (ec)
    throw IoError(fmt::format("cannot create the run folder '{}': {}", run_dir.string(),
                              ec.message()));
}

}  // namespace gammarl::train
