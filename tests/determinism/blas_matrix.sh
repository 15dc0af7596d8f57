#!/usr/bin/env bash
# The same bytes on every BLAS: tunes every example and every config of tests/determinism
# under Debian's reference BLAS and under OpenBLAS with two kernels and one and two threads
# (chosen per process by LD_LIBRARY_PATH and OPENBLAS_CORETYPE), and with both tuner
# backends, and compares the headers and the JSON reports' weights and gains byte for byte.
#   bash tests/determinism/blas_matrix.sh EXE SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
lib=/usr/lib/$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)
module=$(dirname "$exe")/../lib/libmpctune_ipopt.so
for d in "$lib/blas" "$lib/lapack" "$lib/openblas-pthread"; do
  [ -d "$d" ] || { echo "missing $d: make test installs libblas3, liblapack3 and libopenblas0-pthread"; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# name|environment
setups=(
  "reference|LD_LIBRARY_PATH=$lib/blas:$lib/lapack"
  "openblas-haswell-1|LD_LIBRARY_PATH=$lib/openblas-pthread OPENBLAS_CORETYPE=Haswell OPENBLAS_NUM_THREADS=1"
  "openblas-haswell-2|LD_LIBRARY_PATH=$lib/openblas-pthread OPENBLAS_CORETYPE=Haswell OPENBLAS_NUM_THREADS=2"
  "openblas-prescott-1|LD_LIBRARY_PATH=$lib/openblas-pthread OPENBLAS_CORETYPE=Prescott OPENBLAS_NUM_THREADS=1"
  "openblas-prescott-2|LD_LIBRARY_PATH=$lib/openblas-pthread OPENBLAS_CORETYPE=Prescott OPENBLAS_NUM_THREADS=2"
)

# Each set-up must really load its BLAS into the Ipopt module.
for s in "${setups[@]}"; do
  name=${s%%|*}
  blas=$(env ${s#*|} ldd "$module" | awk '/libblas/ {print $3}')
  case $name in
    reference) want=$lib/blas/ ;;
    *) want=$lib/openblas-pthread/ ;;
  esac
  [[ $blas == "$want"* ]] || { echo "$name: the Ipopt module loads $blas, expected $want"; exit 1; }
done

# The weights, gains and outcome of a JSON report, one per line (what must not change).
fields() {
  python3 -c 'import json,sys
j = json.load(open(sys.argv[1]))
w, m = j.get("weights") or {}, j.get("mpc") or {}
for k in ("exit_code", "verdict"): print(k, json.dumps(j.get(k)))
for k in ("Q", "R", "residual", "centred", "forced_zero", "floor_zero"): print("weights." + k, json.dumps(w.get(k)))
for k in ("Kx", "Ky", "closed_loop_poles"): print("mpc." + k, json.dumps(m.get(k)))' "$1"
}

failures=0
configs=("$src"/examples/*.yaml "$src"/tests/determinism/*.yaml)
for config in "${configs[@]}"; do
  base=$(basename "$config" .yaml)
  # The config as it is, and with the other backend.
  if grep -q "backend: ipopt" "$config"; then other=nlopt; else other=ipopt; fi
  if grep -q "^tuner:" "$config"; then
    sed "s/backend: [a-z]*/backend: $other/" "$config" > "$tmp/$base.other.yaml"
  else
    { cat "$config"; echo "tuner: {backend: $other}"; } > "$tmp/$base.other.yaml"
  fi
  first=""
  for variant in "$config" "$tmp/$base.other.yaml"; do
    for s in "${setups[@]}"; do
      name=${s%%|*}
      out=$tmp/$base.$(basename "$variant" .yaml).$name
      set +e
      env ${s#*|} timeout 120 "$exe" tune "$variant" --header "$out.h" --json "$out.json" > /dev/null 2>&1
      code=$?
      set -e
      [ -f "$out.json" ] || { echo "FAIL $base ($name): no JSON report (exit $code)"; failures=$((failures + 1)); continue; }
      fields "$out.json" > "$out.fields"
      [ -f "$out.h" ] || echo "(no header: exit $code)" > "$out.h"
      # Across backends the config file differs, and so do the banner's lines that name it.
      sed '/regenerate with: /d; /^ \* config /d' "$out.h" > "$out.body"
      if [ -z "$first" ]; then
        first=$out
        echo "$base: exit $code under $name with $(grep -q 'backend: ipopt' "$variant" && echo ipopt || echo nlopt)"
        continue
      fi
      same_file=$([ "$variant" = "$config" ] && echo h || echo body)
      if [ "$same_file" = h ] && ! cmp -s "$first.h" "$out.h"; then same_file=differs; fi
      if [ "$same_file" = body ] && ! cmp -s "$first.body" "$out.body"; then same_file=differs; fi
      if [ "$same_file" = differs ] || ! cmp -s "$first.fields" "$out.fields"; then
        echo "FAIL $base: $(basename "$variant") under $name differs from $(basename "$first")"
        diff "$first.body" "$out.body" | head -n 6 || true
        diff "$first.fields" "$out.fields" | head -n 6 || true
        failures=$((failures + 1))
      fi
    done
  done
done
echo "${#configs[@]} configs x 2 backends x ${#setups[@]} BLAS set-ups: $failures differences"
[ "$failures" -eq 0 ]
