#include "mpctune/core/shift.hpp"

#include <cmath>

#include "mpctune/core/error.hpp"

namespace mpctune {
namespace {

void require_positive(double value, const char* field, const char* unit) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw_invalid(field, format_number(value), std::string("a finite value > 0") + unit);
  }
}

}  // namespace

void validate(const GearShift& shift) {
  require_positive(shift.motor_speed_rpm, "shift.motor_speed_rpm", " [rpm]");
  require_positive(shift.from_ratio, "shift.from_ratio", "");
  require_positive(shift.to_ratio, "shift.to_ratio", "");
}

double target_speed_rpm(const GearShift& shift) {
  validate(shift);
  return shift.motor_speed_rpm * shift.to_ratio / shift.from_ratio;
}

double step_rpm(const GearShift& shift) { return target_speed_rpm(shift) - shift.motor_speed_rpm; }

}  // namespace mpctune
