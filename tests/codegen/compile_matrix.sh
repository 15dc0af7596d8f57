#!/usr/bin/env bash
# Compiles a generated gain header with gcc and clang as C89, C99, C11 and C++17 under strict
# warnings: in a translation unit that uses only a few of its symbols (docs/design.md §6), and
# in one that initializes the reference runtime's parameters with its P_PARAMS, with the
# runtime in the header's scalar (MPCTUNE_RT_DOUBLE for a double header). A header of
# header.storage: calibration: a unit that reads and loads its struct, and its FILE.c itself. A
# schedule's header: a unit that selects a point from its tables with mpctune_select.
# Usage: compile_matrix.sh HEADER      (prefix and scalar type are read from the header)
#        compile_matrix.sh --runtime   (the reference runtime's own source, float and double)
set -euo pipefail
runtime=$(cd "$(dirname "$0")/../../runtime" && pwd)
warnings="-Wall -Wextra -Wpedantic -Werror -Wconversion -Wdouble-promotion -Wshadow"
if [ "${1:-}" = --runtime ]; then
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  cp "$runtime/mpctune_runtime.c" "$dir/runtime.cpp"
  status=0
  for scalar in "" -DMPCTUNE_RT_DOUBLE; do
    for cc in gcc clang; do
      for std in c89 c99 c11; do
        if "$cc" -std=$std $warnings $scalar -I"$runtime" -c "$runtime/mpctune_runtime.c" -o "$dir/runtime.o"; then
          echo "ok   $cc -std=$std runtime $scalar"
        else echo "FAIL $cc -std=$std runtime $scalar"; status=1; fi
      done
    done
    for cxx in g++ clang++; do
      if "$cxx" -std=c++17 $warnings -Wold-style-cast $scalar -I"$runtime" -c "$dir/runtime.cpp" -o "$dir/runtime.o"; then
        echo "ok   $cxx -std=c++17 runtime $scalar"
      else echo "FAIL $cxx -std=c++17 runtime $scalar"; status=1; fi
    done
  done
  exit $status
