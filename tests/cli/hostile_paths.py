#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every path option of every program against hostile paths (issue 32).

    hostile_paths.py BALEKA CARTPOLE CARTPENDULUM   (any may be "-": not built)

The path options (--out, --write-model, --commands, --plan, --gains, --tasks) are read from each
subcommand's --help. Each is run as `PROGRAM [SUB] BASE --option PATH --check-only` with each
path below, and must exit 2 with the option named on stderr, within 10 s (a FIFO that is opened
for reading or writing would block: a hang fails the test). --check-only ends before any output,
so a lost check cannot write over /dev/null. Prints one line per probe and the totals.

  ''                      empty
  /dev/null               a character device
  FIFO                    a FIFO (made here)
  LINK-TO-FIFO            a symbolic link to it
  LOOP                    a symbolic link to itself
  LONG                    a name of 300 bytes in an existing directory
  UNDER-A-FILE            FILE/x, under a regular file
  DIRECTORY               an existing directory (file options and input files only)
  FILE                    an existing regular file (directory options only)
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

PATH_OPTION = re.compile(r"^\s+(--(?:out|write-model|commands|plan|gains|tasks))(?=[\s,])")
INPUTS = {"--commands", "--plan", "--gains", "--tasks"}
# The subcommands whose --out is a directory.
DIRECTORY_OUT = {"pipeline", "accelerate", "decelerate", "stitch", "sweep", "simulate"}


def main():
    baleka, cartpole, cartpendulum = (sys.argv[1:] + ["-"] * 3)[:3]
    scratch = tempfile.mkdtemp(prefix="collo-paths-")
    fifo = os.path.join(scratch, "fifo")
    os.mkfifo(fifo)
    link = os.path.join(scratch, "link-to-fifo")
    os.symlink(fifo, link)
    loop = os.path.join(scratch, "loop")
    os.symlink(loop, loop)
    regular = os.path.join(scratch, "file.txt")
    with open(regular, "w") as f:
        f.write("not a directory\n")
    commands = os.path.join(scratch, "commands.csv")  # a regular file for simulate's base
    with open(commands, "w") as f:
        f.write("t\n")
    paths = {"''": "", "/dev/null": "/dev/null", "FIFO": fifo, "LINK-TO-FIFO": link,
             "LOOP": loop, "LONG": os.path.join(scratch, "a" * 300),
             "UNDER-A-FILE": os.path.join(regular, "x")}

    programs = []  # (name, command prefix)
    if baleka != "-":
        subs = ["high-drop", "low-drop", "leg-rotation", "gait", "pipeline", "accelerate",
                "decelerate", "stitch", "topspeed", "sweep"]
        helptext = subprocess.run([baleka, "--help"], capture_output=True, text=True).stdout
        if re.search(r"^\s+simulate\b", helptext, re.M):
            subs.append("simulate")
        base = {"sweep": ["--out", os.path.join(scratch, "sweep-never-written")],
                "simulate": ["--commands", commands, "--out",
                             os.path.join(scratch, "simulate-never-written")]}
        programs += [(s, [baleka, s] + base.get(s, [])) for s in subs]
    if cartpole != "-":
        programs.append(("cartpole", [cartpole]))
    if cartpendulum != "-":
        programs.append(("cartpendulum", [cartpendulum]))

    failures, refused, options_tried = [], 0, 0
    start = time.monotonic()
    for name, command in programs:
        program = command[:1] if name in ("cartpole", "cartpendulum") else command[:2]
        helptext = subprocess.run(program + ["--help"], capture_output=True, text=True,
                                  timeout=30).stdout
        options = [m.group(1) for m in map(PATH_OPTION.match, helptext.splitlines()) if m]
        for option in options:
            options_tried += 1
            probes = dict(paths)
            if option in INPUTS or (option in ("--out", "--write-model")
                                    and not (option == "--out" and name in DIRECTORY_OUT)):
                probes["DIRECTORY"] = scratch
            else:
                probes["FILE"] = regular
            extra = ["--controller", "lqr"] if option == "--gains" else []
            for label, path in probes.items():
                # The option replaces the base's (simulate's --commands, the sweep's --out).
                cmd = list(command)
                if option in cmd:
                    del cmd[cmd.index(option):cmd.index(option) + 2]
                cmd += extra + [option, path, "--check-only"]
                probe = f"{name} {option} {label}"
                try:
                    p = subprocess.run(cmd, capture_output=True, text=True, timeout=10)
                except subprocess.TimeoutExpired:
                    failures.append(f"{probe}: no answer in 10 s (a hang)")
                    continue
                if p.returncode == 2 and option in p.stderr and "options checked" not in p.stdout:
                    refused += 1
                    print(f"refused  {probe}: {p.stderr.splitlines()[0][:160]}")
                else:
                    failures.append(f"{probe}: exit {p.returncode} (expected 2 naming {option}); "
                                    f"stdout {p.stdout.strip()[:200]!r}, "
                                    f"stderr {p.stderr.strip()[:300]!r}")
    print(f"\n{options_tried} path options, {refused + len(failures)} probes in "
          f"{time.monotonic() - start:.1f} s: {refused} refused (exit 2, option named), "
          f"{len(failures)} failures")
    for f in failures:
        print("FAIL", f)
    shutil.rmtree(scratch, ignore_errors=True)
    return 1 if failures or options_tried == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
