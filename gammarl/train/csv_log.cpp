#include "gammarl/train/csv_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace gammarl::train {

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& columns,
               int64_t resume_size)
    : path_(path), columns_(columns.size()) {
  if (resume_size >= 0) {
    if (!std::filesystem::exists(path))
      throw std::runtime_error(fmt::format("cannot resume: '{}' is missing", path));
    std::filesystem::resize_file(path, static_cast<uintmax_t>(resume_size));
    out_.open(path, std::ios::app);
  } else {
    out_.open(path, std::ios::trunc);
    out_ << fmt::format("{}\n", fmt::join(columns, ","));
  }
  if (!out_) throw std::runtime_error(fmt::format("cannot write '{}'", path));
  out_.flush();
}

void CsvLog::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error(
        fmt::format("{}: {} cells for {} columns", path_, cells.size(), columns_));
  out_ << fmt::format("{}\n", fmt::join(cells, ","));
  out_.flush();
}

int64_t CsvLog::size() {
  out_.flush();
  return static_cast<int64_t>(std::filesystem::file_size(path_));
}

std::string cell(double value) {
  return std::isnan(value) ? std::string() : fmt::format("{}", value);
}

}  // namespace gammarl::train
