#include "gammarl/train/csv_log.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "gammarl/core/error.hpp"

namespace gammarl::train {

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& columns,
               int64_t resume_size, uint64_t resume_checksum)
    : path_(path), columns_(columns.size()) {
  if (resume_size >= 0) {
    if (!std::filesystem::exists(path))
      throw UsageError(fmt::format("cannot resume: '{}' is missing", path));
    const auto bytes = read_file(path);
    if (static_cast<int64_t>(bytes.size()) < resume_size)
      throw UsageError(fmt::format(
          "cannot resume: '{}' has {} bytes, fewer than the {} of the checkpoint (it was "
          "truncated or edited since)",
          path, bytes.size(), resume_size));
    checksum_.update(std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                      static_cast<size_t>(resume_size)));
    if (resume_checksum != 0 && checksum_.digest() != resume_checksum)
      throw UsageError(fmt::format(
          "cannot resume: the first {} bytes of '{}' differ from those the checkpoint recorded "
          "(the file was edited since)",
          resume_size, path));
    std::filesystem::resize_file(path, static_cast<uintmax_t>(resume_size));
    size_ = resume_size;
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw io_error("write", path, errno);
  } else {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw io_error("write", path, errno);
    append(fmt::format("{}\n", fmt::join(columns, ",")));
  }
}

CsvLog::~CsvLog() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvLog::append(const std::string& text) {
  if (!write_all(fd_, text.data(), text.size())) {
    const int err = errno;
    // Leave the file a whole number of rows long: the next resume truncates anyway.
    const int ignored = ::ftruncate(fd_, static_cast<off_t>(size_));
    (void)ignored;
    throw io_error("write", path_, err);
  }
  size_ += static_cast<int64_t>(text.size());
  checksum_.update(text);
}

void CsvLog::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error(
        fmt::format("{}: {} cells for {} columns", path_, cells.size(), columns_));
  append(fmt::format("{}\n", fmt::join(cells, ",")));
}

std::string cell(double value) {
  return std::isnan(value) ? std::string() : fmt::format("{}", value);
}

}  // namespace gammarl::train
