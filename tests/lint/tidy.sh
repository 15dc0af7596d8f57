#!/bin/bash
# clang-tidy (Debian 12's clang-tidy 14) on the product's own sources, the libraries and the
# front ends, not the tests, with the compile commands of the build. The checks are bugprone-*
# and performance-*, less the ones whose findings are style or covered otherwise:
#   bugprone-easily-swappable-parameters    every (double, double) signature of the design code
#   bugprone-narrowing-conversions          -Wconversion, an error in the build, covers it
#   performance-inefficient-vector-operation, performance-inefficient-string-concatenation
#                                           reserve() and += in loops of a few entries
# Any finding fails. With --refuses, proof that the check fails: a probe with a semicolon after
# an if must be refused. Usage: tidy.sh BUILD_DIR SOURCE_DIR [--refuses]
set -euo pipefail
build=$1
src=$2
tidy=$(command -v clang-tidy-14 || command -v clang-tidy)
checks='-*,bugprone-*,performance-*,-bugprone-easily-swappable-parameters,-bugprone-narrowing-conversions,-performance-inefficient-vector-operation,-performance-inefficient-string-concatenation'
if [ "${3:-}" = --refuses ]; then
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  printf 'int probe(int x) {\n  if (x > 0);\n  return x;\n}\n' > "$dir/probe.cpp"
  found=$("$tidy" --quiet --checks="$checks" "$dir/probe.cpp" -- -std=c++17 2>/dev/null || true)
  if [[ $found == *bugprone-suspicious-semicolon* ]]; then
    echo "refused the probe"
    exit 0
  fi
  echo "FAIL: the probe was not refused"
  exit 1
fi
files=$(/usr/bin/python3 - "$build/compile_commands.json" "$src" <<'PY'
import json, os, sys
src = os.path.realpath(sys.argv[2])
for f in sorted({os.path.realpath(e["file"]) for e in json.load(open(sys.argv[1]))}):
    rel = os.path.relpath(f, src)
    if rel.split(os.sep)[0] in ("core", "tuner", "codegen", "config", "runtime", "study", "plot", "cli", "python"):
        print(f)
PY
)
echo "$(echo "$files" | wc -l) files, checks $checks"
out=$(mktemp)
err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
# The project's own headers are checked too, where the sources include them. GCC's
# -fno-fat-lto-objects (pybind11's flags) is unknown to clang: not a finding. clang-tidy exits
# non-zero when it cannot process a file (a compile error): that fails too.
headers="^$(realpath "$src")/(core|tuner|codegen|config|runtime|study|plot|cli|python)/"
status=0
echo "$files" | xargs -P "$(nproc)" -n 4 "$tidy" -p "$build" --quiet --checks="$checks" --header-filter="$headers" \
  --extra-arg=-Wno-ignored-optimization-argument > "$out" 2> "$err" || status=$?
if [ "$status" -ne 0 ] || grep -q 'warning:\|error:' "$out"; then
  cat "$out"
  grep -v ' warnings\? generated\.$' "$err" || true
  echo "FAIL: clang-tidy exited $status and found $(grep -c 'warning:\|error:' "$out" || true)"
  exit 1
fi
echo "no findings"
