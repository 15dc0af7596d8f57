#include "mpctune/core/error.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace mpctune {

Error::Error(ErrorKind kind, std::string field, std::string value, std::string expected)
    : kind_(kind), field_(std::move(field)), value_(std::move(value)), expected_(std::move(expected)) {
  compose();
}

Error Error::about(ErrorKind kind, std::string field, std::string message) {
  Error e;
  e.kind_ = kind;
  e.field_ = std::move(field);
  e.message_ = std::move(message);
  e.compose();
  return e;
}

Error Error::at(std::string file, int line) const {
  Error e = *this;
  e.file_ = std::move(file);
  e.line_ = line;
  e.compose();
  return e;
}

Error Error::renamed(std::string field) const {
  Error e = *this;
  e.field_ = std::move(field);
  e.compose();
  return e;
}

void Error::compose() {
  text_.clear();
  if (!file_.empty()) text_ = file_ + (line_ > 0 ? ":" + std::to_string(line_) : std::string()) + ": ";
  if (!field_.empty()) text_ += field_ + ": ";
  text_ += message_.empty() ? "got " + value_ + "; expected " + expected_ : message_;
}

void throw_invalid(const std::string& field, const std::string& value, const std::string& expected) {
  throw Error(ErrorKind::kInvalidInput, field, value, expected);
}

void throw_infeasible(const std::string& field, const std::string& message) {
  throw Error::about(ErrorKind::kInfeasible, field, message);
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
