#pragma once
// Append-only CSV metrics, flushed after every row so a crash loses nothing that was
// logged. On resume the file is cut back to its size at the checkpoint, so rows written
// after the checkpoint (and about to be produced again) are not duplicated.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace gammarl::train {

class CsvLog {
 public:
  // Creates the file with its header, or (resume) reopens it cut to `resume_size` bytes.
  CsvLog(const std::string& path, const std::vector<std::string>& columns,
         int64_t resume_size = -1);
  void row(const std::vector<std::string>& cells);
  int64_t size();  // bytes written so far (for checkpoints)
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  size_t columns_;
  std::ofstream out_;
};

// A number formatted for CSV: shortest round-trip form; "" for NaN (not applicable).
std::string cell(double value);

}  // namespace gammarl::train
