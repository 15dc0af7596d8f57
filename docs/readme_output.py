#!/usr/bin/env python3
"""Replaces the README's blocks of `mpctune tune examples/hdct_1to3_upshift.yaml` output (the
paper's design, and the default rule's beside it) with real runs:
python3 docs/readme_output.py build/ci/cli/mpctune (Cli.ReadmeShowsTheRealOutput checks that
each block is what the command prints)."""
import subprocess
import sys

exe = sys.argv[1] if len(sys.argv) > 1 else "build/ci/cli/mpctune"
RUNS = [
    ["tune", "examples/hdct_1to3_upshift.yaml"],
    ["tune", "examples/hdct_1to3_upshift.yaml", "--set", "spec.settling_rule=closed_loop",
     "--set", "mpc.prediction_horizon=auto"],
]
readme = open("README.md", encoding="utf-8").read()
for args in RUNS:
    prompt = "$ mpctune " + " ".join(args) + "\n"
    out = subprocess.run([exe] + args, capture_output=True, text=True, check=True).stdout
    begin = readme.index(prompt) + len(prompt)
    end = readme.index("```", begin)
    readme = readme[:begin] + out + readme[end:]
open("README.md", "w", encoding="utf-8").write(readme)
