// The gear shift the speed controller serves: motor speed before the shift and the target
// speed of the oncoming gear, omega_T = omega_v i_new = omega_0 i_new / i_old (eq. 3).
#pragma once

namespace mpctune {

struct GearShift {
  double motor_speed_rpm = 0.0;  ///< omega_0 at the shift point [rpm], > 0
  double from_ratio = 0.0;       ///< ratio of the released gear (motor to wheel), > 0
  double to_ratio = 0.0;         ///< ratio of the gear to engage, > 0
};

/// Throws Error(kInvalidInput) naming shift.* for non-finite or non-positive values.
void validate(const GearShift& shift);

/// omega_T = motor_speed_rpm * to_ratio / from_ratio [rpm].
double target_speed_rpm(const GearShift& shift);

/// omega_T - omega_0 [rpm]: negative for an upshift.
double step_rpm(const GearShift& shift);

}  // namespace mpctune
