#!/usr/bin/env bash
# The reference runtime compiles without fused multiply-add where a compiler would contract:
# gcc with its default dialect (gnu11) for an x86 with FMA, and clang, whose default contracts
# too. Its pragmas (runtime/mpctune_runtime.c) must leave no FMA instruction in the object, as
# C and as C++, in float and in double; and the same source without them must have some, so
# that the check can fail. Usage: no_fma.sh SOURCE_DIR
set -euo pipefail
source=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fused() { objdump -d "$1" | grep -c -E 'vf(n)?m(add|sub)' || true; }
status=0
sed '/^#if defined(__clang__)$/,/^#endif$/d' "$source/runtime/mpctune_runtime.c" > "$dir/contracting.c"
grep -q 'FP_CONTRACT' "$dir/contracting.c" && { echo "FAIL the pragmas were not removed"; exit 1; }
for compiler in "gcc -std=gnu11" "clang -std=gnu11" "g++ -x c++ -std=gnu++17" "clang++ -x c++ -std=gnu++17"; do
  command -v "${compiler%% *}" > /dev/null || { echo "skip $compiler: not installed"; continue; }
  for scalar in float double; do
    define=$([ $scalar = double ] && echo -DMPCTUNE_RT_DOUBLE || true)
    flags="-O2 -march=haswell -Wall -Wextra -Werror -I$source/runtime $define"
    $compiler $flags -c "$source/runtime/mpctune_runtime.c" -o "$dir/runtime.o"
    $compiler $flags -Wno-unknown-pragmas -c "$dir/contracting.c" -o "$dir/contracting.o"
    own=$(fused "$dir/runtime.o") without=$(fused "$dir/contracting.o")
    if [ "$own" -eq 0 ] && [ "$without" -gt 0 ]; then
      echo "ok   $compiler $scalar: no FMA (without the pragmas: $without)"
    else
      echo "FAIL $compiler $scalar: $own FMA instructions (without the pragmas: $without)"
      status=1
    fi
  done
done
# On a host with FMA, the runtime built for it (-march=native) computes the torques of the
# baseline build, which has no FMA instructions to use, bit for bit: the closed loop of the
# golden float header on its shaft, 300 steps, each torque printed exactly. (Only the runtime is
# built without -ffp-contract=off: its pragmas are what is tested.)
if grep -q -w fma /proc/cpuinfo; then
  cat > "$dir/loop.c" <<'C'
#include <stdio.h>
#include "hdct_1to3_upshift.h"
#include "mpctune_runtime.h"
int main(void) {
  static const mpctune_params p = HDCT_SYNC_PARAMS(HDCT_SYNC_TORQUE_MIN, HDCT_SYNC_TORQUE_MAX, HDCT_SYNC_TORQUE_RATE);
  mpctune_state s;
  float x[1] = {320.0f};
  int k;
  mpctune_start(&p, &s, x, 0.0f);
  for (k = 0; k < 300; ++k) {
    const float u = mpctune_step(&p, &s, 118.8f, x, x[0]);
    printf("%a\n", (double)u);
    x[0] = 0.999427259f * x[0] + 0.519e-2f * u + 0.01f;
  }
  return 0;
}
C
  for cc in gcc clang; do
    command -v $cc > /dev/null || continue
    # The loop's own plant line is the test's, not the runtime's: it is kept from contracting.
    for build in base native; do
      march=$([ $build = native ] && echo -march=native || true)
      $cc -O2 -std=gnu11 $march -I"$source/runtime" -c "$source/runtime/mpctune_runtime.c" -o "$dir/rt_$build.o"
      $cc -O2 -std=gnu11 $march -ffp-contract=off -I"$source/runtime" -I"$source/tests/golden" "$dir/loop.c" \
        "$dir/rt_$build.o" -o "$dir/$build"
    done
    if cmp -s <("$dir/base") <("$dir/native"); then
      echo "ok   $cc -march=native: the same 300 torques, bit for bit, as the baseline build"
    else
      echo "FAIL $cc -march=native: other torques than the baseline build"
      status=1
    fi
  done
else
  echo "skip the bit comparison: this host has no FMA"
fi
exit $status
