#!/bin/bash
# The C and C++ sources against .clang-format (Debian 12's clang-format 14), or, with --refuses,
# proof that the check fails: a copy of one source with one line broken out of the format must be
# refused. The generated headers and sources in tests/golden/ are output, not source, and are not
# checked. Usage: format.sh SOURCE_DIR [--refuses]
set -euo pipefail
src=$1
format=$(command -v clang-format-14 || command -v clang-format)
cd "$src"
files=$(find bench cli codegen config core examples fuzz plot python runtime study tests tuner \
          -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.c' -o -name '*.h' \) \
          -not -path 'tests/golden/*' | LC_ALL=C sort)
if [ "${2:-}" = --refuses ]; then
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  cp .clang-format "$dir/"
  # Two statements on one line: the style puts each on its own.
  { cat runtime/mpctune_runtime.h; echo 'static int mpctune_format_probe(void) { int a = 1; int b = 2; return a + b; }'; } \
    > "$dir/probe.h"
  if "$format" --dry-run --Werror "$dir/probe.h" 2>/dev/null; then
    echo "FAIL: a line out of the format was not refused"
    exit 1
  fi
  echo "refused a line out of the format"
  exit 0
fi
echo "$(echo "$files" | wc -l) files against .clang-format with $("$format" --version)"
echo "$files" | xargs "$format" --dry-run --Werror
