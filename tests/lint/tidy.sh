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
  if "$tidy" --quiet --checks="$checks" "$dir/probe.cpp" -- -std=c++17 2>/dev/null | grep -q 'bugprone-suspicious-semicolon'; then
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
trap 'rm -f "$out"' EXIT
# GCC's -fno-fat-lto-objects (pybind11's flags) is unknown to clang: not a finding.
echo "$files" | xargs -P "$(nproc)" -n 4 "$tidy" -p "$build" --quiet --checks="$checks" \
  --extra-arg=-Wno-ignored-optimization-argument > "$out" 2>/dev/null || true
if grep -q 'warning:\|error:' "$out"; then
  cat "$out"
  echo "FAIL: clang-tidy found $(grep -c 'warning:\|error:' "$out")"
  exit 1
fi
echo "no findings"
