#!/usr/bin/env bash
# cppcheck's MISRA C:2012 addon on the reference runtime (float and double) and on generated
# gain headers, each header in a translation unit that uses every macro it defines, as an ECU's
# calibration file would. Any finding fails; the justified ones are suppressed in misra.supp
# beside this script, each with its rule and reason in docs/header.md ("MISRA").
# Usage: misra_check.sh HEADER...     (MISRA_KEEP=DIR keeps the generated units in DIR)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
runtime=$(cd "$here/../../runtime" && pwd)
dir=${MISRA_KEEP:-$(mktemp -d)}
[ -n "${MISRA_KEEP:-}" ] || trap 'rm -rf "$dir"' EXIT
misra() {  # files... ; prints findings, fails on any
  cppcheck --addon=misra --std=c99 --language=c --enable=style --inline-suppr -q \
    --suppressions-list="$here/misra.supp" --error-exitcode=1 --template='{file}:{line}: {id}: {message}' "$@"
}
status=0
for define in "" "-DMPCTUNE_RT_DOUBLE"; do
  if misra $define -I"$runtime" "$runtime/mpctune_runtime.c"; then echo "ok   runtime ${define:-float}";
  else echo "FAIL runtime ${define:-float}"; status=1; fi
done
for header in "$@"; do
  name=$(basename "$header")
  prefix=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX .*/\1/p' "$header")
  scalar=$(grep -q '^ \* scalar       float' "$header" && echo float || echo double)
  [ -n "$prefix" ] || { echo "FAIL $name: no _KX macro"; status=1; continue; }
  cp "$header" "$dir/"
  {
    echo "#include \"$name\""
    echo "extern const int ${prefix,,}_sizes[4];"
    echo "const int ${prefix,,}_sizes[4] = {${prefix}_N, ${prefix}_NX, ${prefix}_NP, ${prefix}_NC};"
    # Every value macro as a const object of the scalar type; an array sized by its count (that
    # the count matches the size macros is checked by the test Header.EmittedTextRules).
    grep "^#define ${prefix}_[A-Z_]* " "$header" | while read -r _ macro value; do
      case "$macro" in ${prefix}_N|${prefix}_NX|${prefix}_NP|${prefix}_NC) continue ;; esac
      size=""
      if [ "${value:0:1}" = "{" ]; then size="[$(( $(tr -cd , <<< "$value" | wc -c) + 1 ))]"; fi
      object=$(tr 'A-Z' 'a-z' <<< "$macro")
      echo "extern const $scalar $object$size;"
      echo "const $scalar $object$size = $macro;"
    done
  } > "$dir/${name%.h}_use.c"
  if misra -I"$dir" "$dir/${name%.h}_use.c"; then echo "ok   $name";
  else echo "FAIL $name"; status=1; fi
done
exit $status
