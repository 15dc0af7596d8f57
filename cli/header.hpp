// The C gain header of docs/design.md §6 (docs/header.md): rendered from a template that
// reads like its output, with literals that read back exactly and no timestamp or absolute
// path.
#pragma once

#include <string>

#include "closed_loop.hpp"
#include "config.hpp"
#include "mpctune/core/design.hpp"

namespace mpctune::cli {

struct HeaderInputs {
  const Config& config;
  std::string config_name;  ///< the config file's base name
  std::string config_text;  ///< its bytes, for the fingerprint
  const Design& design;
  const MpcCheck& mpc;
  const ClosedLoopReport& closed_loop;
};

/// Longest config name a header can carry: its longest symbol, NAME_OBSERVER_GAIN (and
/// NAME_SAMPLE_TIME_S), then stays within the 31 significant characters C89 and MISRA C allow.
inline constexpr std::size_t kMaxHeaderNameLength = 31 - sizeof("_OBSERVER_GAIN") + 1;

/// Throws Error(kInvalidInput) naming `name` when it is longer than kMaxHeaderNameLength.
void check_header_name(const std::string& name);

/// FNV-1a 64 of `text` as 16 lower-case hex digits.
std::string fingerprint(const std::string& text);

/// A C literal of `value`: 9 significant digits and an f suffix for float, 17 digits for
/// double, always with a decimal point or an exponent. Throws Error(kInvalidInput) naming
/// header.scalar for NaN, Inf, or a value a float cannot hold.
std::string c_literal(double value, bool float_scalar);

/// The whole header text.
std::string render_header(const HeaderInputs& in);

}  // namespace mpctune::cli
