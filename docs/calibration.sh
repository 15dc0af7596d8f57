#!/usr/bin/env bash
# Writes docs/calibration.md from real runs: bash docs/calibration.sh build/ci/cli/mpctune
# With a file as second argument it writes that file instead; the test docs.calibration_page
# does that and compares it with docs/calibration.md. Needs cc (gcc) and python3.
set -euo pipefail
cd "$(dirname "$0")/.."
D=$(realpath "${1:-build/ci/cli/mpctune}")
OUT=$(realpath -m "${2:-docs/calibration.md}")
root=$PWD
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp examples/hdct_1to3_upshift.yaml "$tmp/"
cd "$tmp"
# The stand-in ECU: it copies the calibration struct as a controller does at the start of a
# shift, and prints what it will run with.
cat > ecu.c <<'C'
#include <stdio.h>
#include "hdct_sync_gains.h"
int main(void) {
  mpctune_params p;
  mpctune_load(&p, &HDCT_SYNC_CALIBRATION);
  printf("Kx = [%.9g, %.9g], Ky = %.9g, L = %.9g\n", (double)p.kx[0], (double)p.kx[1], (double)p.ky,
         (double)p.observer_gain[0]);
  return 0;
}
C
{
cat <<'EOF'
# From a config to an adjusted parameter

A walk through what a calibration engineer gets from mpctune and how a value changes on the
bench, on the paper's 1→3 upshift. Every block is real output of the commands shown
(regenerate: `bash docs/calibration.sh`).

## 1. Gains in calibration memory

By default the gain header holds `#define`s, fixed at build time. With
`header: {storage: calibration}` (here given with `--set`) the same values go into one
`const volatile` struct in a linker section of its own (`header.section`, default
`.mpctune_calibration`), where a calibration tool can change them while the ECU runs. The
header declares the struct; `--header FILE.h` also writes `FILE.c`, which defines it. `--dcm`
and `--a2l` write the values and their description for the calibration tool:

```
$ mpctune tune hdct_1to3_upshift.yaml --set header.storage=calibration --header hdct_sync_gains.h --dcm hdct_sync.dcm --a2l hdct_sync.a2l --quiet; echo $?
EOF
"$D" tune hdct_1to3_upshift.yaml --set header.storage=calibration --header hdct_sync_gains.h --dcm hdct_sync.dcm \
  --a2l hdct_sync.a2l --quiet; echo $?
echo '$ grep -B2 -A1 "^extern" hdct_sync_gains.h'
grep -B2 -A1 "^extern" hdct_sync_gains.h
echo '$ sed -n "/^const volatile/,/^};/p" hdct_sync_gains.c'
sed -n "/^const volatile/,/^};/p" hdct_sync_gains.c
cat <<'EOF'
```

The struct is the runtime's `mpctune_params` (runtime/mpctune_runtime.h); every array is filled
to `MPCTUNE_RT_MAX_N`, so that its layout does not depend on the plant. The ECU copies it with
`mpctune_load` at the start of a shift and runs `mpctune_start` and `mpctune_step` on the copy,
so that a value the tool writes takes effect at the next shift, never in the middle of one.

## 2. The values, for the calibration tool

The DCM file (DAMOS, `KONSERVIERUNG_FORMAT 2.0`) is what calibration tools import to set
parameters. Its names are the C symbols (the struct and its field), each value with its unit,
and each reads back to the header's literal exactly in the header's scalar type (float here):

```
$ cat hdct_sync.dcm
EOF
cat hdct_sync.dcm
cat <<'EOF'
```

## 3. The description, with addresses from the ECU image

The A2L file (ASAP2 1.71) tells the calibration tool where each parameter is, its type (a
`RECORD_LAYOUT` for the float), its unit (a `COMPU_METHOD`) and its limits: the observer gain
may go from just above 0 to just below 2/E_d = 3.84, the open range of eq. 21 in which the
estimate converges. Its
addresses are 0 until the ECU is linked; `mpctune a2l` then fills them in from the image's
symbol table (the struct's address plus each field's offset), rewriting the file atomically.
Here the ECU is a stand-in program that loads the struct and prints what it would run with:

```
$ cc -std=c99 -I runtime -o ecu ecu.c hdct_sync_gains.c runtime/mpctune_runtime.c
EOF
cc -std=c99 -I "$root/runtime" -o ecu ecu.c hdct_sync_gains.c "$root/runtime/mpctune_runtime.c"
echo '$ mpctune a2l --elf ecu --a2l hdct_sync.a2l'
"$D" a2l --elf ecu --a2l hdct_sync.a2l
echo '$ nm -S ecu | grep CALIBRATION'
nm -S ecu | grep CALIBRATION
echo '$ sed -n "/begin CHARACTERISTIC/,\$p" hdct_sync.a2l'
sed -n '/begin CHARACTERISTIC/,$p' hdct_sync.a2l
cat <<'EOF'
```

## 4. Adjusting a parameter

On the bench the engineer lowers the observer gain from 2 to 1.5, inside the A2L's limits. A
calibration tool writes the new value at the A2L's address in calibration memory; here
`docs/calibration_write.py` does the same to the image file (it finds the file offset of the
address from the ELF section headers and writes the value as a little-endian float), and the
ECU runs with it:

```
$ ./ecu
EOF
./ecu
echo '$ python3 docs/calibration_write.py ecu hdct_sync.a2l HDCT_SYNC_CALIBRATION.observer_gain 1.5'
/usr/bin/env python3 "$root/docs/calibration_write.py" ecu hdct_sync.a2l HDCT_SYNC_CALIBRATION.observer_gain 1.5
echo '$ ./ecu'
./ecu
cat <<'EOF'
```

To keep the new value, the calibration tool exports it as a DCM file again; to give it to
mpctune, set it in the config (`observer.gain: 1.5`) and run `tune` to check the loop with it
before the value goes into a release.
EOF
} > "$OUT"
