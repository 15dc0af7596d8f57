#include "mpctune/core/error.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace mpctune {

void throw_invalid(const std::string& field, const std::string& value,
                   const std::string& expected) {
  throw Error(ErrorKind::kInvalidInput, field + ": got " + value + "; expected " + expected);
}

void throw_infeasible(const std::string& message) {
  throw Error(ErrorKind::kInfeasible, message);
}

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) value = 0.0;  // no "-0"
  std::array<char, 64> buffer{};
  const auto result = digits > 0 ? std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                                 std::chars_format::general, digits)
                                 : std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace mpctune
