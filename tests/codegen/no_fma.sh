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
exit $status
