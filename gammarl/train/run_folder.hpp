#pragma once
// Where a run may write: a new run needs a new or empty folder (never / or the home folder,
// never among someone's files); a resumed one, a run folder.
#include <filesystem>

namespace gammarl::train {

// Throws a UsageError naming the folder when a new run may not start in it.
void check_new_run_dir(const std::filesystem::path& run_dir);
// Creates it; a folder that cannot be made is an IoError in gammarl's words (exit 1).
void create_run_dir(const std::filesystem::path& run_dir);

}  // namespace gammarl::train
