#include "gammarl/core/options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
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

namespace {
thread_local OptionRecorder* g_recorder = nullptr;

std::string list_text(const std::vector<double>& values) {
  return fmt::format("{}", fmt::join(values, ","));
}
// The upper bounds that mean "no limit" are shown as such.
std::string int_range(int64_t min, int64_t max) {
  return max >= (int64_t{1} << 40) ? fmt::format("an integer >= {}", min)
                                   : fmt::format("an integer in [{}, {}]", min, max);
}
}  // namespace

OptionRecorder::OptionRecorder() : previous_(g_recorder) { g_recorder = this; }
OptionRecorder::~OptionRecorder() { g_recorder = previous_; }

const std::string* OptionReader::find(const std::string& key, const char* type,
                                      const std::string& fallback, const std::string& allowed,
                                      const std::string& doc) {
  if (g_recorder != nullptr && !known_.contains(key)) {
    auto& list = g_recorder->options_;
    if (std::none_of(list.begin(), list.end(), [&](const OptionInfo& o) { return o.key == key; }))
      list.push_back({key, type, fallback, allowed, doc});
  }
  known_.insert(key);
  const auto it = options_.find(key);
  return it == options_.end() ? nullptr : &it->second;
}

void OptionReader::fail(const std::string& key, const std::string& value,
                        const std::string& allowed) const {
  throw FieldError(
      key, fmt::format("{}: option '{}' = '{}' is invalid: expected {}", owner_, key, value, allowed));
}

namespace {
template <typename T>
bool parse_number(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}
}  // namespace

int64_t OptionReader::get_int(const std::string& key, int64_t fallback, int64_t min, int64_t max,
                              const std::string& doc) {
  const std::string allowed = int_range(min, max);
  const std::string* text = find(key, "integer", std::to_string(fallback), allowed, doc);
  if (!text) return fallback;
  int64_t value = 0;
  if (!parse_number(*text, value) || value < min || value > max) fail(key, *text, allowed);
  return value;
}

double OptionReader::get_double(const std::string& key, double fallback, double min, double max,
                                const std::string& doc) {
  const std::string allowed = fmt::format("a number in [{}, {}]", min, max);
  const std::string* text = find(key, "number", fmt::format("{}", fallback), allowed, doc);
  if (!text) return fallback;
  double value = 0;
  if (!parse_number(*text, value) || !std::isfinite(value) || value < min || value > max)
    fail(key, *text, allowed);
  return value;
}

bool OptionReader::get_bool(const std::string& key, bool fallback, const std::string& doc) {
  const std::string* text = find(key, "bool", fallback ? "true" : "false", "true or false", doc);
  if (!text) return fallback;
  if (*text == "true" || *text == "1") return true;
  if (*text == "false" || *text == "0") return false;
  fail(key, *text, "true or false");
}

std::string OptionReader::get_choice(const std::string& key, const std::string& fallback,
                                     const std::vector<std::string>& choices,
                                     const std::string& doc) {
  const std::string allowed = fmt::format("one of {}", fmt::join(choices, ", "));
  const std::string* text = find(key, "choice", fallback, allowed, doc);
  if (!text) return fallback;
  for (const auto& choice : choices)
    if (*text == choice) return choice;
  fail(key, *text, allowed);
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
                                              const std::vector<double>& fallback,
                                              const std::string& doc) {
  const std::string allowed = fmt::format("{} comma-separated numbers", fallback.size());
  const std::string* text = find(key, "numbers", list_text(fallback), allowed, doc);
  if (!text) return fallback;
  std::vector<double> values;
  if (!parse_list(*text, values) || values.size() != fallback.size()) fail(key, *text, allowed);
  return values;
}

std::vector<double> OptionReader::get_number_list(const std::string& key,
                                                  const std::vector<double>& fallback,
                                                  const std::string& doc) {
  const std::string allowed = "one or more comma-separated numbers";
  const std::string* text = find(key, "numbers", list_text(fallback), allowed, doc);
  if (!text) return fallback;
  std::vector<double> values;
  if (!parse_list(*text, values)) fail(key, *text, allowed);
  return values;
}

std::string OptionReader::get_string(const std::string& key, const std::string& fallback,
                                     const std::string& doc) {
  const std::string* text = find(key, "text", fallback, "any text", doc);
  return text ? *text : fallback;
}

void OptionReader::finish() const {
  for (const auto& [key, value] : options_)
    if (!known_.contains(key))
      throw FieldError(key, known_.empty()
                                ? fmt::format("{}: unknown option '{}'; {} takes no options",
                                              owner_, key, owner_)
                                : fmt::format("{}: unknown option '{}'; known options: {}", owner_,
                                              key, fmt::join(known_, ", ")));
}

}  // namespace gammarl
