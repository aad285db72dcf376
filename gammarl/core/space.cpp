#include "gammarl/core/space.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gammarl {

Space Space::discrete(int64_t n) {
  if (n <= 0) throw std::invalid_argument(fmt::format("Discrete space needs n > 0, got {}", n));
  Space space;
  space.kind_ = Kind::discrete;
  space.n_ = n;
  return space;
}

Space Space::box(std::vector<int64_t> shape, float low, float high) {
  int64_t size = 1;
  for (int64_t dim : shape) size *= dim;
  return box(std::move(shape),
             std::vector<float>(static_cast<size_t>(std::max<int64_t>(size, 0)), low),
             std::vector<float>(static_cast<size_t>(std::max<int64_t>(size, 0)), high));
}

Space Space::box(std::vector<int64_t> shape, std::vector<float> low, std::vector<float> high) {
  int64_t size = 1;
  for (int64_t dim : shape) {
    if (dim <= 0)
      throw std::invalid_argument(fmt::format("Box shape {} has a non-positive dimension", shape));
    size *= dim;
  }
  if (static_cast<int64_t>(low.size()) != size || static_cast<int64_t>(high.size()) != size)
    throw std::invalid_argument(
        fmt::format("Box of shape {} needs {} bounds, got {} low and {} high", shape, size,
                    low.size(), high.size()));
  for (int64_t i = 0; i < size; ++i)
    if (!(low[i] <= high[i]))
      throw std::invalid_argument(
          fmt::format("Box bound {}: low {} > high {}", i, low[i], high[i]));
  Space space;
  space.kind_ = Kind::box;
  space.shape_ = std::move(shape);
  space.size_ = size;
  space.low_ = std::move(low);
  space.high_ = std::move(high);
  return space;
}

bool Space::contains(int64_t index) const {
  return kind_ == Kind::discrete && index >= 0 && index < n_;
}

bool Space::contains(std::span<const float> value) const {
  if (kind_ != Kind::box || static_cast<int64_t>(value.size()) != size_) return false;
  for (int64_t i = 0; i < size_; ++i)
    if (std::isnan(value[i]) || value[i] < low_[i] || value[i] > high_[i]) return false;
  return true;
}

std::string Space::to_string() const {
  if (kind_ == Kind::discrete) return fmt::format("Discrete({})", n_);
  const bool uniform_low =
      std::all_of(low_.begin(), low_.end(), [&](float v) { return v == low_[0]; });
  const bool uniform_high =
      std::all_of(high_.begin(), high_.end(), [&](float v) { return v == high_[0]; });
  if (uniform_low && uniform_high) return fmt::format("Box({}, {}, {})", shape_, low_[0], high_[0]);
  return fmt::format("Box({}, low={}, high={})", shape_, low_, high_);
}

}  // namespace gammarl
