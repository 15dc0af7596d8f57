// Human-readable numbers for reports and messages: `digits` significant digits, locale-free.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <string>

namespace mpctune::cli {

inline std::string fmt(double value, int digits = 6) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) value = 0.0;  // no "-0"
  std::array<char, 64> buffer{};
  const auto r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                               std::chars_format::general, digits);
  return std::string(buffer.data(), r.ptr);
}

}  // namespace mpctune::cli
