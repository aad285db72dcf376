#pragma once
// Append-only CSV metrics. Every row is written through to the file at once and checked (a
// full disk is an IoError naming the file, never a silently lost row). The log keeps its
// size and a checksum of its bytes for checkpoints; on resume the file must still begin
// with exactly the bytes the checkpoint saw (else a clear error: it was edited or
// truncated), and is cut back to them, so rows written after the checkpoint (and about to
// be produced again) are not duplicated.
#include <cstdint>
#include <string>
#include <vector>

#include "gammarl/core/files.hpp"

namespace gammarl::train {

class CsvLog {
 public:
  // Creates the file with its header, or (resume_size >= 0) reopens it cut to
  // `resume_size` bytes after checking them against `resume_checksum` (0: not recorded).
  CsvLog(const std::string& path, const std::vector<std::string>& columns,
         int64_t resume_size = -1, uint64_t resume_checksum = 0);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  void row(const std::vector<std::string>& cells);
  int64_t size() const { return size_; }  // bytes written so far (for checkpoints)
  uint64_t checksum() const { return checksum_.digest(); }
  const std::string& path() const { return path_; }

 private:
  void append(const std::string& text);

  std::string path_;
  size_t columns_;
  int fd_ = -1;
  int64_t size_ = 0;
  StreamingChecksum checksum_;
};

// A number formatted for CSV: shortest round-trip form; "" for NaN (not applicable).
std::string cell(double value);

}  // namespace gammarl::train
