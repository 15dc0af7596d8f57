#!/usr/bin/env bash
# Instructions per control step of the reference runtime (float, MPC + observer, first-order
# plant, cc -O2, x86-64), counted by callgrind: mpctune_step's own count over 10000 steps.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cc -O2 -std=c99 -Iruntime -Itests/golden bench/runtime_steps.c runtime/mpctune_runtime.c -o "$dir/steps"
valgrind --tool=callgrind --callgrind-out-file="$dir/cg" "$dir/steps" 10000 > /dev/null 2>&1
total=$(callgrind_annotate --inclusive=yes "$dir/cg" | sed -n 's/^ *\([0-9,]*\) .*:mpctune_step .*/\1/p' | head -1 | tr -d ,)
echo "mpctune_step: $total instructions for 10000 steps = $(awk "BEGIN { printf \"%.1f\", $total / 10000 }") per step"
