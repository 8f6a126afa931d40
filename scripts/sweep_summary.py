#!/usr/bin/env python3
"""Success rates per setup and speed from a `baleka sweep` table (issue 18's study).

    python3 scripts/sweep_summary.py OUT/sweep.csv [MORE/sweep.csv ...] [--markdown]
    python3 scripts/sweep_summary.py OUT/results.jsonl [--markdown]   (a sweep still running)

For each (speed, setup): the tasks, how many order stages converged (Ipopt's Solve_Succeeded),
how many Radau-2 gaits with the order solved, how many accelerations from standby solved (of
those that ran), the best J_T of a solved gait and the seed that gave it. Python standard library
only.
"""
import argparse
import csv
import json
import sys
from collections import defaultdict

SOLVED = "Solve_Succeeded"


def summarise(rows):
    groups = defaultdict(list)
    for r in rows:
        groups[(float(r["speed"]), int(r["setup"]))].append(r)
    out = []
    for (speed, setup), rs in sorted(groups.items()):
        order_ran = [r for r in rs if r["order_status"] != "skipped"]  # setup 0: no order stage
        order = sum(r["order_status"] == SOLVED for r in order_ran)
        gait = [r for r in rs if r["gait_status"] == SOLVED]
        acc_ran = [r for r in gait if r["acceleration_status"] not in ("skipped", "not_run", "")]
        acc = sum(r["acceleration_status"] == SOLVED for r in acc_ran)
        best = min(gait, key=lambda r: float(r["torque_cost"])) if gait else None
        out.append({
            "speed": speed, "setup": setup, "tasks": len(rs), "order": order, "order_ran": len(order_ran), "gait": len(gait),
            "acceleration": acc, "acceleration_ran": len(acc_ran),
            "best_torque_cost": float(best["torque_cost"]) if best else None,
            "best_seed": int(best["seed"]) if best else None,
        })
    return out


def journal_rows(f):
    """The rows of a sweep's journal (its first line is the grid), flattened as sweep.csv's."""
    rows = []
    for number, line in enumerate(f):
        if number == 0 or not line.strip():
            continue
        try:
            r = json.loads(line)
        except json.JSONDecodeError:
            continue  # a torn last line of a sweep that was killed
        o = r.get("outcome") or {}
        step = lambda name: (o.get(name) or {}).get("status", "")
        cost = o.get("torque_cost")
        rows.append({"speed": r["task"]["speed"], "setup": r["task"]["setup"],
                     "seed": r["task"]["seed"], "order_status": step("order"),
                     "gait_status": step("gait"), "acceleration_status": step("acceleration"),
                     "torque_cost": "" if cost is None else cost})
    return rows


def percent(k, n):
    return f"{k}/{n} ({100.0 * k / n:.0f} %)" if n else "-"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tables", nargs="+", help="sweep.csv (or results.jsonl) of baleka sweeps, pooled")
    parser.add_argument("--markdown", action="store_true", help="a Markdown table")
    args = parser.parse_args()
    needed = {"speed", "setup", "seed", "order_status", "gait_status", "acceleration_status",
              "torque_cost"}
    rows = []
    for table in args.tables:
        try:
            with open(table, newline="") as f:
                these = journal_rows(f) if table.endswith(".jsonl") else list(csv.DictReader(f))
        except OSError as e:
            sys.exit(f"sweep_summary: cannot read {table}: {e.strerror}")
        if not these or not needed <= set(these[0]):
            sys.exit(f"sweep_summary: {table} is not a sweep table (expected the columns "
                     f"{', '.join(sorted(needed))})")
        rows += these
    summary = summarise(rows)
    if args.markdown:
        print("| speed (m/s) | setup | tasks | order stage converged | Radau-2 gait solved | "
              "acceleration solved | best J_T (seed) |")
        print("|---|---|---|---|---|---|---|")
    for s in summary:
        best = "-" if s["best_torque_cost"] is None else f"{s['best_torque_cost']:.3f} (seed {s['best_seed']})"
        cells = [f"{s['speed']:g}", str(s["setup"]), str(s["tasks"]), percent(s["order"], s["order_ran"]),
                 percent(s["gait"], s["tasks"]), percent(s["acceleration"], s["acceleration_ran"]), best]
        print("| " + " | ".join(cells) + " |" if args.markdown else "  ".join(cells))


if __name__ == "__main__":
    main()
