#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots and animation of a Baleka II run (docs/visuals.md).

  /usr/bin/python3 scripts/baleka_plots.py out/                 # a pipeline directory
  /usr/bin/python3 scripts/baleka_plots.py high-drop.csv        # a single task's CSV
  /usr/bin/python3 scripts/baleka_plots.py out/sim/             # a simulation (sim.csv), over its plan
  /usr/bin/python3 scripts/baleka_plots.py out/ --sim out/sim/  # the same

Writes RUN/plots/*.png and *.svg and RUN/animation.html (for FILE.csv: FILE-plots/ and
FILE-animation.html). Exit codes: 0 written; 2 a missing or malformed input (the message names
the file; nothing is left behind); 1 anything else.
"""

import argparse
import os
import shutil
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from baleka_viz.runs import Run, RunError  # noqa: E402


def _replace_dir(staging, final):
    """Moves a finished staging directory over `final` (an older one is removed)."""
    old = final + ".old"
    if os.path.exists(old):
        shutil.rmtree(old)
    if os.path.exists(final):
        os.rename(final, old)
    os.rename(staging, final)
    if os.path.exists(old):
        shutil.rmtree(old)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="pipeline directory, a task's CSV, or a simulation directory")
    ap.add_argument("--sim", help="simulation directory (sim.csv) or CSV to overlay on the plan")
    ap.add_argument("--model", help="model.json (default: the run's own)")
    ap.add_argument("--out", help="plots directory (default RUN/plots/)")
    ap.add_argument("--animation-out", help="animation file (default RUN/animation.html)")
    ap.add_argument("--no-plots", action="store_true", help="skip the plots")
    ap.add_argument("--no-animation", action="store_true", help="skip animation.html")
    ap.add_argument("--format", default="png,svg", help="plot formats (default png,svg)")
    ap.add_argument("--dpi", type=int, default=100, help="PNG resolution (default 100)")
    ap.add_argument("--only", help="comma-separated figure names (default: all)")
    ap.add_argument("--report-as", help="print paths as if RUN were this directory (RUN is a "
                    "staging directory that is moved there afterwards)")
    a = ap.parse_args(argv)
    start = time.monotonic()
    staging = None
    try:
        run = Run(a.run, sim=a.sim, model_path=a.model)
        plots_dir = os.path.abspath(a.out) if a.out else run.plots_dir
        if run.sim is not None and not a.out and getattr(run, "sim_dir", None):
            plots_dir = os.path.join(run.sim_dir, "plots")
        anim_path = a.animation_out or (os.path.join(run.sim_dir, "animation.html")
                                        if getattr(run, "sim_dir", None) else run.animation_path)
        written = []
        if not a.no_plots:
            from baleka_viz import plots  # matplotlib only when plotting
            staging = f"{plots_dir}.partial-{os.getpid()}"
            os.makedirs(staging)
            files = plots.write_all(run, staging, tuple(a.format.split(",")), a.dpi,
                                    a.only.split(",") if a.only else None)
            if a.only and os.path.isdir(plots_dir):
                # Some figures redrawn: they replace their old files, the others stay.
                for f in os.listdir(staging):
                    os.replace(os.path.join(staging, f), os.path.join(plots_dir, f))
                os.rmdir(staging)
            else:
                _replace_dir(staging, plots_dir)
            staging = None
            written.append(f"plots in {plots_dir}/ ({len(files)} files)")
        if not a.no_animation:
            from baleka_viz import animation
            animation.write(run, anim_path)
            written.append(f"animation in {anim_path}")
        for line in written:
            if a.report_as:
                line = line.replace(os.path.abspath(a.run), os.path.abspath(a.report_as))
            print(f"baleka_plots: {line}")
        print(f"baleka_plots: {time.monotonic() - start:.1f} s", flush=True)
        return 0
    except RunError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # a plotting bug: still no partial output
        print(f"error: plotting failed: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    finally:
        if staging and os.path.exists(staging):
            shutil.rmtree(staging, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
