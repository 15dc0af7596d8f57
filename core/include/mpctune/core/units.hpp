// The constants of units, defined once: pi, and the factor between rpm and rad/s.
#pragma once

namespace mpctune {

inline constexpr double kPi = 3.14159265358979323846;
/// 1 rpm in rad/s (2 pi / 60): speed [rad/s] = speed [rpm] * kRadPerSecPerRpm.
inline constexpr double kRadPerSecPerRpm = 2.0 * kPi / 60.0;

}  // namespace mpctune
