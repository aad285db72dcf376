#pragma once
// Reads the reference traces recorded from Gymnasium 1.0.0 (tests/fixtures, copied from
// shared/reference): a CSV with a header, one row per step.
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gammarl::testing {

struct TraceRow {
  std::map<std::string, double> values;
  double operator[](const std::string& column) const { return values.at(column); }
};

inline std::vector<TraceRow> read_trace(const std::string& file) {
  std::ifstream in(std::string(GAMMARL_FIXTURES) + "/" + file);
  if (!in) throw std::runtime_error("missing fixture " + file);
  std::string line;
  auto next_line = [&] {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // the traces have CRLF endings
    return true;
  };
  next_line();
  std::vector<std::string> columns;
  for (std::stringstream header(line); std::getline(header, line, ',');) columns.push_back(line);
  std::vector<TraceRow> rows;
  while (next_line()) {
    if (line.empty()) continue;
    TraceRow row;
    std::stringstream cells(line);
    for (const auto& column : columns) {
      std::string cell;
      std::getline(cells, cell, ',');
      row.values[column] = std::stod(cell);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace gammarl::testing
