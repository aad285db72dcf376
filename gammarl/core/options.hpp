#pragma once
// Per-environment options: text key/value pairs (from `--set key=value` or a config file),
// read with type and range checks. Every error names the owner, the key, the bad value and
// what is allowed; unknown keys are reported with the list of known ones.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace gammarl {

using Options = std::map<std::string, std::string>;

// Parses "key=value" into `options`; throws UsageError naming `text` if there is no '='.
void parse_option(const std::string& text, Options& options);

class OptionReader {
 public:
  OptionReader(const Options& options, std::string owner)
      : options_(options), owner_(std::move(owner)) {}

  int64_t get_int(const std::string& key, int64_t fallback, int64_t min, int64_t max);
  double get_double(const std::string& key, double fallback, double min, double max);
  bool get_bool(const std::string& key, bool fallback);
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& choices);
  // A comma-separated list of exactly fallback.size() numbers, e.g. "0,1,3,5,8".
  std::vector<double> get_doubles(const std::string& key, const std::vector<double>& fallback);
  // A comma-separated list of one or more numbers.
  std::vector<double> get_number_list(const std::string& key, const std::vector<double>& fallback);
  std::string get_string(const std::string& key, const std::string& fallback);

  // Throws UsageError if an option was given that no get_* asked for.
  void finish() const;

 private:
  const std::string* find(const std::string& key);
  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& allowed) const;

  const Options& options_;
  std::string owner_;
  std::set<std::string> known_;
};

}  // namespace gammarl
