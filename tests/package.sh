#!/usr/bin/env bash
# Builds the Debian package from this build (cpack), unpacks it into a temporary root, and runs
# the unpacked mpctune on an example: tune with a header and a figure (the modules are found
# beside the program), and the Python module from the unpacked tree.
# Usage: package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1"); source=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work/out" > "$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/out/mpctune_*.deb)
dpkg-deb --info "$deb" | grep -E '^ (Package|Version|Depends):'
dpkg-deb -x "$deb" "$work/root"
for f in usr/bin/mpctune usr/share/man/man1/mpctune.1 usr/share/bash-completion/completions/mpctune \
         usr/share/mpctune/runtime/mpctune_runtime.c usr/include/mpctune/study/study.hpp; do
  [ -e "$work/root/$f" ] || { echo "FAIL: the package lacks /$f"; dpkg-deb -c "$deb"; exit 1; }
done
ls "$work"/root/usr/lib*/mpctune/libmpctune_plot.so > /dev/null
ls "$work"/root/usr/lib*/cmake/mpctune/mpctuneConfig.cmake > /dev/null
cd "$source"
# Away from the build tree, so that the modules can only come from the unpacked one.
mv "$build/lib" "$build/lib.away"
trap 'mv "$build/lib.away" "$build/lib" 2>/dev/null; rm -rf "$work"' EXIT
"$work/root/usr/bin/mpctune" tune examples/hdct_1to3_upshift.yaml --header "$work/gains.h" --plot "$work/shift.png" \
  --set tuner.backend=ipopt --set tuner.objective=residual | tail -1
cmp "$work/gains.h" tests/golden/hdct_1to3_upshift.h > /dev/null || echo "(the residual objective gives other weights: expected)"
[ -s "$work/shift.png" ] || { echo "FAIL: no figure from the unpacked plot module"; exit 1; }
"$work/root/usr/bin/mpctune" tune examples/hdct_1to3_upshift.yaml --header "$work/gains.h" > /dev/null
cmp "$work/gains.h" tests/golden/hdct_1to3_upshift.h
if [ -d "$work/root/usr/lib/python3/dist-packages" ]; then
  PYTHONPATH="$work/root/usr/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import mpctune; print('python module from the package:', mpctune.tune('examples/hdct_1to3_upshift.yaml')['verdict'])"
fi
echo "ok   the package installs a working mpctune"
