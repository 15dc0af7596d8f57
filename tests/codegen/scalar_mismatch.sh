#!/usr/bin/env bash
# A gain header and the reference runtime of another scalar type must not compile together:
# compiles HEADER's P_PARAMS with the runtime in the header's scalar (which must compile) and in
# the other one (which must fail, on the format and scalar tag P_PARAMS names), as C99 with gcc
# and as C++17 with g++, and prints the compiler's error for the mismatch; and the header as
# format 2 wrote its tag must fail on the identifier that says to regenerate it. Exits 0 only
# when every pairing does what it must.
# Usage: scalar_mismatch.sh HEADER...
set -euo pipefail
runtime=$(cd "$(dirname "$0")/../../runtime" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
status=0
for header in "$@"; do
  name=$(basename "$header")
  prefix=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX .*/\1/p' "$header")
  scalar=$(grep -q '^ \* scalar       float' "$header" && echo float || echo double)
  tag=$(grep -o -m1 'MPCTUNE_RT_FORMAT_[0-9]*_[A-Z]*' <(grep "^#define ${prefix}_PARAMS(" "$header") || true)
  [ -n "$tag" ] || { echo "FAIL $name: no format tag in ${prefix}_PARAMS"; status=1; continue; }
  cp "$header" "$dir/"
  printf '#include "mpctune_runtime.h"\n#include "%s"\nextern const mpctune_params p;\nconst mpctune_params p = %s_PARAMS(0, 0, 1);\n' \
    "$name" "$prefix" > "$dir/unit.c"
  cp "$dir/unit.c" "$dir/unit.cpp"
  for runtime_scalar in float double; do
    define=$([ $runtime_scalar = double ] && echo -DMPCTUNE_RT_DOUBLE || true)
    for compiler in "gcc -std=c99 -c $dir/unit.c" "g++ -std=c++17 -c $dir/unit.cpp"; do
      if $compiler -Wall -Wextra -Werror -I"$runtime" -I"$dir" $define -o "$dir/unit.o" 2> "$dir/errors"; then
        result=compiles
      else
        result=refused
      fi
      what="$name ($scalar) with the $runtime_scalar runtime, ${compiler%% -c*}"
      if [ $runtime_scalar = "$scalar" ] && [ $result = compiles ]; then echo "ok   $what: compiles";
      elif [ $runtime_scalar != "$scalar" ] && [ $result = refused ] && grep -q "error: .*$tag" "$dir/errors"; then
        echo "ok   $what: refused: $(grep -m1 -o "error: .*" "$dir/errors")"
      else echo "FAIL $what: $result"; cat "$dir/errors"; status=1; fi
    done
  done
  # The same header as format 2 wrote its tag: refused with the words that say what to do.
  sed "s/MPCTUNE_RT_FORMAT_3_/MPCTUNE_RT_FORMAT_2_/" "$header" > "$dir/$name"
  define=$([ "$scalar" = double ] && echo -DMPCTUNE_RT_DOUBLE || true)
  if gcc -std=c99 -c "$dir/unit.c" -Wall -Wextra -Werror -I"$runtime" -I"$dir" $define -o "$dir/unit.o" 2> "$dir/errors"; then
    echo "FAIL $name as format 2: compiles"; status=1
  elif grep -q "mpctune_header_of_format_2_regenerate_it_with_mpctune_tune_for_format_3" "$dir/errors"; then
    echo "ok   $name as format 2: refused, naming what to do"
  else
    echo "FAIL $name as format 2: refused without the words"; cat "$dir/errors"; status=1
  fi
done
exit $status
