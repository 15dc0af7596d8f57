#!/usr/bin/env bash
# cppcheck's MISRA C:2012 addon on the reference runtime (float and double) and on generated
# gain headers, each header in a translation unit that uses every macro it defines, as an ECU's
# calibration file would, P_PARAMS with the runtime in the header's scalar; a header of
# header.storage: calibration with its FILE.c and a unit that loads its struct. Any finding fails,
# advisory or not; the justified ones are suppressed in misra.supp beside this script, each
# with its rule and reason in docs/header.md ("MISRA").
# Usage: misra_check.sh HEADER...     (MISRA_KEEP=DIR keeps the generated units in DIR)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=${MISRA_KEEP:-$(mktemp -d)}
[ -n "${MISRA_KEEP:-}" ] || trap 'rm -rf "$dir"' EXIT
# A copy of the runtime: cppcheck writes its dump files beside the sources it checks, and two
# runs of this script at once (ctest -j) must not share them.
runtime="$dir/runtime"
mkdir -p "$runtime"
cp "$here/../../runtime/mpctune_runtime.h" "$here/../../runtime/mpctune_runtime.c" "$runtime/"
# misra [-D/-U MPCTUNE_RT_DOUBLE] [FILE...]: cppcheck on the runtime with FILEs, as one program.
# Without -D or -U, every configuration of the runtime, float and MPCTUNE_RT_DOUBLE, in one run
# (so that rule 2.5 sees the macros each configuration uses); a header's unit is checked with
# the runtime in its own scalar. Prints the findings and fails on any.
misra() {
  local out findings
  out=$(cppcheck --addon=misra --std=c99 --language=c --enable=style --inline-suppr \
    --suppressions-list="$here/misra.supp" --template='{file}:{line}: {id}: {message}' \
    -I"$runtime" -I"$dir" "$@" "$runtime/mpctune_runtime.c" 2>&1)
  findings=$(grep -E '^[^ ]+:[0-9]+: ' <<< "$out" || true)
  [ -z "$findings" ] || { echo "$findings"; return 1; }
  if [ $# -eq 0 ] && ! grep -q "^Checking .*mpctune_runtime.c: MPCTUNE_RT_DOUBLE" <<< "$out"; then
    echo "$out"; echo "the runtime's double configuration was not checked"; return 1
  fi
}
status=0
if misra; then echo "ok   runtime, float and MPCTUNE_RT_DOUBLE";
else echo "FAIL runtime"; status=1; fi
for header in "$@"; do
  name=$(basename "$header")
  prefix=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX .*/\1/p' "$header")
  scalar=$(grep -q '^ \* scalar       float' "$header" && echo float || echo double)
  # header.storage: calibration: no gain macros; the struct is defined in FILE.c, checked with it.
  calibration=$(sed -n 's/^extern const volatile mpctune_params \([A-Z0-9_]*\)_CALIBRATION;$/\1/p' "$header")
  prefix=${prefix:-$calibration}
  # A schedule's header (docs/header.md, "Schedules"): tables per point, checked as arrays below.
  schedule=$(sed -n 's/^#define \([A-Z0-9_]*\)_KX_TABLE .*/\1/p' "$header")
  prefix=${prefix:-$schedule}
  [ -n "$prefix" ] || { echo "FAIL $name: no _KX macro and no _CALIBRATION"; status=1; continue; }
  cp "$header" "$dir/"
  sources=("$dir/${name%.h}_use.c")
  if [ -n "$calibration" ]; then
    cp "${header%.h}.c" "$dir/"
    sources+=("$dir/${name%.h}.c")
  fi
  {
    [ -z "$schedule" ] || echo "#include <stddef.h>"
    echo "#include \"mpctune_runtime.h\""
    echo "#include \"$name\""
    if [ -n "$schedule" ]; then
      echo "extern const int ${prefix,,}_sizes[4];"
      echo "const int ${prefix,,}_sizes[4] = {${prefix}_FORMAT, ${prefix}_N, ${prefix}_NX, ${prefix}_POINTS};"
      # Each table as an array of [POINTS][its entries per point], each index macro as an int.
      points=$(sed -n "s/^#define ${prefix}_POINTS //p" "$header")
      : > "$dir/${name%.h}_tables"
      grep "^#define ${prefix}_[A-Z0-9_]* " "$header" | while read -r _ macro value; do
        object=$(tr 'A-Z' 'a-z' <<< "$macro")
        case "$macro" in
          ${prefix}_FORMAT|${prefix}_N|${prefix}_NX|${prefix}_POINTS) continue ;;
          ${prefix}_POINT_*) echo "extern const int $object;"; echo "const int $object = $macro;"; continue ;;
          ${prefix}_KY_TABLE|${prefix}_CD) size="[$(( $(tr -cd , <<< "$value" | wc -c) + 1 ))]" ;;
          ${prefix}_*_TABLE) size="[${prefix}_POINTS][$(( ($(tr -cd , <<< "$value" | wc -c) + 1) / points ))]" ;;
          *) size="" ;;
        esac
        # The tables are read by mpctune_select below, in the one function that uses them (rule 8.9).
        case "$macro" in
          ${prefix}_*_TABLE) echo "  static const $scalar $object$size = $macro;" >> "$dir/${name%.h}_tables" ;;
          *) echo "extern const $scalar $object$size;"; echo "const $scalar $object$size = $macro;" ;;
        esac
      done
    else
    echo "extern const int ${prefix,,}_sizes[5];"
    echo "const int ${prefix,,}_sizes[5] = {${prefix}_FORMAT, ${prefix}_N, ${prefix}_NX, ${prefix}_NP, ${prefix}_NC};"
    fi
    if [ -n "$schedule" ]; then
      # A point selected from the tables with the runtime's mpctune_select, as docs/header.md shows.
      p=${prefix,,}
      l=$(grep -q "^#define ${prefix}_L_TABLE " "$header" && echo "&${p}_l_table[0][0]" || echo NULL)
      echo "extern int ${p}_select(mpctune_params* p, int point);"
      echo "int ${p}_select(mpctune_params* p, int point) {"
      cat "$dir/${name%.h}_tables"
      echo "  return mpctune_select(p, point, ${prefix}_POINTS, ${prefix}_N, &${p}_kx_table[0][0], ${p}_ky_table,"
      echo "                        &${p}_ad_table[0][0], &${p}_bd_table[0][0], &${p}_ed_table[0][0], $l);"
      echo "}"
    elif [ -n "$calibration" ]; then
      echo "extern void ${prefix,,}_load(mpctune_params* p);"
      echo "void ${prefix,,}_load(mpctune_params* p) {"
      echo "  mpctune_load(p, &${prefix}_CALIBRATION);"
      echo "}"
    else
      echo "extern const mpctune_params ${prefix,,}_params;"
      echo "const mpctune_params ${prefix,,}_params = ${prefix}_PARAMS(${prefix}_TORQUE_MIN, ${prefix}_TORQUE_MAX, ${prefix}_TORQUE_RATE);"
    fi
    # Every value macro as a const object of the scalar type; an array sized by its count (that
    # the count matches the size macros is checked by the test Header.EmittedTextRules).
    [ -n "$schedule" ] || grep "^#define ${prefix}_[A-Z_]* " "$header" | while read -r _ macro value; do
      case "$macro" in ${prefix}_FORMAT|${prefix}_N|${prefix}_NX|${prefix}_NP|${prefix}_NC) continue ;; esac
      if [ "$macro" = "${prefix}_RUN_ID" ]; then  # the calibration pair's fingerprint, an unsigned long
        echo "extern const unsigned long ${prefix,,}_run_id;"
        echo "const unsigned long ${prefix,,}_run_id = ${prefix}_RUN_ID;"
        continue
      fi
      size=""
      if [ "${value:0:1}" = "{" ]; then size="[$(( $(tr -cd , <<< "$value" | wc -c) + 1 ))]"; fi
      object=$(tr 'A-Z' 'a-z' <<< "$macro")
      echo "extern const $scalar $object$size;"
      echo "const $scalar $object$size = $macro;"
    done
  } > "$dir/${name%.h}_use.c"
  if misra "$([ "$scalar" = float ] && echo -U || echo -D)MPCTUNE_RT_DOUBLE" "${sources[@]}"; then
    echo "ok   $name${calibration:+ and ${name%.h}.c}"
  else echo "FAIL $name${calibration:+ and ${name%.h}.c}"; status=1; fi
done
exit $status
