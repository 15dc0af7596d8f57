// The rule for the names that become C symbols in what mpctune emits.
#pragma once

#include <cstddef>
#include <string>

namespace mpctune {

/// Significant characters of an identifier that C89 and MISRA C guarantee (external names
/// aside): every emitted symbol stays within this.
inline constexpr std::size_t kMaxIdentifierLength = 31;

/// A C identifier that is safe as a prefix: letters, digits and _, starting with a letter
/// (a leading _ is reserved in C), and no C or C++ keyword.
bool is_c_identifier(const std::string& s);

}  // namespace mpctune
