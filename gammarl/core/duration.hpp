#pragma once
// Durations for progress lines: "4m05s", "1h07m"; "?" when unknown or absurd.
#include <fmt/format.h>

#include <cstdint>
#include <string>

namespace gammarl {

inline std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "?";
  const auto s = static_cast<int64_t>(seconds);
  return s >= 3600 ? fmt::format("{}h{:02}m", s / 3600, s / 60 % 60)
                   : fmt::format("{}m{:02}s", s / 60, s % 60);
}

}  // namespace gammarl
