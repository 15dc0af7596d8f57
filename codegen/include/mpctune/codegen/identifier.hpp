// The rule for the names that become C symbols in what mpctune emits.
#pragma once

#include <cstddef>
#include <string>

namespace mpctune {

/// Significant characters of an identifier that C89 and MISRA C guarantee (external names
/// aside): every emitted symbol stays within this.
inline constexpr std::size_t kMaxIdentifierLength = 31;

/// A C identifier that is safe in C and C++: letters, digits and _, starting with a letter (a
/// leading _ is reserved in C), no __ anywhere (reserved in C++), and no C or C++ keyword.
bool is_c_identifier(const std::string& s);

/// Longest prefix of the emitted symbols (header.prefix, by default the config's name in upper
/// case): the longest symbol, PREFIX_OBSERVER_GAIN (and PREFIX_SAMPLE_TIME_S), then stays within
/// the kMaxIdentifierLength significant characters of C89 and MISRA C.
inline constexpr std::size_t kMaxPrefixLength = kMaxIdentifierLength - sizeof("_OBSERVER_GAIN") + 1;

/// What a symbol prefix must be, in messages, with `prefix` as the example: "a C identifier of
/// at most 17 characters, so that PREFIX_OBSERVER_GAIN ... stay within 31".
std::string prefix_expected(const std::string& prefix);

/// True when `prefix` is a C identifier of at most kMaxPrefixLength characters that does not end
/// with _ (PREFIX_KY would hold __) and is not in the runtime's names: MPCTUNE, or MPCTUNE_ then
/// more, in any case (the runtime's MPCTUNE_RT_ macros and mpctune_ functions and types).
bool is_symbol_prefix(const std::string& prefix);

/// The linker section of the calibration struct (header.section) when none is given.
inline constexpr const char* kDefaultCalibrationSection = ".mpctune_calibration";

/// A section the tool chain gives a meaning (.init_array, .bss, .tdata, .text, .debug and their
/// kin, also with a suffix such as .bss.x): never a home for the calibration struct. .data and
/// .rodata are not special.
bool is_special_section(const std::string& s);

/// A name that gcc, clang and GNU ld take as a section in __attribute__((section)) and in a
/// linker script: letters, digits, _ and ., not starting with a digit, with at least one letter;
/// and not a special section (a user's own section, such as .calib_ram, is one).
bool is_linker_section(const std::string& s);

/// What a section name must be, in messages.
inline constexpr const char* kLinkerSectionExpected =
    "a linker section name of your own: letters, digits, _ and ., not starting with a digit, with a letter "
    "(such as .mpctune_calibration), and not one the tool chain gives a meaning (.init_array, .bss, .tdata, "
    ".text and their kin; .data and .rodata are allowed)";

/// `s` with a to z in upper case (the default symbol prefix: the config's name upper-cased).
std::string upper_case(const std::string& s);

}  // namespace mpctune
