#!/usr/bin/env bash
# Writes docs/user_guide.md from real runs: bash docs/user_guide.sh build/ci/cli/mpctune
# With a file as second argument it writes that file instead; the test docs.user_guide_page
# does that and compares it with docs/user_guide.md.
set -euo pipefail
cd "$(dirname "$0")/.."
D=$(realpath "${1:-build/ci/cli/mpctune}")
OUT=${2:-docs/user_guide.md}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The Table 2 weights are for Np = 6, so they go too (every command checks the weights: section).
sed -e 's/prediction_horizon: 6/prediction_horizon: 5/' -e '/^weights:/,/^  R:/d' examples/paper_table2.yaml > "$tmp/paper_np5.yaml"
{
cat <<'EOF'
# User guide

A walk through the commands on the bundled examples. Every block below is real output of
the commands shown, run from the repository root (regenerate: `bash docs/user_guide.sh`).

## 1. Poles from a requirement

Start from what the shift must do. The 1→3 upshift of the paper falls from 3058 rpm to
1134.7 rpm (a 1923 rpm step); it must not overshoot by more than 15 % and must be within 50 rpm
(2.6 % of the step) after 0.4 s. At a 10 ms sample time:

```
$ mpctune poles --overshoot 0.15 --settling-time 0.4 --sample-time 0.01 --band 0.026
EOF
"$D" poles --overshoot 0.15 --settling-time 0.4 --sample-time 0.01 --band 0.026
cat <<'EOF'
```

`--rule damped_envelope` or `--rule classic` use the other settling rules (docs/theory.md §4).

## 2. Design and tune from a config

`examples/hdct_1to3_upshift.yaml` holds the same requirement with the shaft and the shift.
`mpctune design` stops at the Ackermann gain; `mpctune tune` goes on to the weights:

```
$ mpctune tune examples/hdct_1to3_upshift.yaml
EOF
"$D" tune examples/hdct_1to3_upshift.yaml
cat <<'EOF'
```

Read it from the top: the discrete plant, the poles the spec asks for, the gain that places
them, the weights the tuner found, and the check: the MPC with those weights has exactly the
requested poles, and its gain equals the Ackermann gain (`exact`). Exit code 0.

`--plot FILE.png` (or `.svg`) draws the simulated scenarios: the speed with its target, the
settling band and the spec's overshoot limit and settling time; the error around the band,
zoomed; the torque with any limit; and the disturbance with the observer's estimate, when a run
has one. The title names the config and the design. This is the figure of the command above
(`--plot docs/figures/hdct_1to3_upshift.png`, regenerated and compared byte for byte by
docs/validation.sh):

![the 1→3 upshift: speed, error around the band, torque, disturbance](figures/hdct_1to3_upshift.png)

The speeds of the report are in rpm because the config has a shift; without one they are in
the plant's output unit (rad/s for the shaft), and the report says which. The overshoot is a
fraction of the step. The gain header (`--header FILE.h`, docs/header.md) works in rad/s and
N m and says so in the comment of every symbol, with the sign of the speed error (e = w − y,
target minus measured). Its symbols start with `header.prefix`, by default the config's `name`
in upper case; `tune` refuses a prefix of more than 17 characters before it does any work,
so that every symbol stays within the 31 characters of C89:

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --set name=hdct_sync_1to3_upshift
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --set name=hdct_sync_1to3_upshift 2>&1 || echo "(exit $?)"
cat <<'EOF'
$ mpctune tune examples/hdct_1to3_upshift.yaml --set name=hdct_sync_1to3_upshift --set header.prefix=SYNC13 --header - | grep '^#define SYNC13_K'
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --set name=hdct_sync_1to3_upshift --set header.prefix=SYNC13 --header - | grep '^#define SYNC13_K'
cat <<'EOF'
```

For a calibration tool (INCA, CANape and the like), `header: {storage: calibration}` puts the
gains, the observer gain and the torque limit into one `const volatile` struct in a linker
section of its own (`header.section`), which the tool may change while the ECU runs. The header
declares it; `--header FILE.h` also writes `FILE.c`, which defines it (docs/header.md,
"Calibration storage"):

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --header hdct_sync_gains.h
$ grep -A1 '^#include' hdct_sync_gains.h
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --header "$tmp/hdct_sync_gains.h" > /dev/null
grep -A1 '^#include' "$tmp/hdct_sync_gains.h"
cat <<'EOF'
$ head -16 hdct_sync_gains.c
EOF
head -16 "$tmp/hdct_sync_gains.c"
cat <<'EOF'
```

The ECU copies the struct at the start of each shift with `mpctune_load(&params,
&HDCT_SYNC_CALIBRATION)` and runs `mpctune_start` and `mpctune_step` on the copy;
`examples/ecu` builds either way (`-DECU_CALIBRATION=ON`).

`--dcm FILE` writes the same values as a DAMOS DCM file, the format calibration tools import
to set parameters, named as the C symbols, with their units; each value reads back to the
header's literal exactly:

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --dcm -
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --dcm -
cat <<'EOF'
```

`--a2l FILE` describes the struct to the calibration tool (ASAP2 1.71): one `CHARACTERISTIC`
per parameter, named as its C symbol, with its unit (a `COMPU_METHOD`) and its limits (for the
observer gain the stable range of eq. 21). The addresses are 0 until the ECU is linked; then
`mpctune a2l` fills them in from the image's symbol table:

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --header hdct_sync_gains.h --a2l hdct_sync.a2l
$ cc -std=c99 -I runtime -o ecu ecu.c hdct_sync_gains.c runtime/mpctune_runtime.c
$ mpctune a2l --elf ecu --a2l hdct_sync.a2l
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --set header.storage=calibration --header "$tmp/hdct_sync_gains.h" --a2l "$tmp/hdct_sync.a2l" > /dev/null
printf '#include "hdct_sync_gains.h"\nint main(void) { mpctune_params p; mpctune_load(&p, &HDCT_SYNC_CALIBRATION); return p.n - 1; }\n' > "$tmp/ecu.c"
cc -std=c99 -I runtime -o "$tmp/ecu" "$tmp/ecu.c" "$tmp/hdct_sync_gains.c" runtime/mpctune_runtime.c
(cd "$tmp" && "$D" a2l --elf ecu --a2l hdct_sync.a2l)
cat <<'EOF'
$ sed -n '/begin CHARACTERISTIC/,$p' hdct_sync.a2l
EOF
sed -n '/begin CHARACTERISTIC/,$p' "$tmp/hdct_sync.a2l"
cat <<'EOF'
```

The addresses are those of this small program (`ecu.c` calls `mpctune_load`); an ECU's own
image gives its own. docs/calibration.md walks the whole way, to a parameter adjusted in the
image.

### A plant of order above 1

For a model given as A, B, C, E, the requirement still prescribes only the dominant pair. The
other poles go where the MPC's weights put them, each at least `spec.extra_pole_factor` (3 by
default) times as fast as the pair; `spec.extra_poles: plant` keeps the plant's own, and a list
fixes them (docs/config.md). The shaft behind a 5 ms torque lag, on the defaults, with
`mpc.prediction_horizon: auto` (the design lines of its report):

