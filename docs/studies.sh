#!/usr/bin/env bash
# Writes docs/studies.md and docs/figures/studies/sweep_region.png from real runs:
#   bash docs/studies.sh build/ci/cli/mpctune
# With a folder as second argument it writes OUT/studies.md and OUT/figures/studies/*.png
# instead; the test docs.studies_page does that and compares both with the committed ones.
# (The figure lives in its own folder: docs.validation_page compares every docs/figures/*.png
# with what docs/validation.sh draws.) Needs python3.
set -euo pipefail
cd "$(dirname "$0")/.."
D=$(realpath "${1:-build/ci/cli/mpctune}")
OUT=$(realpath -m "${2:-docs}")
mkdir -p "$OUT/figures/studies"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/examples"
cp examples/four_shift_schedule.yaml examples/sweep_region.yaml examples/robustness_study.yaml "$tmp/examples/"
cd "$tmp"
{
cat <<'MD'
# Calibration studies: schedules, sweeps, robustness

One design is one operating point. A calibration covers many: every shift of the gearbox, a
region of specs to choose from, and the plants the shaft may really be. Three configs in
`examples/` show the three studies mpctune runs. Every block below is real output of the
command shown, run from the repository root (regenerate: `bash docs/studies.sh`).

## 1. A gain schedule over four shifts

`examples/four_shift_schedule.yaml` holds the paper's 1→3 upshift at its top level and a
`schedule:` list of four points: the upshift itself, the 3→5 upshift and the two downshifts
back. Each point overrides only what differs at its shift (speeds, ratios, the motor-side
inertia, a tighter overshoot on the downshifts) and is designed, tuned and verified on its
own; `prediction_horizon: auto` finds each point's horizon. The report is one row per point,
its nominal run:

```
$ mpctune tune examples/four_shift_schedule.yaml
MD
"$D" tune examples/four_shift_schedule.yaml
cat <<'MD'
```

The run's verdict and exit code are the worst point's. The JSON report has a `schedule` list,
one entry per point with the keys of a single design's report (`verdict`, `plant`, `shift`,
`weights`, `mpc` with `Kx` and `Ky`, `simulation`, ...); a few of its fields:

```
$ mpctune tune examples/four_shift_schedule.yaml --json - | python3 -c 'import json, sys; [print(p["name"], p["verdict"], "J", p["plant"]["inertia"], "step_rpm %.1f" % p["shift"]["step_rpm"], "Np", p["mpc"]["prediction_horizon"], "Kx", p["mpc"]["Kx"], "Ky", p["mpc"]["Ky"]) for p in json.load(sys.stdin)["schedule"]]'
MD
"$D" tune examples/four_shift_schedule.yaml --json - | python3 -c 'import json, sys; [print(p["name"], p["verdict"], "J", p["plant"]["inertia"], "step_rpm %.1f" % p["shift"]["step_rpm"], "Np", p["mpc"]["prediction_horizon"], "Kx", p["mpc"]["Kx"], "Ky", p["mpc"]["Ky"]) for p in json.load(sys.stdin)["schedule"]]'
cat <<'MD'
```

`--header` writes one header for the whole schedule: the gains as tables with one row per
point (`FOUR_SHIFT_KX_TABLE`, `FOUR_SHIFT_KY_TABLE`, the discrete plant and the observer gain
of each point), and a macro for each point's row, named after the point, so the ECU's shift
logic picks a row by name (docs/header.md, "Schedules"). It is written only when every point
passes:

```
$ mpctune tune examples/four_shift_schedule.yaml --header four_shift.h --quiet && grep '^#define FOUR_SHIFT_POINT' four_shift.h
MD
"$D" tune examples/four_shift_schedule.yaml --header four_shift.h --quiet && grep '^#define FOUR_SHIFT_POINT' four_shift.h
cat <<'MD'
```

## 2. Sweeping a region of specs

Before a spec is fixed, the question is which specs this shaft can meet at all.
`examples/sweep_region.yaml` is the same 1→3 upshift on the default `closed_loop` settling
rule, with the horizon found per point and the motor's torque limited to 10 N m, the limit the
design must live with. `mpctune sweep` runs the whole chain of `tune` at every point of a grid
(docs/user_guide.md §6); here 8 overshoots by 12 settling times:

```
$ mpctune sweep examples/sweep_region.yaml --set spec.overshoot=0:0.28:8 --set spec.settling_time_s=0.1:1.2:12 --csv region.csv --plot region.png
MD
"$D" sweep examples/sweep_region.yaml --set spec.overshoot=0:0.28:8 --set spec.settling_time_s=0.1:1.2:12 --csv region.csv --plot region.png
cp region.png "$OUT/figures/studies/sweep_region.png"
cat <<'MD'
```

The CSV has one row per point in grid order, the last key fastest. Its first rows are the
column of overshoot 0, a critically damped shift (the last column, `reason`, is cut here):

```
$ head -13 region.csv | cut -d, -f1-9
MD
head -13 region.csv | cut -d, -f1-9
cat <<'MD'
```

`prediction_horizon` is the horizon each passing point needs; `overshoot`, `settling_time_s`
and `peak_torque_Nm` are its nominal run's. A failed point keeps its exit code and the reason,
here for the column of overshoot 0.04:

```
$ awk -F, '$1 == "0.04" && $3 == "fail"' region.csv | cut -d, -f1,2,4,10-
MD
awk -F, '$1 == "0.04" && $3 == "fail"' region.csv | cut -d, -f1,2,4,10-
cat <<'MD'
```

The points by verdict and exit code (3: infeasible, no controller of this form meets the
request; 5 would be a design whose simulated run missed the spec; 2 an invalid value):

```
$ tail -n +2 region.csv | cut -d, -f3,4 | sort | uniq -c
MD
tail -n +2 region.csv | cut -d, -f3,4 | sort | uniq -c
cat <<'MD'
```

`--plot` draws the same rows as a feasibility map over the first two keys: a blue dot for a
pass, labelled with its horizon, an orange cross for a failure, labelled with its exit code.

![feasibility map of examples/sweep_region.yaml](figures/studies/sweep_region.png)

What the map says: with 10 N m the shift cannot settle in the shortest times at any overshoot
(the bottom rows are refused with exit 3, and the reason gives the fewest samples the loop
needs); above that every overshoot from 0.04 up passes at a horizon of 2; a shift with no
overshoot at all needs a much longer settling time and a horizon of about 20. A region to
calibrate in is where the dots are, with some distance to the crosses.

## 3. Robustness

The third study asks whether the design holds beyond the nominal plant. The `robustness:`
section of `examples/robustness_study.yaml` runs the nominal step on 200 plants drawn around the
nominal inertia and damping, with measurement noise, and on the corners of that box, and
reports the stability margins of the nominal loop. docs/robustness.md shows that study in
full: the report, the JSON, the seeds, a computation delay and `require: true`. Its summary
line:

```
$ mpctune tune examples/robustness_study.yaml | grep '^robustness'
MD
"$D" tune examples/robustness_study.yaml | grep '^robustness'
cat <<'MD'
```
MD
} > "$OUT/studies.md"
