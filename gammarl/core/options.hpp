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

// One option as an OptionReader read it: what `gammarl envs NAME` lists. Recorded by the
// same get_* calls that check the values, so the list cannot drift from what is accepted.
struct OptionInfo {
  std::string key, type, default_value, allowed, doc;
};

// While one of these lives, every OptionReader of this thread records the options it reads
// (each key once, in the order read). Make an environment with no options inside its scope
// to learn all the options it takes.
class OptionRecorder {
 public:
  OptionRecorder();
  ~OptionRecorder();
  OptionRecorder(const OptionRecorder&) = delete;
  OptionRecorder& operator=(const OptionRecorder&) = delete;
  const std::vector<OptionInfo>& options() const { return options_; }

 private:
  friend class OptionReader;
  std::vector<OptionInfo> options_;
  OptionRecorder* previous_;
};

class OptionReader {
 public:
  OptionReader(const Options& options, std::string owner)
      : options_(options), owner_(std::move(owner)) {}

  // doc: one line for `gammarl envs NAME`.
  int64_t get_int(const std::string& key, int64_t fallback, int64_t min, int64_t max,
                  const std::string& doc = "");
  double get_double(const std::string& key, double fallback, double min, double max,
                    const std::string& doc = "");
  bool get_bool(const std::string& key, bool fallback, const std::string& doc = "");
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& choices, const std::string& doc = "");
  // A comma-separated list of exactly fallback.size() numbers, e.g. "0,1,3,5,8".
  std::vector<double> get_doubles(const std::string& key, const std::vector<double>& fallback,
                                  const std::string& doc = "");
  // A comma-separated list of one or more numbers.
  std::vector<double> get_number_list(const std::string& key, const std::vector<double>& fallback,
                                      const std::string& doc = "");
  std::string get_string(const std::string& key, const std::string& fallback,
                         const std::string& doc = "");

  // Throws UsageError if an option was given that no get_* asked for.
  void finish() const;

 private:
  // Marks the key as known and records it (see OptionRecorder); the given value, if any.
  const std::string* find(const std::string& key, const char* type, const std::string& fallback,
                          const std::string& allowed, const std::string& doc);
  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& allowed) const;

  const Options& options_;
  std::string owner_;
  std::set<std::string> known_;
};

}  // namespace gammarl
