#!/usr/bin/env bash
# The paper's case in GNU Octave and scipy beside mpctune, in one run (docs/performance.md).
# Usage: bench/baselines.sh path/to/mpctune    (needs octave, octave-control, python3-scipy and
# hyperfine, which `make bench` installs)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/default/cli/mpctune}
echo "== in-process, per run of the pipeline =="
octave --no-gui --quiet bench/octave_pipeline.m 20 2>/dev/null
/usr/bin/python3 -W ignore bench/scipy_pipeline.py 200
echo "== whole chain, in-process =="
# The chain of `mpctune tune` (poles, design, weights, check, the three scenarios, verdict), per
# chain in CPU time, beside mpctune_bench's BM_TuneChain/0: some 5 to 10 s each
octave --no-gui --quiet bench/octave_chain.m 20 2>/dev/null
/usr/bin/python3 -W ignore bench/scipy_chain.py 800
echo "== whole process =="
hyperfine -N --warmup 3 --runs 30 \
  "$exe tune examples/hdct_1to3_upshift.yaml" \
  "/usr/bin/python3 -W ignore bench/scipy_pipeline.py 1" \
  "octave --no-gui --quiet bench/octave_pipeline.m 0"
