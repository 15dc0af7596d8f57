// The one error type of mpctune. Every layer throws it for invalid input and for designs that
// cannot exist; solver outcomes are results, never errors. An error is data: its kind, the
// field it is about, the value it got and what was expected, and, once the config layer has
// placed it, the file and line. Nothing reads a message back to find these.
#pragma once

#include <exception>
#include <string>

namespace mpctune {

/// Why a computation was refused. The CLI maps each kind to an exit code (docs/design.md §3, §4).
enum class ErrorKind {
  kInvalidInput,  ///< a value out of its range or of the wrong size (exit 2)
  kInfeasible,    ///< a well-formed request no controller can meet, e.g. uncontrollable (exit 3)
};

class Error : public std::exception {
 public:
  /// A value refused: reads "field: got value; expected expected".
  Error(ErrorKind kind, std::string field, std::string value, std::string expected);
  /// A refusal that is not one value against its range (a syntax error, an infeasible design):
  /// reads "field: message", or "message" without a field.
  static Error about(ErrorKind kind, std::string field, std::string message);
  Error(ErrorKind kind, std::string message) : Error(about(kind, "", std::move(message))) {}

  ErrorKind kind() const noexcept { return kind_; }
  /// The config key path ("plant.inertia", "simulation.scenarios.nominal.noise_std"), or the
  /// command-line option, the error is about; "" when it concerns no single field.
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }        ///< "" for about()
  const std::string& expected() const noexcept { return expected_; }  ///< "" for about()
  const std::string& message() const noexcept { return message_; }    ///< about()'s message
  const std::string& file() const noexcept { return file_; }          ///< "" until placed
  int line() const noexcept { return line_; }  ///< 1-based; 0 when unplaced or for the whole file

  /// The same error placed in `file` at `line` (0: the file as a whole).
  Error at(std::string file, int line) const;
  /// The same error about another name for its field (a command-line option, say).
  Error renamed(std::string field) const;

  /// "[file:line: ]" then the text above.
  const char* what() const noexcept override { return text_.c_str(); }

 private:
  Error() = default;
  void compose();

  ErrorKind kind_ = ErrorKind::kInvalidInput;
  std::string field_, value_, expected_, message_;
  std::string file_;
  int line_ = 0;
  std::string text_;
};

/// Throws Error(kInvalidInput, field, value, expected).
[[noreturn]] void throw_invalid(const std::string& field, const std::string& value, const std::string& expected);

/// Throws Error::about(kInfeasible, field, message).
[[noreturn]] void throw_infeasible(const std::string& field, const std::string& message);

/// Shortest decimal text that reads back to the same double, or with digits > 0 that many
/// significant digits (std::to_chars; locale-free; no "-0").
std::string format_number(double value, int digits = 0);

/// Messages give a value the user wrote as format_number gives it (the shortest text, so it
/// reads as written) and every number mpctune computed with this many significant digits.
constexpr int kMessageDigits = 6;

}  // namespace mpctune
