#!/usr/bin/env bash
# Writes docs/robustness.md from real runs: bash docs/robustness.sh build/ci/cli/mpctune
# With a file as second argument it writes that file instead; the test docs.robustness_page
# does that and compares it with docs/robustness.md. Needs python3.
set -euo pipefail
cd "$(dirname "$0")/.."
D=$(realpath "${1:-build/ci/cli/mpctune}")
OUT=$(realpath -m "${2:-docs/robustness.md}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp examples/robustness_study.yaml "$tmp/"
cd "$tmp"
{
cat <<'MD'
# Robustness: beyond the nominal plant

A design that holds only at the nominal inertia is not yet a design. The `robustness:` section
(docs/config.md) makes `tune`, `verify` and `sim` run the nominal step again on other plants and
controllers, and report the stability margins of the nominal loop; docs/design.md §2.12 defines
every number. Every block below is real output of the command shown (regenerate:
`bash docs/robustness.sh`), on `examples/robustness_study.yaml`: the paper's 1→3 upshift, with
J within ±2 %, b within ±50 % and 0.5 rad/s of speed-sensor noise, 200 samples and the corners.

## 1. The report

```
$ mpctune tune robustness_study.yaml | sed -n '/^robustness/,/^margins/p'
MD
"$D" tune robustness_study.yaml | sed -n '/^robustness/,/^margins/p'
cat <<'MD'
```

* 189 of the 200 samples meet the spec (the nominal run's: overshoot at most 0.155, settled
  within 50 rpm by 0.41 s); the corners are the box's four vertices.
* The percentiles are by nearest rank: the 95th of 200 is the 190th smallest.
* The inertia line is the headroom of this design: it holds down to −90 % (a lighter shaft only
  settles faster) but only about +2.3 % up, because the nominal overshoot already lies close
  to the allowed 0.155. That search runs without noise.
* The margins are those of the loop broken at the plant input, L(z) = Kx (zI − Ã)⁻¹ B̃, the
  observer off: tests/reference/margin_reference.inc holds Octave's `margin` on the same loop.
  The gain margin is measured at the Nyquist frequency π/T, where L is real; the delay margin
  of 38 ms is almost four samples.

## 2. The JSON

```
$ mpctune tune robustness_study.yaml --json - | python3 -c 'import json, sys; [print(f"{k}: {json.dumps(v)}") for k, v in json.load(sys.stdin)["robustness"].items()]'
MD
"$D" tune robustness_study.yaml --json - | python3 -c 'import json, sys; [print(f"{k}: {json.dumps(v)}") for k, v in json.load(sys.stdin)["robustness"].items()]'
cat <<'MD'
```

A margin whose crossing does not exist (an infinite margin) is `null`, never `Infinity`, and so
is a worst settling time when a run did not settle (`unsettled` counts those runs).

## 3. Reproducible by seed

Each run's inertia, damping and noise follow from the seed and the run's index alone (mt19937
seeded by `std::seed_seq{seed, index}`, both specified exactly by the C++ standard, and mapped
to [0, 1) by hand), so the same config draws the same plants on every standard library, two
runs give the same bytes, also on different numbers of threads (`--jobs N`, by default every
core: the runs are kept in their order), and the first 10 samples of a study of 200 are a study
of 10 (tests/unit/robustness_test.cpp checks the last three):

```
$ for jobs in 1 3; do mpctune tune robustness_study.yaml --jobs $jobs --json - | sha256sum | cut -c1-16; done
MD
"$D" tune robustness_study.yaml --jobs 1 --json - | sha256sum | cut -c1-16
"$D" tune robustness_study.yaml --jobs 3 --json - | sha256sum | cut -c1-16
echo '$ mpctune tune robustness_study.yaml --set robustness.seed=2 | grep "^robustness"'
"$D" tune robustness_study.yaml --set robustness.seed=2 | grep "^robustness"
cat <<'MD'
```

## 4. A computation delay

With `delay_samples: 1` the torque computed at sample k is applied at k + 1, as on an ECU that
computes the step within the sample. One sample (10 ms) is well inside the 38 ms delay margin,
so the loop stays stable, but the overshoot grows past the spec on every plant:

```
$ mpctune tune robustness_study.yaml --set robustness.delay_samples=1 | sed -n '/^robustness/,/^margins/p'
MD
"$D" tune robustness_study.yaml --set robustness.delay_samples=1 | sed -n '/^robustness/,/^margins/p'
cat <<'MD'
```

## 5. Requiring it

`require: true` turns the study into part of the verdict of `tune` and `verify`: a run that
misses the spec fails the design (exit 5) and no header is written.

```
$ mpctune tune robustness_study.yaml --set robustness.require=true --header hdct_sync_gains.h --quiet; echo "exit $?"; ls
MD
"$D" tune robustness_study.yaml --set robustness.require=true --header hdct_sync_gains.h --quiet 2>&1 && echo "exit 0" || echo "exit $?"
ls
cat <<'MD'
```

## 6. The same spec on the closed-loop rule

This example keeps the paper's formula design (`settling_rule: envelope`), whose nominal
overshoot sits just under the allowed 0.155, so the study has something to find. On the
default rule, `closed_loop`, the same spec gets a design whose predicted step meets the spec
with no tolerance and the least peak torque at this N_p = 6. The least torque is found where the
overshoot allowance is spent (a predicted 14.84 %, 35.81 N m, against the paper's 36.53 N m), so
the box of J and b still passes, but the same one-sample delay now pushes every sample over the
spec. A gentle design is one with no slack left; `spec.margin` keeps some (0.2 keeps 20 % of each
requirement, and 15 of the 200 delayed samples then pass), and a delay the loop must survive
belongs in the spec of the design, not only in a study after it:

```
$ mpctune tune robustness_study.yaml --set spec.settling_rule=closed_loop | grep -A1 '^robustness'
MD
"$D" tune robustness_study.yaml --set spec.settling_rule=closed_loop | grep -A1 '^robustness'
cat <<'MD'
$ mpctune tune robustness_study.yaml --set spec.settling_rule=closed_loop --set robustness.delay_samples=1 | grep '^robustness'
MD
"$D" tune robustness_study.yaml --set spec.settling_rule=closed_loop --set robustness.delay_samples=1 | grep '^robustness'
cat <<'MD'
```
MD
} > "$OUT"
