// The one error type of mpctune. core and tuner throw it for invalid input and for designs
// that cannot exist; solver outcomes are results, never errors.
#pragma once

#include <stdexcept>
#include <string>

namespace mpctune {

/// Why a computation was refused. The CLI maps each kind to an exit code (docs/design.md §3, §4).
enum class ErrorKind {
  kInvalidInput,  ///< a value out of its range or of the wrong size (exit 2)
  kInfeasible,    ///< a well-formed request no controller can meet, e.g. uncontrollable (exit 3)
};

/// The project error. Its message names the field, the value and what was expected.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// Throws Error(kInvalidInput, "<field>: got <value>; expected <expected>").
[[noreturn]] void throw_invalid(const std::string& field, const std::string& value,
                                const std::string& expected);

/// Throws Error(kInfeasible, message).
[[noreturn]] void throw_infeasible(const std::string& message);

/// Shortest decimal text that reads back to the same double, or with digits > 0 that many
/// significant digits (std::to_chars; locale-free; no "-0").
std::string format_number(double value, int digits = 0);

}  // namespace mpctune