fi
header=$(realpath "$1")
prefix=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX .*/\1/p' "$header")
# header.storage: calibration: no gain macros, but a struct declared here and defined in the .c
calibration=$(sed -n 's/^extern const volatile mpctune_params \([A-Z0-9_]*\)_CALIBRATION;$/\1/p' "$header")
prefix=${prefix:-$calibration}
# A schedule's header (docs/header.md, "Schedules"): tables per point instead of P_KX.
schedule=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX_TABLE .*/\1/p' "$header")
prefix=${prefix:-$schedule}
scalar=$(grep -q '^ \* scalar       float' "$header" && echo float || echo double)
[ -n "$prefix" ] || { echo "no _KX and no _CALIBRATION in $header"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
limit=$([ "$scalar" = float ] && echo 60.0f || echo 60.0)
if [ -n "$schedule" ]; then
# A unit that takes one point's first move from the tables, and one that selects a point with
# the runtime's mpctune_select, as docs/header.md shows it (NULL for L without an observer).
l="NULL"
observer=""
if grep -q "^#define ${prefix}_L_TABLE " "$header"; then
  l="&l[0][0]"
  observer="  static const $scalar l[${prefix}_POINTS][${prefix}_N] = ${prefix}_L_TABLE;"
fi
cat > "$dir/params.c" <<UNIT
#include <stddef.h>
#include "mpctune_runtime.h"
#include "$(basename "$header")"
int ${prefix,,}_select(mpctune_params* p, int point);
int ${prefix,,}_select(mpctune_params* p, int point) {
  static const $scalar kx[${prefix}_POINTS][${prefix}_NX] = ${prefix}_KX_TABLE;
  static const $scalar ky[${prefix}_POINTS] = ${prefix}_KY_TABLE;
  static const $scalar ad[${prefix}_POINTS][${prefix}_N * ${prefix}_N] = ${prefix}_AD_TABLE;
  static const $scalar bd[${prefix}_POINTS][${prefix}_N] = ${prefix}_BD_TABLE;
  static const $scalar ed[${prefix}_POINTS][${prefix}_N] = ${prefix}_ED_TABLE;
$observer
  return mpctune_select(p, point, ${prefix}_POINTS, ${prefix}_N, &kx[0][0], ky, &ad[0][0], &bd[0][0], &ed[0][0], $l);
}
UNIT
cat > "$dir/unit.c" <<UNIT
#include "$(basename "$header")"
$scalar ${prefix,,}_first_move(unsigned int point, $scalar w, $scalar dx, $scalar y);
$scalar ${prefix,,}_first_move(unsigned int point, $scalar w, $scalar dx, $scalar y) {
  static const $scalar kx[${prefix}_POINTS][${prefix}_NX] = ${prefix}_KX_TABLE;
  static const $scalar ky[${prefix}_POINTS] = ${prefix}_KY_TABLE;
  static const $scalar ad[${prefix}_POINTS][${prefix}_N * ${prefix}_N] = ${prefix}_AD_TABLE;
  return ky[point] * w - (kx[point][0] * dx + kx[point][${prefix}_NX - 1] * y) + 0.0${scalar:0:1} * ad[point][0];
}
UNIT
units="unit params"
elif [ -z "$calibration" ]; then
cat > "$dir/unit.c" <<UNIT
#include "$(basename "$header")"
$scalar ${prefix,,}_first_move($scalar w, $scalar dx, $scalar y);
$scalar ${prefix,,}_first_move($scalar w, $scalar dx, $scalar y) {
  static const $scalar kx[${prefix}_NX] = ${prefix}_KX;
  return ${prefix}_KY * w - (kx[0] * dx + kx[${prefix}_NX - 1] * y);
}
UNIT
cat > "$dir/params.c" <<UNIT
#include "mpctune_runtime.h"
#include "$(basename "$header")"
extern const mpctune_params ${prefix,,}_params;
const mpctune_params ${prefix,,}_params = ${prefix}_PARAMS(-$limit, $limit, ${prefix}_TORQUE_RATE);
UNIT
units="unit params"
else
# The header with a unit that reads the struct and one that loads it; the source file itself.
cat > "$dir/unit.c" <<UNIT
#include "$(basename "$header")"
$scalar ${prefix,,}_first_move($scalar w, $scalar dx, $scalar y);
$scalar ${prefix,,}_first_move($scalar w, $scalar dx, $scalar y) {
  return ${prefix}_CALIBRATION.ky * w - (${prefix}_CALIBRATION.kx[0] * dx + ${prefix}_CALIBRATION.kx[${prefix}_NX - 1] * y);
}
void ${prefix,,}_load(mpctune_params* p);
void ${prefix,,}_load(mpctune_params* p) { mpctune_load(p, &${prefix}_CALIBRATION); }
UNIT
cp "${header%.h}.c" "$dir/params.c"
units="unit params"
fi
cp "$header" "$dir/"
cp "$dir/unit.c" "$dir/unit.cpp"
cp "$dir/params.c" "$dir/params.cpp"
runtime_flags="-I$runtime $([ "$scalar" = double ] && echo -DMPCTUNE_RT_DOUBLE || true)"
status=0
for unit in $units; do
  flags=$([ $unit = params ] || [ -n "$calibration" ] && echo "$runtime_flags" || true)
  for cc in gcc clang; do
    for std in c89 c99 c11; do
      if "$cc" -std=$std $warnings $flags -c "$dir/$unit.c" -o "$dir/$unit.o"; then echo "ok   $cc -std=$std $unit";
      else echo "FAIL $cc -std=$std $unit"; status=1; fi
    done
  done
  for cxx in g++ clang++; do
    if "$cxx" -std=c++17 $warnings -Wold-style-cast $flags -c "$dir/$unit.cpp" -o "$dir/$unit.o"; then echo "ok   $cxx -std=c++17 $unit";
    else echo "FAIL $cxx -std=c++17 $unit"; status=1; fi
  done
done
exit $status
