#pragma once
// One training at a time in a run folder. `train` and `train --resume` hold an exclusive
// flock on run_dir/.lock while they run; a second one (a Slurm requeue racing a resume by
// hand, say) is refused with a UsageError naming the holder (pid, host, start time, command),
// instead of both appending to the same CSVs. The lock dies with its process, so a run killed
// with -9 leaves nothing to clean up; the file itself stays, holding the last holder's line.
#include <filesystem>

namespace gammarl::train {

class RunLock {
 public:
  // Takes the lock, creating run_dir/.lock; the folder must exist. A folder the process
  // cannot write in (read-only, not its own) is an IoError saying so (exit 1).
  explicit RunLock(const std::filesystem::path& run_dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace gammarl::train
