#include "gammarl/core/fields.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "gammarl/core/error.hpp"

namespace gammarl {

Allowed positive_integer() {
  return {"a positive integer", [](double x) { return x >= 1; }, {}};
}
Allowed at_least(double lo, std::string text) {
  return {std::move(text), [lo](double x) { return x >= lo; }, {}};
}
Allowed above(double lo, std::string text) {
  return {std::move(text), [lo](double x) { return x > lo; }, {}};
}
Allowed in_range(double lo, double hi, bool hi_closed, std::string text) {
  return {std::move(text), [=](double x) { return x >= lo && (hi_closed ? x <= hi : x < hi); }, {}};
}
Allowed open_closed(double lo, double hi, std::string text) {
  return {std::move(text), [=](double x) { return x > lo && x <= hi; }, {}};
}
Allowed a_discount() { return in_range(0.0, 1.0, false, "a discount in [0, 1)"); }
Allowed one_of(std::vector<std::string> choices) {
  std::string text;
  if (choices.size() == 2) {
    text = fmt::format("{} or {}", choices[0], choices[1]);
  } else {
    text = fmt::format("one of {}", fmt::join(choices, ", "));
  }
  return {std::move(text), {}, std::move(choices)};
}

void FieldChecker::number(const std::string& key, double value, const std::string& shown,
                          const Allowed& a) {
  if (!a.number || a.number(value)) return;
  const std::string field = section_ + "." + key;
  throw FieldError(field, fmt::format("{} = {} is invalid: expected {}", field, shown, a.text));
}

void FieldChecker::field(const std::string& key, int64_t& value, const std::string&,
                         const Allowed& a) {
  number(key, static_cast<double>(value), fmt::format("{}", value), a);
}
void FieldChecker::field(const std::string& key, uint64_t& value, const std::string&,
                         const Allowed& a) {
  number(key, static_cast<double>(value), fmt::format("{}", value), a);
}
void FieldChecker::field(const std::string& key, double& value, const std::string&,
                         const Allowed& a) {
  number(key, value, fmt::format("{}", value), a);
}
void FieldChecker::field(const std::string& key, std::string& value, const std::string&,
                         const Allowed& a) {
  if (a.choices.empty() ||
      std::find(a.choices.begin(), a.choices.end(), value) != a.choices.end())
    return;
  const std::string field = section_ + "." + key;
  throw FieldError(field, fmt::format("{} = '{}' is invalid: expected {}", field, value, a.text));
}
void FieldChecker::field(const std::string& key, std::vector<int64_t>& value, const std::string&,
                         const Allowed& a) {
  for (int64_t v : value)
    if (a.number && !a.number(static_cast<double>(v))) {
      const std::string field = section_ + "." + key;
      throw FieldError(field, fmt::format("{} has {}: expected {}", field, v, a.text));
    }
}

}  // namespace gammarl
