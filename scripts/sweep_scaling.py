#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Expected wall time of a `baleka sweep` on R ranks, from a measured table (docs/sweep.md).

  python3 scripts/sweep_scaling.py OUT/sweep.csv [--ranks 1,2,8,64,256] [--repeat K]
                                   [--overhead S] [--column cpu_seconds]

Replays the sweep's dynamic assignment: the tasks in index order, each to the rank that is free
first, each taking its measured time (`cpu_seconds` by default: the time a task takes with a
core of its own, what a cluster node gives each rank; `wall_seconds` for the times as measured)
plus `--overhead` seconds per task (its program's start and rank 0's round trip). `--repeat K`
stands for a grid K times as large with the same mix of tasks. Prints, for each R, the
makespan, the speed-up over one rank, the efficiency, and the bounds: sum/R (perfect balance)
and the longest task (no grid finishes before it).
"""

import argparse
import csv
import heapq
import sys


def makespan(times, ranks):
    free = [0.0] * ranks
    heapq.heapify(free)
    for t in times:
        heapq.heappush(free, heapq.heappop(free) + t)
    return max(free)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("table")
    p.add_argument("--ranks", default="1,2,4,8,16,32,64,128,256")
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--overhead", type=float, default=0.2)
    p.add_argument("--column", default="cpu_seconds")
    a = p.parse_args()
    with open(a.table, newline="") as f:
        rows = list(csv.DictReader(f))
    times = []
    for r in rows:
        value = r.get(a.column, "")
        if value == "":
            value = r["wall_seconds"]  # a failed process has no CPU time: its wall time
        times.append(float(value) + a.overhead)
    if not times:
        sys.exit("no rows in " + a.table)
    times = times * a.repeat
    one = makespan(times, 1)
    print(f"{len(times)} tasks, {a.column} + {a.overhead} s each: total {sum(times):.1f} s, "
          f"mean {sum(times) / len(times):.1f} s, longest {max(times):.1f} s")
    print("ranks  makespan [s]  speed-up  efficiency  sum/R [s]")
    for ranks in (int(x) for x in a.ranks.split(",")):
        m = makespan(times, ranks)
        print(f"{ranks:5d}  {m:12.1f}  {one / m:8.2f}  {one / m / ranks:10.0%}  "
              f"{sum(times) / ranks:9.1f}")


if __name__ == "__main__":
    main()
