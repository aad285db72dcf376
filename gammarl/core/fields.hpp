#pragma once
// A config struct's fields declared once: each struct has one visit_fields() that names every
// field, its section, its doc and what it allows (Allowed). The TOML reader and writer
// (train/run_config), --print-config, the validators (FieldChecker, below) and the Python
// module all walk that one list, so a field added there is read, written, documented,
// checked and reachable from Python without another edit. Checks between fields (ppo's
// minibatches within its rollout, adaptive's gamma_lo below gamma_hi) stay in each struct's
// validate().
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gammarl {

// What a field allows, in words ("a positive integer") and as a check of numbers, or as a
// list of words for strings. Empty: any value of the field's type.
struct Allowed {
  std::string text;
  std::function<bool(double)> number;
  std::vector<std::string> choices;
};
Allowed positive_integer();                        // >= 1
Allowed at_least(double lo, std::string text);     // >= lo
Allowed above(double lo, std::string text);        // > lo
Allowed in_range(double lo, double hi, bool hi_closed, std::string text);  // lo <= x < hi (or <=)
Allowed open_closed(double lo, double hi, std::string text);               // lo < x <= hi
Allowed a_discount();                              // [0, 1)
Allowed one_of(std::vector<std::string> choices);  // "one of a, b or c"

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void section(const std::string& name, const std::string& doc) = 0;
  virtual void field(const std::string& key, int64_t& value, const std::string& doc,
                     const Allowed& allowed = {}) = 0;
  virtual void field(const std::string& key, uint64_t& value, const std::string& doc,
                     const Allowed& allowed = {}) = 0;
  virtual void field(const std::string& key, double& value, const std::string& doc,
                     const Allowed& allowed = {}) = 0;
  virtual void field(const std::string& key, bool& value, const std::string& doc,
                     const Allowed& allowed = {}) = 0;
  virtual void field(const std::string& key, std::string& value, const std::string& doc,
                     const Allowed& allowed = {}) = 0;
  virtual void field(const std::string& key, std::vector<int64_t>& value, const std::string& doc,
                     const Allowed& allowed = {}) = 0;
};

// Checks every visited value against what its field allows: the first that fails is a
// FieldError naming "section.key": "ppo.num_envs = 0 is invalid: expected a positive integer".
// For lists the check applies to every element.
class FieldChecker final : public FieldVisitor {
 public:
  void section(const std::string& name, const std::string&) override { section_ = name; }
  void field(const std::string& key, int64_t& value, const std::string&, const Allowed& a) override;
  void field(const std::string& key, uint64_t& value, const std::string&, const Allowed& a) override;
  void field(const std::string& key, double& value, const std::string&, const Allowed& a) override;
  void field(const std::string&, bool&, const std::string&, const Allowed&) override {}
  void field(const std::string& key, std::string& value, const std::string&,
             const Allowed& a) override;
  void field(const std::string& key, std::vector<int64_t>& value, const std::string&,
             const Allowed& a) override;

 private:
  void number(const std::string& key, double value, const std::string& shown, const Allowed& a);
  std::string section_;
};

// Checks every field `visit` (a struct's visit_fields) declares; the struct is copied because
// visitors take its fields by reference.
template <typename Config>
void check_fields(const Config& config, void (*visit)(Config&, FieldVisitor&)) {
  Config copy = config;
  FieldChecker check;
  visit(copy, check);
}

// The names a visit_fields() declares, in order (for "known fields" in error messages).
class FieldNames final : public FieldVisitor {
 public:
  void section(const std::string&, const std::string&) override {}
  void field(const std::string& k, int64_t&, const std::string&, const Allowed&) override { add(k); }
  void field(const std::string& k, uint64_t&, const std::string&, const Allowed&) override { add(k); }
  void field(const std::string& k, double&, const std::string&, const Allowed&) override { add(k); }
  void field(const std::string& k, bool&, const std::string&, const Allowed&) override { add(k); }
  void field(const std::string& k, std::string&, const std::string&, const Allowed&) override {
    add(k);
  }
  void field(const std::string& k, std::vector<int64_t>&, const std::string&,
             const Allowed&) override {
    add(k);
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  void add(const std::string& key) { names_.push_back(key); }
  std::vector<std::string> names_;
};

}  // namespace gammarl
