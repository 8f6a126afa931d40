#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs a command and reports the peak memory of its whole process tree.

  /usr/bin/python3 scripts/tree_memory.py [--interval S] -- COMMAND ARGS...

`/usr/bin/time -v` gives the largest resident set of one process; a run whose restarts are child
processes needs the sum over the tree at the same moment. This samples /proc every `interval`
seconds (default 0.05) and prints, on stderr after the command's own output:

  tree_memory: wall 12.3 s, exit 0, peak tree RSS 412.5 MiB (5 processes), largest process 98.1 MiB

The tree's peak is sampled (it can miss a spike shorter than the interval); the largest single
process is exact (its VmHWM, and getrusage for the processes already gone).
"""

import os
import resource
import subprocess
import sys
import time


def children(pid):
    """The children of `pid`, from /proc/PID/task/*/children (cheap: no scan of all of /proc)."""
    found = []
    try:
        for tid in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{tid}/children", encoding="utf-8") as f:
                found.extend(int(c) for c in f.read().split())
    except OSError:
        pass
    return found


def memory_kib(pid):
    """(VmRSS, VmHWM) of `pid` in KiB: its resident set now, and its peak so far (exact)."""
    rss = hwm = 0
    try:
        with open(f"/proc/{pid}/status", encoding="utf-8") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
                elif line.startswith("VmHWM:"):
                    hwm = int(line.split()[1])
    except OSError:
        pass
    return rss, hwm


def main():
    args = sys.argv[1:]
    interval = 0.05
    if args[:1] == ["--interval"]:
        interval = float(args[1])
        args = args[2:]
    if args[:1] == ["--"]:
        args = args[1:]
    if not args:
        print(__doc__, file=sys.stderr)
        return 2
    start = time.monotonic()
    p = subprocess.Popen(args)
    peak_tree, peak_count, peak_one = 0, 0, 0
    while p.poll() is None:
        pids, todo = [], [p.pid]
        while todo:
            pid = todo.pop()
            pids.append(pid)
            todo.extend(children(pid))
        sizes = [memory_kib(pid) for pid in pids]
        now = sum(rss for rss, _ in sizes)
        if now > peak_tree:
            peak_tree, peak_count = now, len(pids)
        peak_one = max([peak_one] + [hwm for _, hwm in sizes])
        time.sleep(interval)
    wall = time.monotonic() - start
    peak_one = max(peak_one, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
    print(f"tree_memory: wall {wall:.1f} s, exit {p.returncode}, peak tree RSS "
          f"{peak_tree / 1024:.1f} MiB ({peak_count} processes), largest process "
          f"{peak_one / 1024:.1f} MiB", file=sys.stderr)
    return p.returncode


if __name__ == "__main__":
    sys.exit(main())
