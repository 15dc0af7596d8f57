/* Instruction count of one control step of the reference runtime (MPC + observer, float):
 * run N steps; `bench/runtime_callgrind.sh` counts with callgrind for two N and divides the
 * difference. Build: cc -O2 -std=c99 -Iruntime -Itests/golden bench/runtime_steps.c
 * runtime/mpctune_runtime.c */
#include <stdlib.h>

#include "hdct_1to3_upshift.h"
#include "mpctune_runtime.h"

int main(int argc, char** argv) {
  static const mpctune_params params = HDCT_SYNC_PARAMS(-60.0f, 60.0f, 6000.0f);
  const long steps = argc > 1 ? atol(argv[1]) : 1000;
  volatile float sink = 0.0f;
  float x[1] = {320.0f};
  mpctune_state state;
  long k;
  mpctune_start(&params, &state, x, 0.0f);
  for (k = 0; k < steps; ++k) {
    x[0] = 320.0f - (float)(k & 255) * 0.5f; /* a speed that moves */
    sink = mpctune_step(&params, &state, 118.8f, x, x[0]);
  }
  return (int)sink & 0;
}
