#!/usr/bin/env python3
"""Replaces the README's block of `mpctune tune examples/hdct_1to3_upshift.yaml` output with a
real run: python3 docs/readme_output.py build/ci/cli/mpctune (Cli.ReadmeShowsTheRealOutput
checks that the block is what the command prints)."""
import subprocess
import sys

exe = sys.argv[1] if len(sys.argv) > 1 else "build/ci/cli/mpctune"
prompt = "$ mpctune tune examples/hdct_1to3_upshift.yaml\n"
out = subprocess.run([exe, "tune", "examples/hdct_1to3_upshift.yaml"], capture_output=True, text=True, check=True).stdout
readme = open("README.md", encoding="utf-8").read()
begin = readme.index(prompt) + len(prompt)
end = readme.index("```", begin)
open("README.md", "w", encoding="utf-8").write(readme[:begin] + out + readme[end:])
