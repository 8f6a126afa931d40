#!/usr/bin/env python3
"""The timestep study of docs/simulation.md: replay one run's commands.csv in MuJoCo at a
series of halved timesteps and tabulate the headline metrics with their change per halving.

    python3 scripts/sim_timestep_study.py RUN_DIR [--baleka build/examples/baleka/baleka]
        [--timesteps 1e-4,5e-5,2.5e-5,1.25e-5,6.25e-6] [--jobs 2] [-- extra simulate options]

RUN_DIR holds the pipeline's commands.csv and stitched.csv; each replay goes to
RUN_DIR/timestep/<dt>/ (sim.csv, sim_summary.json). Prints a Markdown table.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys


def metrics(summary):
    steady = summary["phases"].get("steady", {})
    def peak(key):
        return max(p.get(key, 0) for p in summary["phases"].values())
    sat = [p["torque_saturation_share"] for n, p in summary["phases"].items()
           if n not in ("rest", "standby") and "torque_saturation_share" in p]
    return {
        "mean speed [m/s]": summary["mean_speed"],
        "height RMS [m]": summary["height_error_rms"],
        "height max [m]": summary["height_error_max"],
        "peak GRF [N]": peak("grf_peak"),
        "peak GRF 1 ms [N]": peak("grf_peak_1ms"),
        "peak GRF 10 ms [N]": peak("grf_peak_10ms"),
        "steady speed [m/s]": steady.get("mean_speed", float("nan")),
        "steady saturated": steady.get("torque_saturation_share", float("nan")),
        "steady stances": steady.get("stances", 0),
        "closure max [mm]": 1e3 * summary["closure_error_max"],
        "real-time factor": summary["real_time_factor"],
    }


# The metrics whose change per halving is tabulated.
CONVERGED = ["mean speed [m/s]", "height RMS [m]", "height max [m]", "peak GRF [N]",
             "peak GRF 1 ms [N]", "peak GRF 10 ms [N]", "steady speed [m/s]"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("--baleka", default="build/examples/baleka/baleka")
    ap.add_argument("--timesteps", default="1e-4,5e-5,2.5e-5,1.25e-5,6.25e-6")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("extra", nargs="*", help="options passed on to baleka simulate")
    a = ap.parse_args()
    commands = os.path.join(a.run, "commands.csv")
    if not os.path.isfile(commands):
        sys.exit(f"sim_timestep_study: {commands} not found (expected a pipeline's output directory)")
    steps = [float(s) for s in a.timesteps.split(",")]

    def replay(dt):
        out = os.path.join(a.run, "timestep", f"{dt:g}")
        cmd = [a.baleka, "simulate", "--commands", commands, "--timestep", f"{dt:.10g}",
               "--out", out, "--no-plots", "--no-animation"] + a.extra
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"sim_timestep_study: {' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
        with open(os.path.join(out, "sim_summary.json")) as f:
            return metrics(json.load(f))

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(replay, steps))
    names = list(rows[0])
    print("| timestep | " + " | ".join(names) + " |")
    print("| --- " * (len(names) + 1) + "|")
    for dt, row in zip(steps, rows):
        print(f"| {dt * 1e3:g} ms | " + " | ".join(f"{row[n]:.5g}" for n in names) + " |")
    print()
    print("Change per halving (relative, %):")
    print()
    print("| from -> to | " + " | ".join(CONVERGED) + " |")
    print("| --- " * (len(CONVERGED) + 1) + "|")
    for i in range(1, len(steps)):
        cells = []
        for n in CONVERGED:
            prev, cur = rows[i - 1][n], rows[i][n]
            cells.append(f"{100 * (cur - prev) / prev:+.2f}" if prev else "-")
        print(f"| {steps[i - 1] * 1e3:g} -> {steps[i] * 1e3:g} ms | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