```
$ mpctune tune examples/torque_lag_upshift.yaml
EOF
"$D" tune examples/torque_lag_upshift.yaml | sed -n '/^chosen/,/^poles/p;/^horizon/p;/^verdict/p'
cat <<'EOF'
```

The design comes first: the gentlest that the weights realize at some horizon up to
`mpc.horizon_bound` (60 by default), since the horizon costs nothing on the ECU, which applies
only Kx and Ky. `auto` then takes the smallest horizon that realizes it. A shorter horizon
given in the config admits only faster designs, and the report says what that costs:

```
$ mpctune tune examples/torque_lag_upshift.yaml --set mpc.prediction_horizon=2
EOF
"$D" tune examples/torque_lag_upshift.yaml --set mpc.prediction_horizon=2 | sed -n '/^gentler/p;/^verdict/p'
cat <<'EOF'
```

## 3. When the horizon is too short

The same poles at a prediction horizon of 5 steps cannot be produced by any diagonal weights.
mpctune says so, shows the nearest match, and names the smallest horizon that works (here with
the paper's printed poles: `examples/paper_table2.yaml` with `prediction_horizon: 5` and
without its `weights:`, which are for 6 steps and which every command checks). The
first lines of the report, the same as for the design, are left out:

```
$ mpctune tune paper_np5.yaml
EOF
(cd "$tmp" && { "$D" tune paper_np5.yaml 2>&1 || true; } | sed -n '/^tuner/,$p'; echo "\$ echo \$?"; "$D" tune paper_np5.yaml >/dev/null 2>&1 || echo $?)
cat <<'EOF'
```

