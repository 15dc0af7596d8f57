#!/usr/bin/env bash
# tune --a2l and mpctune a2l --elf: the A2L of a float and a double example passes the strict
# grammar check (a2l_check.py), and the check fails on an unbalanced /begin ... /end, an unknown
# keyword, a missing field and a dangling reference; the addresses filled in from a program
# built with the header's calibration source equal its symbol's address (nm -S) plus each
# field's offset as the compiler lays it out (offsetof), within the symbol's size; and an image
# that is not ELF, or lacks the symbol, is refused with exit 2 and the file left as it was.
# Usage: a2l.sh MPCTUNE SOURCE_DIR
set -euo pipefail
mpctune=$(realpath "$1"); source=$(realpath "$2")
check="python3 $source/tests/codegen/a2l_check.py"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL $*"; exit 1; }
checked=0  # a loop that stops early (an expansion error ends it without set -e) must not pass
for example in hdct_1to3_upshift paper_fig5; do
  "$mpctune" tune "$source/examples/$example.yaml" --set header.storage=calibration --header "$example.h" \
    --a2l "$example.a2l" > /dev/null
  $check "$example.a2l" || fail "$example.a2l does not pass the grammar check"
  prefix=$(sed -n 's/^extern const volatile mpctune_params \([A-Z0-9_]*\)_CALIBRATION;$/\1/p' "$example.h")
  double=$(grep -q '^ \* scalar       double' "$example.h" && echo -DMPCTUNE_RT_DOUBLE || true)
  # The fields' offsets as the compiler lays them out, printed by the program itself.
  cat > main.c <<UNIT
#include <stddef.h>
#include <stdio.h>
#include "$example.h"
int main(void) {
  mpctune_params p;
  mpctune_load(&p, &${prefix}_CALIBRATION);
  printf("ky %u\nkx %u\nobserver_gain %u\ntorque_min_Nm %u\ntorque_max_Nm %u\ntorque_rate_max_Nm_per_s %u\nsize %u\n",
         (unsigned)offsetof(mpctune_params, ky), (unsigned)offsetof(mpctune_params, kx),
         (unsigned)offsetof(mpctune_params, observer_gain), (unsigned)offsetof(mpctune_params, torque_min_Nm),
         (unsigned)offsetof(mpctune_params, torque_max_Nm), (unsigned)offsetof(mpctune_params, torque_rate_max_Nm_per_s),
         (unsigned)sizeof(mpctune_params));
  return p.n > 0 ? 0 : 1;
}
UNIT
  gcc -std=c99 $double -I"$source/runtime" main.c "$example.c" "$source/runtime/mpctune_runtime.c" -o ecu
  ./ecu > offsets
  cp "$example.a2l" before.a2l
  "$mpctune" a2l --elf ecu --a2l "$example.a2l" > /dev/null
  $check "$example.a2l" || fail "$example.a2l with addresses does not pass the grammar check"
  read -r address size < <(nm -S ecu | awk -v s="${prefix}_CALIBRATION" '$4 == s { print $1, $2 }')
  [ $((16#$size)) -eq "$(sed -n 's/^size //p' offsets)" ] || fail "$example: nm -S size $size is not sizeof"
  n=0
  while read -r kind addr link offset; do
    field=${link#*.}
    expected=$(( 16#$address + $(sed -n "s/^$field //p" offsets) ))
    [ $((addr)) -eq $expected ] || fail "$example: $link at $addr, expected $(printf 0x%08X $expected)"
    [ "$offset" -eq "$(sed -n "s/^$field //p" offsets)" ] || fail "$example: SYMBOL_LINK offset $offset of $link"
    n=$((n + 1))
  done < <(awk '/\/begin CHARACTERISTIC/ { name = $3 } /^ *(VALUE|VAL_BLK) / { addr = $2; kind = $1 }
               /^ *SYMBOL_LINK / { print kind, addr, name, $3 }' "$example.a2l")
  [ $n -ge 3 ] || fail "$example: only $n characteristics"
  echo "ok   $example: $n addresses equal nm -S plus offsetof, the grammar check passes"
  # Bad images: the file is left as it was.
  cp "$example.a2l" filled.a2l
  if "$mpctune" a2l --elf main.c --a2l "$example.a2l" 2> err; then fail "a C file taken for an ELF image"; fi
  grep -q "not an ELF image" err || fail "$(cat err)"
  gcc -c -x c /dev/null -o empty.o
  code=0; "$mpctune" a2l --elf empty.o --a2l "$example.a2l" 2> err || code=$?
  [ $code -eq 2 ] && grep -q "without the symbol ${prefix}_CALIBRATION" err || fail "no symbol: exit $code, $(cat err)"
  cmp -s filled.a2l "$example.a2l" || fail "a refused image changed the file"
  checked=$((checked + 1))
done
[ $checked -eq 2 ] || fail "only $checked examples checked"
# The grammar check fails on each kind of error, once each.
a2l=hdct_1to3_upshift.a2l
expect_refused() {  # WHAT EXPECTED-MESSAGE SED-SCRIPT
  sed "$3" "$a2l" > broken.a2l
  ! cmp -s "$a2l" broken.a2l || fail "$1: the edit changed nothing"
  if $check broken.a2l > out; then fail "$1 passed the grammar check"; fi
  grep -q "$2" out || fail "$1: $(cat out)"
  echo "ok   refused: $1"
}
expect_refused "an unbalanced /begin" "/begin PROJECT is never closed" '/^\/end PROJECT/d'
expect_refused "an unknown keyword" "unknown keyword SYMBOL_LNK in CHARACTERISTIC" 's/SYMBOL_LINK/SYMBOL_LNK/'
expect_refused "a missing field" "CHARACTERISTIC: missing field" 's/\(VALUE 0x[0-9A-F]* RL_FLOAT32 0 CM_Nm_s [^ ]*\) [^ ]*$/\1/'
expect_refused "a dangling reference" "CM_Nm_x names no COMPU_METHOD" 's/ RL_FLOAT32 0 CM_Nm_s / RL_FLOAT32 0 CM_Nm_x /'
