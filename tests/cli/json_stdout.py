#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""--json prints JSON only on stdout (issue 32): every program's --json run, stdout parsed.

    json_stdout.py BALEKA CARTPOLE CARTPENDULUM   (any may be "-": not built)

Each run must exit 0 and its whole stdout must be one JSON object (json.loads of all of it: a
progress line, a table or a plot's message before or after it fails the test); the text a run
prints without --json goes to stderr instead. The runs are small solves (N = 10 or 20, a few
seconds each; the pipeline about 15 s without the search, with its MuJoCo replay when built
with it, and the pictures of the gait's CSV).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile


def main():
    baleka, cartpole, cartpendulum = (sys.argv[1:] + ["-"] * 3)[:3]
    scratch = tempfile.mkdtemp(prefix="collo-json-")
    runs = []
    if baleka != "-":
        runs += [
            [baleka, "high-drop", "--nodes", "10", "--json"],
            [baleka, "gait", "--speed", "1.5", "--schedule", "dissertation", "--nodes", "20",
             "--json", "--out", os.path.join(scratch, "gait.csv")],  # and its plots' messages
            [baleka, "pipeline", "--speed", "1.5", "--no-search", "--nodes", "20", "--seeds", "0",
             "--cycles", "1", "--no-plots", "--no-animation", "--json",
             "--out", os.path.join(scratch, "pipeline")],
            [baleka, "sweep", "--speeds", "1.5", "--setups", "0", "--seeds", "0", "--nodes", "10",
             "--gait-nodes", "10", "--max-iter", "40", "--no-acceleration", "--parallel", "1",
             "--json", "--out", os.path.join(scratch, "sweep")],
        ]
    if cartpole != "-":
        runs.append([cartpole, "--nodes", "10", "--json",
                     "--out", os.path.join(scratch, "cartpole.csv")])
    if cartpendulum != "-":
        runs.append([cartpendulum, "--links", "1", "--nodes", "20", "--json"])
    failures = 0
    for command in runs:
        name = " ".join([os.path.basename(command[0])] + command[1:])
        p = subprocess.run(command, capture_output=True, text=True, timeout=300)
        try:
            document = json.loads(p.stdout)
            ok = p.returncode == 0 and isinstance(document, dict) and p.stdout.count("\n") == 1
        except json.JSONDecodeError as e:
            ok, document = False, str(e)
        print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {p.returncode}, stdout "
              f"{len(p.stdout.splitlines())} line(s), stderr {len(p.stderr.splitlines())} line(s)")
        if not ok:
            failures += 1
            print(f"  stdout: {p.stdout[:2000]!r}\n  stderr: {p.stderr[-2000:]!r}")
    shutil.rmtree(scratch, ignore_errors=True)
    print(f"{len(runs)} runs, {failures} failures")
    return 1 if failures or not runs else 0


if __name__ == "__main__":
    sys.exit(main())