The failure also goes to standard error, so scripts see it without parsing the report.

## 4. Checking weights you already have

`mpctune verify` takes the weights in the config and checks them. The paper's Table 2 (the
report from the `mpc` line on):

```
$ mpctune verify examples/paper_table2.yaml
EOF
{ "$D" verify examples/paper_table2.yaml 2>&1 || true; } | sed -n '/^mpc  /,$p'
cat <<'EOF'
```

Exit code 5: the printed weights miss the printed poles by 0.018. docs/theory.md §9 explains
why (a misprinted third weight).

## 5. JSON for scripts

`--json FILE` writes the whole report as one JSON object (`--json -` to standard output,
which then carries only the JSON). Its main keys: `tool.version`,
`name`, `exit_code`, `verdict`, `plant.Ad` …, `spec.poles`, `ackermann.Kx`, `weights.Q`,
`weights.min_prediction_horizon`, `mpc.closed_loop_poles`, and for each simulated scenario
`simulation.scenarios[i]` its metrics and, for a run with the observer, the largest change of
the disturbance between two samples (`max_disturbance_change_Nm`) and the disturbance-error
bound (`disturbance_error_bound_Nm`, docs/theory.md §10). Complex numbers are `[re, im]`
pairs, matrices lists of rows. For example:

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --json - | python3 -c 'import json,sys; w=json.load(sys.stdin)["weights"]; print(w["status"], w["Q"])'
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --json - | python3 -c 'import json,sys; w=json.load(sys.stdin)["weights"]; print(w["status"], w["Q"])'
cat <<'EOF'
```

The same input gives the same bytes, in any locale. When the input is invalid (exit 2) nothing
is written but, with `--json`, the error as data:

```
$ mpctune design examples/hdct_1to3_upshift.yaml --set plant.inertia=-1 --json - | python3 -c 'import json,sys; print(json.dumps(json.load(sys.stdin)["error"]))'
EOF
{ "$D" design examples/hdct_1to3_upshift.yaml --set plant.inertia=-1 --json - 2>/dev/null || true; } | python3 -c 'import json,sys; print(json.dumps(json.load(sys.stdin)["error"]))'
cat <<'EOF'
```

### How outputs are written

Every output (`--json`, `--csv`, `--header`, `--plot`) looks at what its path names before it
writes anything, and never replaces what is not a regular file:

- A regular file, or nothing yet: written atomically. The content goes to a temporary file in
  the same folder, is flushed to disk, and the temporary file is renamed over the path. A file
  that is replaced keeps its permissions; a new file gets `rw-r--r--` (0644) less the umask.
- A symbolic link: followed to the file it names, and that file is replaced as above, with the
  temporary file in its folder, so the link stays a link. A dangling link creates the file it
  names.
- A device, a named pipe (FIFO) or a socket, such as `/dev/full` or `/dev/stdout`: opened and
  written into, never created, truncated or replaced. A failed write exits 6 (`/dev/full` is
  always full).
- A directory: refused with exit 6, and left as it was.
- `-`: standard output.

No output replaces an input or another output of the same run. Before any work, every output
is compared with the config (or the configs of `compare`, the image of `a2l --elf`) and with the
other outputs, by what the file is rather than how its path is written: `c.yaml`, `./c.yaml` and a
link to it are one file, and so are a dangling link and the file it would create. A clash exits 2
naming both options, and nothing is written:

```
$ mpctune tune c.yaml --csv ./c.yaml
EOF
cp examples/hdct_1to3_upshift.yaml "$tmp/c.yaml"
(cd "$tmp" && "$D" tune c.yaml --csv ./c.yaml 2>&1 || true)
cat <<'EOF'
```

With `header.storage: calibration`, the `FILE.c` beside `--header FILE.h` is one of the outputs.
A character device such as `/dev/null` is written into, never replaced, so it may take several
outputs. `a2l --a2l FILE` is the one option that rewrites its own input, on purpose.

SIGINT, SIGTERM, SIGHUP or SIGPIPE during a run (Ctrl-C on a long sweep, say) removes the
temporary files of the writes in progress and leaves every earlier output as it was; the
program then ends by the same signal, so a shell loop sees it (exit status 130 for Ctrl-C).

When a write fails, on a full file system say, the command exits 6, the file that was there
before is left as it was, and no temporary file is left behind. A figure is drawn into a
temporary file first (next to the file it replaces, or in `$TMPDIR`, else `/tmp`, when it goes
to a device or a pipe) and then renamed or copied there by the same rules; PLplot does not
report a failed write, so a figure that does not end as an SVG or PNG must is such a failure.

## 6. Trying a variant, and sweeping a region

`--set KEY=VALUE` gives any config key a value for one run, without editing the file. KEY is the
key's path (`spec.overshoot`, `plant.inertia`, `tuner.backend`, `plant.A[0][1]` for a list
element, with a whole-number index within the list); the value is one YAML value, read and
checked as if the file held it (a second YAML document after `---` is refused), and a mistake is
reported at `--set`:

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.2
EOF
"$D" tune examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.2 2>&1 | sed -n '/^spec/p;/^verdict/p'
echo '$ mpctune tune examples/hdct_1to3_upshift.yaml --set spec.overshot=0.2'
"$D" tune examples/hdct_1to3_upshift.yaml --set spec.overshot=0.2 2>&1 || true
cat <<'EOF'
```

