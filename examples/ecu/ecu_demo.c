/* The 1->3 upshift on a shaft model (J w' = T - b w), with the reference runtime and the gains
 * of the generated header, as an ECU task would call it every 10 ms (with ECU_CALIBRATION, read
 * from the header's calibration struct). Prints the speed after
 * 1 s and exits 0 when it is within the 50 rpm synchronization window. */
#include <math.h>
#include <stdio.h>

#include "hdct_sync_gains.h"
#include "mpctune_runtime.h"

int main(void) {
#ifdef ECU_CALIBRATION
  /* header.storage: calibration: the values as they stand in calibration memory now */
  mpctune_params params;
  mpctune_load(&params, &HDCT_SYNC_CALIBRATION);
#else
  /* a motor of -60 to 60 N m whose torque changes by at most 6000 N m/s */
  static const mpctune_params params = HDCT_SYNC_PARAMS(-60.0f, 60.0f, 6000.0f);
#endif
  const double J = 0.0192, b = 0.0011, rpm = 3.14159265358979323846 / 30.0;
  const float target = (float)(3058.0 * 10.318 / 27.806 * rpm);
  double speed = 3058.0 * rpm;
  mpctune_state state;
  float x[1];
  int k, j;
  x[0] = (float)speed;
  mpctune_start(&params, &state, x, 0.0f);
  for (k = 0; k < 100; ++k) {
    double torque;
    x[0] = (float)speed;
    torque = (double)mpctune_step(&params, &state, target, x, x[0]);
    for (j = 0; j < 100; ++j) speed += HDCT_SYNC_SAMPLE_TIME_S / 100.0 * (torque - b * speed) / J;
  }
  printf("speed after 1 s: %.1f rpm (target %.1f rpm)\n", speed / rpm, (double)target / rpm);
  return fabs(speed - (double)target) / rpm < 50.0 ? 0 : 1;
}
