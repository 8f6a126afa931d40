#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every numeric option of every program against the hostile values of issue 32.

    hostile_numbers.py BALEKA CARTPOLE CARTPENDULUM   (any may be "-": not built)

Each subcommand's options are read from its --help (CLI11 prints each option's type: INT, UINT,
FLOAT; a list ends in "..."), so an option added later is tried without editing this file. Each
option is run as `PROGRAM [SUB] BASE --option VALUE --check-only` (`--option=VALUE` for a
value that starts with '-') (--check-only: parse and check
every option, print them as parsed, exit 0 before any solve or output) for each value below, and
the verdict must be one of:

  refused   exit 2, stderr's first line "--option: 'VALUE' ..." (the option and the value as
            typed), nothing checked on stdout;
  canonical the value is accepted as another spelling of a canonical value ("-0" of "0"): the run
            prints exactly what the canonical spelling's run prints, and exits the same.

Anything else fails the test: an exit other than 2 (134 is an abort), no option named, a value
accepted as itself, a run longer than 10 s. "1,5" is not tried on list options, where the comma
separates two items (1 and 5, both well-formed). Prints one line per verdict and the totals.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HOSTILE = ["1e309", "-1e309", "-0", "nan", "inf", "-inf", "0x10", "1.5 ", " 1.5", "", "1_5",
           "010", "1e-320", "1,5", "0x1.8p0", "true"]
# Spellings of a canonical value, which are accepted as it.
CANONICAL = {"-0": "0"}

OPTION = re.compile(r"^\s+(?:-\w,)?(--[A-Za-z0-9-]+)(?:,--[A-Za-z0-9-]+)*\s+(INT|UINT|FLOAT)(\S*)"
                    r"( \.\.\.)?")


def numeric_options(command):
    helptext = subprocess.run(command + ["--help"], capture_output=True, text=True,
                              timeout=30).stdout
    return [(m.group(1), bool(m.group(4))) for m in map(OPTION.match, helptext.splitlines()) if m]


def spelled(option, value):
    """`--option VALUE`, or `--option=VALUE` when VALUE starts with '-' (else CLI11 would read
    it as an option). Not `--option=` for '': CLI11 then takes the next argument as the value."""
    return [f"{option}={value}"] if value.startswith("-") else [option, value]


def run(command):
    start = time.monotonic()
    p = subprocess.run(command, capture_output=True, text=True, timeout=10)
    return p.returncode, p.stdout, p.stderr, time.monotonic() - start


def main():
    baleka, cartpole, cartpendulum = (sys.argv[1:] + ["-"] * 3)[:3]
    scratch = tempfile.mkdtemp(prefix="collo-hostile-")
    programs = []  # (name, command prefix)
    if baleka != "-":
        subs = ["high-drop", "low-drop", "leg-rotation", "gait", "pipeline", "accelerate",
                "decelerate", "stitch", "topspeed", "sweep", "sweep-task"]
        helptext = subprocess.run([baleka, "--help"], capture_output=True, text=True).stdout
        if re.search(r"^\s+simulate\b", helptext, re.M):
            subs.append("simulate")
        base = {"sweep": ["--out", os.path.join(scratch, "sweep-never-written")],
                "sweep-task": ["--spec", "{}"]}
        programs += [("baleka " + s, [baleka, s] + base.get(s, [])) for s in subs]
    if cartpole != "-":
        programs.append(("cartpole", [cartpole]))
    if cartpendulum != "-":
        programs.append(("cartpendulum", [cartpendulum]))

    failures, counts, options_tried = [], {"refused": 0, "canonical": 0}, 0
    start = time.monotonic()
    for name, command in programs:
        options = numeric_options(command[:2] if name.startswith("baleka") else command[:1])
        if not options:
            failures.append(f"{name}: no numeric option found in --help")
        for option, is_list in options:
            options_tried += 1
            for value in HOSTILE:
                if is_list and value == "1,5":
                    continue
                probe = f"{name} {option}={value!r}"
                code, out, err, seconds = run(command + spelled(option, value) + ["--check-only"])
                if seconds > 5:
                    failures.append(f"{probe}: took {seconds:.1f} s")
                if value in CANONICAL:
                    canon = run(command + spelled(option, CANONICAL[value]) + ["--check-only"])
                    if (code, out, err) == canon[:3]:
                        counts["canonical"] += 1
                        print(f"canonical  {probe} (exit {code}, as {CANONICAL[value]!r})")
                    else:
                        failures.append(f"{probe}: exit {code}, {out.strip()!r} {err.strip()!r}; "
                                        f"'{CANONICAL[value]}' gives exit {canon[0]}, "
                                        f"{canon[1].strip()!r} {canon[2].strip()!r}")
                    continue
                named = err.startswith(option + ": ") and f"'{value}'" in err.splitlines()[0]
                if code == 2 and named and "options checked" not in out:
                    counts["refused"] += 1
                    print(f"refused    {probe}: {err.splitlines()[0] if err else ''}")
                else:
                    failures.append(f"{probe}: exit {code} (expected 2 naming {option}); "
                                    f"stdout {out.strip()[:200]!r}, stderr {err.strip()[:300]!r}")
    total = counts["refused"] + counts["canonical"] + len(failures)
    print(f"\n{options_tried} numeric options, {total} probes in "
          f"{time.monotonic() - start:.1f} s: {counts['refused']} refused (exit 2, option named), "
          f"{counts['canonical']} accepted as the canonical spelling, {len(failures)} failures")
    for f in failures:
        print("FAIL", f)
    shutil.rmtree(scratch, ignore_errors=True)
    return 1 if failures or options_tried == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