`mpctune sweep` runs the whole chain of `tune` (design, weights, closed loop, verdict) at every
point of a grid: each `--set KEY=START:STOP:COUNT` sweeps a key over COUNT evenly spaced values
(rounded to 12 significant digits), and a plain `--set KEY=VALUE` holds one fixed. A value with
a colon outside brackets and quotes is a range: START and STOP are decimal numbers and COUNT a
whole number as the config reads one (`6` or `+6`, not `6.0`, `1e1` or `06`); a range with a part
missing or extra is exit 2 naming its key. A key swept twice, or swept and also set (`plant`
and `plant.inertia` count as one key), is exit 2 naming it. The points
run on every core, or on N threads with `--jobs N` (a whole number from 1 to 1024; anything
else, such as 0, -1 or a word, is exit 2), and the rows come in grid order, the last key fastest, as they
are done; memory stays flat in the grid size. A grid has at most 1 000 000 points (some 8
minutes on 2 cores), and a map for `--plot` at most 10 000 cells (the values of the first two
keys); more is exit 2 before any work. A point that fails is a row with its exit code
and reason, and the sweep exits 0 whatever its points' verdicts. The rows go to standard output
as CSV, or to `--csv FILE` and `--json FILE`; a progress line goes to standard error when it is
a terminal (`--quiet` turns it off). `--plot FILE.png` (or `.svg`) draws the feasibility map over
the first two keys: a blue dot for a pass, labelled with its Np, an orange cross for a failure,
labelled with its exit code and, for exit 3, the Np that would reach the gain.

`tune`, `verify` and `sim` take `--jobs N` as well: the Monte Carlo samples and the corners of a
`robustness:` section (docs/robustness.md) run on every core, or on N threads. Each run draws its
plant from the seed and its own number alone and the results are kept in run order, so the
report, the JSON and the verdict are the same bytes whatever N is.

```
$ mpctune sweep examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.1:0.3:3 --set spec.settling_time_s=0.3:0.5:3 | cut -d, -f1-9
EOF
"$D" sweep examples/hdct_1to3_upshift.yaml --set spec.overshoot=0.1:0.3:3 --set spec.settling_time_s=0.3:0.5:3 | cut -d, -f1-9
cat <<'EOF'
```

The last column, `reason` (cut here), says why a point failed: for exit 3, that no weights
reproduce the gain at Np = 6, and `min_prediction_horizon` is the smallest horizon at which they
would; for exit 5, what the closed loop missed.

docs/studies.md sweeps a wider region (examples/sweep_region.yaml) and shows its feasibility map.

### Comparing designs side by side

