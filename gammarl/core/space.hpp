#pragma once
// Observation and action spaces: Discrete(n) = {0, ..., n-1}, or a Box of float32 values
// with a shape and per-element bounds (row-major, like Gymnasium's Box).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gammarl {

class Space {
 public:
  enum class Kind { discrete, box };

  static Space discrete(int64_t n);
  // A box with the same bounds for every element (use +-infinity for unbounded).
  static Space box(std::vector<int64_t> shape, float low, float high);
  static Space box(std::vector<int64_t> shape, std::vector<float> low, std::vector<float> high);

  Kind kind() const { return kind_; }
  bool is_discrete() const { return kind_ == Kind::discrete; }
  int64_t n() const { return n_; }  // number of actions (discrete only)
  const std::vector<int64_t>& shape() const { return shape_; }
  int64_t size() const { return size_; }                 // elements of one value: 1 for discrete
  std::span<const float> low() const { return low_; }    // (size) box only
  std::span<const float> high() const { return high_; }  // (size) box only

  bool contains(int64_t index) const;                 // discrete
  bool contains(std::span<const float> value) const;  // box: right size, finite-or-bound, in bounds

  std::string to_string() const;  // "Discrete(36)", "Box([2, 20, 10], 0, 1)"

 private:
  Kind kind_ = Kind::discrete;
  int64_t n_ = 0;
  std::vector<int64_t> shape_;
  int64_t size_ = 1;
  std::vector<float> low_, high_;
};

}  // namespace gammarl
