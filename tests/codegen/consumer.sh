#!/usr/bin/env bash
# Installs this build to a temporary prefix, builds examples/ecu against it as a stand-alone
# CMake project (which generates its header at build time), runs it, then edits the config
# and checks that the next build regenerates the header, and builds it again with the
# calibration struct (ECU_CALIBRATION). Then builds and runs examples/study,
# a C++ program on the installed libraries.
# Usage: consumer.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1"); source=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cp "$source/examples/hdct_1to3_upshift.yaml" "$work/shift.yaml"
cmake -S "$source/examples/ecu" -B "$work/ecu" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DSHIFT_CONFIG="$work/shift.yaml" > /dev/null
cmake --build "$work/ecu" > "$work/build1.log" || { cat "$work/build1.log"; exit 1; }
header="$work/ecu/gains/hdct_sync_gains.h"
test -f "$header" || { echo "no header generated"; cat "$work/build1.log"; exit 1; }
"$work/ecu/ecu_demo"
before=$(sed -n 's/^#define HDCT_SYNC_KX //p' "$header")
sed -i 's/overshoot: 0.15/overshoot: 0.2/' "$work/shift.yaml"
cmake --build "$work/ecu" > "$work/build2.log" || { cat "$work/build2.log"; exit 1; }
grep -q "mpctune: gain header" "$work/build2.log" || { echo "the header was not regenerated"; exit 1; }
after=$(sed -n 's/^#define HDCT_SYNC_KX //p' "$header")
[ "$before" != "$after" ] || { echo "the gains did not change with the config"; exit 1; }
"$work/ecu/ecu_demo"
echo "consumer built, header regenerated after the config changed: KX $before -> $after"
# The same example with header.storage: calibration: the header's .c is generated and built, the
# struct is in its linker section, and the program runs on it.
cmake -S "$source/examples/ecu" -B "$work/ecu_cal" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DSHIFT_CONFIG="$work/shift.yaml" -DECU_CALIBRATION=ON > /dev/null
cmake --build "$work/ecu_cal" > "$work/build4.log" || { cat "$work/build4.log"; exit 1; }
test -f "$work/ecu_cal/gains/hdct_sync_gains.c" || { echo "no calibration source generated"; exit 1; }
# The table in a file first: grep -q stops reading at its match, and under pipefail objdump's
# broken pipe would fail the test.
objdump -t "$work/ecu_cal/ecu_demo" > "$work/symbols"
grep -q '\.mpctune_calibration.* HDCT_SYNC_CALIBRATION$' "$work/symbols" ||
  { echo "HDCT_SYNC_CALIBRATION is not in .mpctune_calibration"; grep CALIB "$work/symbols"; exit 1; }
"$work/ecu_cal/ecu_demo"
# Its A2L with the addresses from the built image: every address is the struct's (nm -S) plus
# the field's offset, every field within the struct's size.
"$work/prefix/bin/mpctune" tune "$work/shift.yaml" --set header.storage=calibration --a2l "$work/ecu.a2l" > /dev/null
"$work/prefix/bin/mpctune" a2l --elf "$work/ecu_cal/ecu_demo" --a2l "$work/ecu.a2l"
python3 "$source/tests/codegen/a2l_check.py" "$work/ecu.a2l"
read -r address size < <(nm -S "$work/ecu_cal/ecu_demo" | awk '$4 == "HDCT_SYNC_CALIBRATION" { print $1, $2 }')
checked=0
while read -r addr name offset count; do
  [ $((addr)) -eq $((16#$address + offset)) ] || { echo "$name at $addr; nm -S: 0x$address + $offset"; exit 1; }
  [ $((offset + 4 * count)) -le $((16#$size)) ] || { echo "$name beyond the struct's $((16#$size)) bytes"; exit 1; }
  checked=$((checked + 1))
done < <(awk '/\/begin CHARACTERISTIC/ { name = $3; count = 1 } /^ *(VALUE|VAL_BLK) / { addr = $2 }
              /^ *MATRIX_DIM / { count = $2 * $3 * $4 } /^ *SYMBOL_LINK / { print addr, name, $3, count }' "$work/ecu.a2l")
[ $checked -eq 6 ] || { echo "$checked characteristics checked, expected 6"; exit 1; }
echo "consumer with header.storage: calibration built and ran; its A2L's $checked addresses agree with nm -S"
# examples/study: a C++ program on the installed libraries (mpctune::study and below).
# With the build's own C++ flags: the libraries of a sanitizer build need its runtime.
cxx_flags=$(sed -n 's/^CMAKE_CXX_FLAGS:STRING=//p' "$build/CMakeCache.txt")
cmake -S "$source/examples/study" -B "$work/study" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_CXX_FLAGS="$cxx_flags" > /dev/null
cmake --build "$work/study" > "$work/build3.log" || { cat "$work/build3.log"; exit 1; }
"$work/study/study_example" "$source/examples/hdct_1to3_upshift.yaml" | tee "$work/study.out"
[ "$(grep -c '^overshoot limit .*: pass, Np ' "$work/study.out")" -ge 1 ] || { echo "the study example passed no design"; exit 1; }
# The Python module, where it was built, imports from the installed tree.
if [ -d "$work/prefix/lib/python3/dist-packages" ]; then
  PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import mpctune; r = mpctune.tune('$source/examples/hdct_1to3_upshift.yaml'); print('installed python module:', r['verdict']); assert r['verdict'] == 'pass'"
fi