`mpctune compare A.yaml B.yaml …` runs `tune` on two or more configs (one of them may be `-`,
standard input) and puts them side by side: one row per config with its requested poles,
horizons, the nominal run's overshoot, settling time and peak torque, the verdict, and the
weights R and Q (last, as Q is as long as the horizon). `--csv FILE` and `--json FILE` write
the same rows, with the values the JSON report of `tune` has for the same config, and
`--plot FILE.png` (or `.svg`) overlays the nominal runs in one figure, one colour per config,
each against its own target, band and spec limits: a line the configs share is drawn once, in
black or grey, one that differs in each config's colour. The exit code is the worst config's
(the largest); a config that is invalid stops the command with its error (exit 2) before
anything is written but, with `--json`, the error as data.

```
$ mpctune compare examples/hdct_1to3_upshift.yaml examples/paper_table2.yaml examples/two_inertia_upshift.yaml --plot compare.png
EOF
"$D" compare examples/hdct_1to3_upshift.yaml examples/paper_table2.yaml examples/two_inertia_upshift.yaml --plot "$tmp/compare.png"
cat <<'EOF'
```

![three designs compared](figures/compare.png)

The figure is the one of docs/validation.md, which says what it shows.

## 7. From Python

`import mpctune` (built by `make test`, or alone with `cmake --build --preset default --target
mpctune_python` into `build/default/python`, which then goes on `PYTHONPATH`; the package of
`make package` puts it where Debian's `python3` looks, `/usr/lib/python3/dist-packages`, and
`cmake --install` into `PREFIX/lib/python3/dist-packages`) runs the same
studies in-process: `load_config` takes a path or a dict, with `set=` as `--set`; `design`,
`tune`, `verify` and `simulate` return the JSON report of the command as a dict, with the
simulated traces as numpy arrays under `traces`; invalid input raises `mpctune.Error`, which
carries the program's message and its `kind`, `field`, `value`, `expected`, `file` and `line`.
`examples/python/tune_paper.py` tunes the paper's shift and plots it with matplotlib.

```
$ python3
>>> import mpctune
>>> r = mpctune.tune("examples/hdct_1to3_upshift.yaml", header=True)
EOF
PYTHONPATH="$(dirname "$D")/../python" /usr/bin/python3 - <<'PY'
import mpctune
r = mpctune.tune("examples/hdct_1to3_upshift.yaml", header=True)
print('>>> r["verdict"], r["mpc"]["Kx"], r["traces"]["nominal"]["output"][:3]')
print((r["verdict"], r["mpc"]["Kx"], r["traces"]["nominal"]["output"][:3]))
print('>>> r["header_text"].splitlines()[0]')
print(repr(r["header_text"].splitlines()[0]))
print('>>> mpctune.tune(mpctune.load_config("examples/hdct_1to3_upshift.yaml", set={"plant.inertia": -1}))')
try:
    mpctune.tune(mpctune.load_config("examples/hdct_1to3_upshift.yaml", set={"plant.inertia": -1}))
except mpctune.Error as e:
    print("mpctune.Error:", e)
    print(">>> e.field, e.value, e.file")
    print((e.field, e.value, e.file))
PY
cat <<'EOF'
```

## 8. A report for review

`--report FILE.html` on `tune`, `verify` and `sim` writes one page a reviewer can open in any
browser, or archive with the gains: the verdict with its reason, the design chain (the lines of
the readable report: spec, poles, gains, weights, checks), the figure of `--plot` drawn in as
SVG, a table of the scenarios (each measured against the spec; the verdict judges the nominal
one), and the config's text with any `--set` values. It needs nothing else: the style is in the
page, nothing is fetched, and there is no script. It is written like every other output
(atomically; nothing on invalid input), also when the verdict is a failure, so the page says
why. The same config gives the same bytes.

```
$ mpctune tune examples/hdct_1to3_upshift.yaml --report hdct_1to3_upshift.html --quiet; echo $?
EOF
(cd "$tmp" && "$D" tune "$OLDPWD/examples/hdct_1to3_upshift.yaml" --report hdct_1to3_upshift.html --quiet; echo $?)
echo '$ grep -o "<h2>[^<]*</h2>" hdct_1to3_upshift.html'
grep -o "<h2>[^<]*</h2>" "$tmp/hdct_1to3_upshift.html"
cat <<'EOF'
```

In Chromium it looks like this (the screenshot is made by `bash docs/report_screenshot.sh`; a
browser's rendering depends on its version and fonts, so this picture is not compared byte for
byte like the figures):

![the report of the paper's upshift in Chromium](screenshots/hdct_1to3_upshift_report.png)
EOF
} > "$OUT"
