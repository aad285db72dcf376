#include "gammarl/core/options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>

#include "gammarl/core/error.hpp"

namespace gammarl {

void parse_option(const std::string& text, Options& options) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError(fmt::format("option '{}' is not of the form key=value", text));
  options[text.substr(0, eq)] = text.substr(eq + 1);
}

const std::string* OptionReader::find(const std::string& key) {
  known_.insert(key);
  const auto it = options_.find(key);
  return it == options_.end() ? nullptr : &it->second;
}

void OptionReader::fail(const std::string& key, const std::string& value,
                        const std::string& allowed) const {
  throw UsageError(
      fmt::format("{}: option '{}' = '{}' is invalid: expected {}", owner_, key, value, allowed));
}

namespace {
template <typename T>
bool parse_number(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}
}  // namespace

int64_t OptionReader::get_int(const std::string& key, int64_t fallback, int64_t min, int64_t max) {
  const std::string* text = find(key);
  if (!text) return fallback;
  int64_t value = 0;
  if (!parse_number(*text, value) || value < min || value > max)
    fail(key, *text, fmt::format("an integer in [{}, {}]", min, max));
  return value;
}

double OptionReader::get_double(const std::string& key, double fallback, double min, double max) {
  const std::string* text = find(key);
  if (!text) return fallback;
  double value = 0;
  if (!parse_number(*text, value) || !std::isfinite(value) || value < min || value > max)
    fail(key, *text, fmt::format("a number in [{}, {}]", min, max));
  return value;
}

bool OptionReader::get_bool(const std::string& key, bool fallback) {
  const std::string* text = find(key);
  if (!text) return fallback;
  if (*text == "true" || *text == "1") return true;
  if (*text == "false" || *text == "0") return false;
  fail(key, *text, "true or false");
}

std::string OptionReader::get_choice(const std::string& key, const std::string& fallback,
                                     const std::vector<std::string>& choices) {
  const std::string* text = find(key);
  if (!text) return fallback;
  for (const auto& choice : choices)
    if (*text == choice) return choice;
  fail(key, *text, fmt::format("one of {}", fmt::join(choices, ", ")));
}

namespace {
// Splits "a,b,c" into numbers; false if any part is not a finite number.
bool parse_list(const std::string& text, std::vector<double>& values) {
  values.clear();
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    double value = 0;
    if (!parse_number(text.substr(start, comma - start), value) || !std::isfinite(value))
      return false;
    values.push_back(value);
    start = comma + 1;
  }
  return true;
}
}  // namespace

std::vector<double> OptionReader::get_doubles(const std::string& key,
                                              const std::vector<double>& fallback) {
  const std::string* text = find(key);
  if (!text) return fallback;
  std::vector<double> values;
  if (!parse_list(*text, values) || values.size() != fallback.size())
    fail(key, *text, fmt::format("{} comma-separated numbers", fallback.size()));
  return values;
}

std::vector<double> OptionReader::get_number_list(const std::string& key,
                                                  const std::vector<double>& fallback) {
  const std::string* text = find(key);
  if (!text) return fallback;
  std::vector<double> values;
  if (!parse_list(*text, values)) fail(key, *text, "one or more comma-separated numbers");
  return values;
}

std::string OptionReader::get_string(const std::string& key, const std::string& fallback) {
  const std::string* text = find(key);
  return text ? *text : fallback;
}

void OptionReader::finish() const {
  for (const auto& [key, value] : options_)
    if (!known_.contains(key))
      throw UsageError(fmt::format("{}: unknown option '{}'; known options: {}", owner_, key,
                                   fmt::join(known_, ", ")));
}

}  // namespace gammarl
