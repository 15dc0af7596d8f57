#!/usr/bin/env bash
# Compiles a generated gain header with gcc and clang as C89, C99, C11 and C++17 under strict
# warnings, in a translation unit that uses only a few of its symbols (docs/design.md §6).
# Usage: compile_matrix.sh HEADER      (prefix and scalar type are read from the header)
set -euo pipefail
header=$(realpath "$1")
prefix=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX .*/\1/p' "$header")
scalar=$(grep -q '^ \* scalar       float' "$header" && echo float || echo double)
[ -n "$prefix" ] || { echo "no ${prefix}_KX in $header"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/unit.c" <<UNIT
#include "$(basename "$header")"
$scalar ${prefix,,}_first_move($scalar w, $scalar dx, $scalar y);
$scalar ${prefix,,}_first_move($scalar w, $scalar dx, $scalar y) {
  static const $scalar kx[${prefix}_NX] = ${prefix}_KX;
  return ${prefix}_KY * w - (kx[0] * dx + kx[${prefix}_NX - 1] * y);
}
UNIT
cp "$header" "$dir/"
cp "$dir/unit.c" "$dir/unit.cpp"
warnings="-Wall -Wextra -Wpedantic -Werror -Wconversion -Wdouble-promotion -Wshadow"
status=0
for cc in gcc clang; do
  for std in c89 c99 c11; do
    if "$cc" -std=$std $warnings -c "$dir/unit.c" -o "$dir/unit.o"; then echo "ok   $cc -std=$std";
    else echo "FAIL $cc -std=$std"; status=1; fi
  done
done
for cxx in g++ clang++; do
  if "$cxx" -std=c++17 $warnings -Wold-style-cast -c "$dir/unit.cpp" -o "$dir/unit.o"; then echo "ok   $cxx -std=c++17";
  else echo "FAIL $cxx -std=c++17"; status=1; fi
done
exit $status
