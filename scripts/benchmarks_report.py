#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Regenerates the generated sections of docs/benchmarks.md from a run of scripts/benchmarks.sh.

    python3 scripts/benchmarks_report.py --results build/bench-results --docs docs/benchmarks.md

Only the text between a pair of marker lines is replaced:

    <!-- generated:NAME begin -->
    ...
    <!-- generated:NAME end -->

so the hand-written text around them stays. A section whose results are missing (a step that was
not run) is left as it is. Python standard library only.
"""

import argparse
import glob
import json
import math
import os
import re
import sys

SECTIONS = [
    "environment",
    "eval-cartpole",
    "eval-models",
    "solves-cartpole",
    "solves-cartpendulum",
    "scaling",
    "baleka",
    "compile",
    "targets",
]
MARKER = re.compile(r"^<!-- generated:([a-z-]+) (begin|end) -->\s*$")
UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
NOT_COUNTERS = {
    "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
    "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit", "label",
    "error_occurred", "error_message", "aggregate_name", "aggregate_unit", "big_o", "rms",
}
INTEGRATORS = ["bwe", "radau2", "radau3", "radau5"]
SOLVERS = ["ipopt", "ipopt-lbfgs", "nlopt-slsqp"]
SOLVER_TITLE = {"ipopt": "Ipopt, exact Hessian", "ipopt-lbfgs": "Ipopt, L-BFGS",
                "nlopt-slsqp": "NLopt SLSQP"}
MODEL_TITLE = {"cartpole": "cart-pole", "cartpendulum1": "cart-pendulum n = 1",
               "cartpendulum2": "cart-pendulum n = 2", "cartpendulum3": "cart-pendulum n = 3",
               "baleka": "Baleka II gait"}


# --- loading ---------------------------------------------------------------------------------

class Run:
    """One Google Benchmark result, its name split into its parts (bench_support.hpp)."""

    def __init__(self, entry):
        self.name = re.sub(r"/iterations:\d+$", "", entry["name"])
        self.parts = self.name.split("/")
        self.error = entry.get("error_message") if entry.get("error_occurred") else None
        scale = UNIT_SECONDS.get(entry.get("time_unit", "ns"), 1e-9)
        self.real_seconds = entry.get("real_time", 0.0) * scale
        self.label = entry.get("label", "")
        self.counters = {k: v for k, v in entry.items()
                         if k not in NOT_COUNTERS and isinstance(v, (int, float))}
        self.nodes = None
        for p in self.parts:
            if p.startswith("N:"):
                self.nodes = int(p[2:])

    def __getitem__(self, key):
        return self.counters[key]

    def get(self, key, default=None):
        return self.counters.get(key, default)

    @property
    def ok(self):
        return self.error is None


class Results:
    def __init__(self, directory):
        self.dir = directory
        self.files = {}  # json file name -> (context, [Run])
        for path in sorted(glob.glob(os.path.join(directory, "*.json"))):
            base = os.path.basename(path)
            if base.endswith(".environment.json"):
                continue
            try:
                data = json.load(open(path))
            except (OSError, ValueError) as e:
                print(f"benchmarks_report: skipping {path}: {e}", file=sys.stderr)
                continue
            runs = [Run(b) for b in data.get("benchmarks", [])
                    if b.get("run_type", "iteration") == "iteration"]
            self.files[base] = (data.get("context", {}), runs)
        self.env = {}
        for path in glob.glob(os.path.join(directory, "*.environment.json")):
            step = os.path.basename(path)[: -len(".environment.json")]
            self.env[step] = json.load(open(path))

    def runs(self, *files):
        out = []
        for f in files:
            out += self.files.get(f, ({}, []))[1]
        return out

    def lookup(self, *files):
        return {r.name: r for r in self.runs(*files)}

    def context(self, f):
        return self.files.get(f, ({}, []))[0]

    def text(self, name):
        path = os.path.join(self.dir, name)
        return open(path).read() if os.path.exists(path) else None


# --- formatting ------------------------------------------------------------------------------

def fmt_time(seconds):
    if seconds is None or (isinstance(seconds, float) and math.isnan(seconds)):
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if abs(seconds) >= scale or unit == "ns":
            v = seconds / scale
            return f"{v:.3g} {unit}" if v < 1000 else f"{v:.0f} {unit}"
    return "-"


def fmt_num(v, digits=4):
    if v is None:
        return "-"
    if isinstance(v, float) and v.is_integer() and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.{digits}g}"


def fmt_minutes(seconds):
    m, s = divmod(seconds, 60)
    return f"{int(m)} min {s:04.1f} s" if m else f"{s:.1f} s"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def slope(xs, ys):
    """Least-squares slope of log y against log x (the growth exponent), or None."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def fmt_exp(e):
    return "-" if e is None else f"{e:.2f}"


def failure(run):
    """Short form of a failed run's message (bench_support.hpp, describe)."""
    m = re.search(r"ended with (\S+) \((\w+)\) after (\d+) iterations, ([0-9.e+-]+) s solve",
                  run.error or "")
    if m:
        return f"**failed**: {m.group(1)} after {m.group(3)} it, {fmt_time(float(m.group(4)))}"
    return f"**failed**: {run.error}"


class Report:
    def __init__(self, results, docs_path):
        self.r = results
        self.docs_path = docs_path

    # A line under every generated heading: where the numbers come from.
    def provenance(self, step, files=(), commands=True):
        env = self.r.env.get(step, {})
        bits = []
        if env:
            bits.append(env.get("date", "?"))
            commit = env.get("commit", "?") + (" + local changes" if env.get("dirty") else "")
            bits.append(f"commit {commit}")
            bits.append(f"{env.get('nproc', '?')} × {env.get('cpu', '?')}")
            bits.append(f"load {'/'.join(env.get('load_average', []))} at start")
            bits.append(f"g++ {env.get('gxx', '?')}, Eigen {env.get('eigen', '?')}, "
                        f"Ipopt {env.get('ipopt', '?')}, NLopt {env.get('nlopt', '?')}")
        src = ", ".join(f"`{os.path.join(self.r.dir, f)}`" for f in files)
        line = f"_Generated by `bash scripts/benchmarks.sh` ({'; '.join(bits) or 'no environment record'})"
        line += f" from {src}._" if src else "._"
        out = [line]
        cmds = self.r.text(f"{step}.commands.txt") if commands else None
        if cmds:
            out.append("")
            out.append("Commands:")
            out.append("")
            out.append("```")
            out.append(cmds.strip())
            out.append("```")
        return "\n".join(out)

    # --- sections ----------------------------------------------------------------------------

    def environment(self):
        if not self.r.env:
            return None
        envs = [self.r.env[s] for s in ("eval", "solve", "baleka", "compile") if s in self.r.env]
        e = envs[-1]
        rows = []
        for step in ("eval", "solve", "baleka", "compile"):
            if step in self.r.env:
                s = self.r.env[step]
                rows.append([step, s.get("date", "?"),
                             s.get("commit", "?") + (" + local changes" if s.get("dirty") else ""),
                             "/".join(s.get("load_average", []))])
        lib = ""
        for f in self.r.files:
            lib = self.r.context(f).get("library_build_type", lib)
        status = self.r.text("status.tsv") or ""
        bad = [line.split("\t") for line in status.splitlines() if line.count("\t") == 2
               and line.split("\t")[2] != "0"]
        out = [
            f"Command: `{e.get('command', 'bash scripts/benchmarks.sh')}` (build `-j{e.get('jobs', '?')}`, "
            f"`--benchmark_min_time={e.get('min_time', '?')}` for the evaluation and cart solve runs).",
            "",
            f"Machine: {e.get('nproc', '?')} × {e.get('cpu', '?')}, {e.get('memory_gib', '?')} GiB, "
            f"{e.get('os', '?')}. g++ {e.get('gxx', '?')}, CMake {e.get('cmake', '?')}, "
            f"Eigen {e.get('eigen', '?')}, Ipopt {e.get('ipopt', '?')} with MUMPS "
            f"{e.get('mumps', '?') or '?'}, NLopt {e.get('nlopt', '?')}, Google Benchmark "
            f"{e.get('benchmark', '?')}" + (f" (library built as {lib})" if lib else "") +
            f", BLAS `{e.get('blas') or '?'}`.",
            "",
            table(["step", "run", "commit", "load average at start"], rows),
        ]
        if bad:
            out += ["", "Programs that exited non-zero (a benchmark failed, or the build or ctest "
                    "did): " + ", ".join(f"{s}/{p} (exit {c})" for s, p, c in bad) + "."]
        return "\n".join(out)

    def eval_cartpole(self):
        runs = self.r.lookup("eval.json")
        if not runs:
            return None
        rows = []
        for K in range(1, 6):
            for N in (50, 100, 200, 400):
                key = f"eval/cartpole/radau{K}/N:{N}"
                c, j, h = (runs.get(f"{key}/{f}") for f in ("constraints", "jacobian", "hessian"))
                if not (c or j or h):
                    continue
                any_run = next(r for r in (c, j, h) if r)
                if not any_run.ok:
                    rows.append([K, N, failure(any_run)] + [""] * 7)
                    continue
                rows.append([K, N, fmt_num(any_run["variables"]), fmt_num(any_run["constraints"]),
                             fmt_num(any_run["jac_nnz"]), fmt_num(any_run["hess_nnz"])] +
                            [fmt_time(r.real_seconds) if r and r.ok else "-" for r in (c, j, h)] +
                            [fmt_time(h["per_point"]) if h and h.ok else "-"])
        return "\n".join([
            self.provenance("eval", ["eval.json"]), "",
            "`per point` is the time divided by the number of collocation points N·K "
            "(K = 1 is backward Euler).", "",
            table(["K", "N", "variables", "constraints", "jac nnz", "hess nnz", "constraints",
                   "Jacobian", "Hessian", "Hessian per point"], rows)])

    def eval_models(self):
        runs = self.r.lookup("eval.json", "baleka_eval.json")
        if not runs:
            return None
        rows = []
        cases = [(m, K, 50) for m in ("cartpole", "cartpendulum1", "cartpendulum2",
                                      "cartpendulum3", "baleka") for K in range(1, 6)]
        cases.insert(cases.index(("baleka", 5, 50)) + 1, ("baleka", 1, 100))
        for model, K, N in cases:
            key = f"eval/{model}/radau{K}/N:{N}"
            c, j, h, jh = (runs.get(f"{key}/{f}") for f in
                           ("constraints", "jacobian", "hessian", "jacobian_and_hessian"))
            if not (c or j or h):
                continue
            any_run = next(r for r in (c, j, h) if r)
            if not any_run.ok:
                rows.append([MODEL_TITLE[model], K, N, failure(any_run)] + [""] * 7)
                continue
            rows.append([MODEL_TITLE[model], K, N, fmt_num(any_run["variables"])] +
                        [fmt_time(r["per_point"]) if r and r.ok else "-" for r in (c, j, h, jh)] +
                        [fmt_time(r.real_seconds) if r and r.ok else "-" for r in (h, jh)] +
                        [fmt_time(any_run.get("transcribe_s"))])
        files = [f for f in ("eval.json", "baleka_eval.json") if f in self.r.files]
        return "\n".join([
            self.provenance("eval", files, commands=False), "",
            "Per collocation point (time / N·K). Cart models at a perturbed guess, Baleka II at "
            "its kinematic guess (1.5 m/s, the dissertation's contact order). `Jacobian + "
            "Hessian` is what Ipopt asks for at each iterate, the two at one point: for a model "
            "of bodies (cart-pendulum, Baleka II) the Hessian reuses the bodies' motion the "
            "Jacobian computed, so it costs less than the two apart.", "",
            table(["model", "K", "N", "variables", "constraints", "Jacobian", "Hessian",
                   "Jacobian + Hessian", "Hessian (whole NLP)", "Jacobian + Hessian (whole NLP)",
                   "transcription"], rows)])

    def solve_rows(self, runs, model, accuracy):
        rows = []
        for solver in SOLVERS:
            for integrator in INTEGRATORS:
                for N in (25, 50, 100, 200, 400):
                    r = runs.get(f"solve/{model}/{integrator}/N:{N}/{solver}")
                    if not r:
                        continue
                    head = [SOLVER_TITLE[solver], integrator, N]
                    width = 8 if accuracy else 6
                    if not r.ok:
                        rows.append(head + [failure(r)] + [""] * (width - 1))
                        continue
                    row = head + [fmt_num(r["solver_iterations"]), fmt_num(r["objective"], 7)]
                    if accuracy:
                        row += [f"{r['objective_error']:+.2e}", f"{r['final_state_error']:.2e}"]
                    row += [fmt_time(r["solve_s"]), fmt_time(r["eval_s"]),
                            fmt_time(r["s_per_iter"]), f"{100 * r['eval_share']:.0f} %"]
                    rows.append(row)
        return rows

    def solves_cartpole(self):
        runs = self.r.lookup("solve.json")
        if not any(n.startswith("solve/cartpole/") for n in runs):
            return None
        rows = self.solve_rows(runs, "cartpole", True)
        ref = next((r for n, r in runs.items()
                    if n.startswith("solve/cartpole/") and r.ok and "reference_objective" in r.counters),
                   None)
        note = ("Reference: radau5 at N = {N}, warm-started from radau5 at N = {half} "
                "(J_ref = {J:.10g}; its own final-state error {e:.1e}).").format(
                    N=int(ref["reference_N"]), half=int(ref["reference_N"]) // 2,
                    J=ref["reference_objective"], e=ref["reference_final_state_error"]) if ref else \
            "Reference: not available (every cart-pole case failed)."
        return "\n".join([
            self.provenance("solve", ["solve.json"]), "",
            note + " `J - J_ref` is the objective's error; `final-state error` is max |x(T) - x_goal| "
            "when the solution's control (each interval's collocation polynomial) drives the "
            "continuous model open loop (RK4). `solve` is the solver call's wall time, `in collo` "
            "its time in collo's callbacks; NLopt counts objective evaluations as iterations.", "",
            table(["solver", "integrator", "N", "iterations", "objective", "J - J_ref",
                   "final-state error", "solve", "in collo", "per iteration", "collo share"],
                  rows)])

    def solves_cartpendulum(self):
        runs = self.r.lookup("solve.json")
        models = [m for m in ("cartpendulum1", "cartpendulum2", "cartpendulum3")
                  if any(n.startswith(f"solve/{m}/") for n in runs)]
        if not models:
            return None
        out = [self.provenance("solve", ["solve.json"], commands=False)]
        for m in models:
            out += ["", f"{MODEL_TITLE[m]}:", "",
                    table(["solver", "integrator", "N", "iterations", "objective", "solve",
                           "in collo", "per iteration", "collo share"],
                          self.solve_rows(runs, m, False))]
        return "\n".join(out)

    def scaling_rows_n(self):
        runs = self.r.lookup("solve.json")
        rows = []
        for model in ("cartpole", "cartpendulum1", "cartpendulum2", "cartpendulum3"):
            for integrator in INTEGRATORS:
                for solver in ("ipopt", "ipopt-lbfgs"):
                    pts = [runs.get(f"solve/{model}/{integrator}/N:{N}/{solver}")
                           for N in (50, 100, 200, 400)]
                    pts = [p for p in pts if p and p.ok]
                    if len(pts) < 2:
                        continue
                    Ns = [p.nodes for p in pts]
                    rows.append(dict(model=model, integrator=integrator, solver=solver,
                                     Ns=Ns,
                                     per_iter=slope(Ns, [p["s_per_iter"] for p in pts]),
                                     eval_per_iter=slope(Ns, [p["eval_s_per_iter"] for p in pts]),
                                     eval_total=slope(Ns, [p["eval_s"] for p in pts]),
                                     solve=slope(Ns, [p["solve_s"] for p in pts]),
                                     first=pts[0], last=pts[-1]))
        return rows

    def scaling(self):
        solve_runs = self.r.lookup("solve.json")
        eval_runs = self.r.lookup("eval.json")
        if not solve_runs and not eval_runs:
            return None
        out = []
        files = [f for f in ("solve.json", "eval.json") if f in self.r.files]
        out.append(self.provenance("solve" if solve_runs else "eval", files, commands=False))
        out += ["", "Growth exponents: the least-squares slope of log(time) against log(N) over "
                "N = 50, 100, 200, 400 (successful solves only; `points` says which N), and "
                "against log(n) over n = 1, 2, 3 rods. 1 is linear growth."]
        rows = []
        for s in self.scaling_rows_n():
            rows.append([MODEL_TITLE[s["model"]], s["integrator"], SOLVER_TITLE[s["solver"]],
                         ",".join(map(str, s["Ns"])), fmt_exp(s["per_iter"]),
                         fmt_exp(s["eval_per_iter"]), fmt_exp(s["eval_total"]),
                         fmt_exp(s["solve"]),
                         f"{fmt_time(s['first']['s_per_iter'])} → {fmt_time(s['last']['s_per_iter'])}"])
        if rows:
            out += ["", "Against N (whole solves):", "",
                    table(["model", "integrator", "solver", "points (N)", "time per iteration",
                           "collo time per iteration", "collo time", "solve time",
                           "time per iteration, first → last N"], rows)]
        rows = []
        for model in ("cartpole", "cartpendulum1", "cartpendulum2", "cartpendulum3"):
            for K in range(1, 6):
                pts = [eval_runs.get(f"eval/{model}/radau{K}/N:{N}/hessian")
                       for N in (50, 100, 200, 400)]
                pts = [p for p in pts if p and p.ok]
                if len(pts) < 2:
                    continue
                Ns = [p.nodes for p in pts]
                row = [MODEL_TITLE[model], K, ",".join(map(str, Ns))]
                for f in ("constraints", "jacobian", "hessian"):
                    ps = [eval_runs.get(f"eval/{model}/radau{K}/N:{N}/{f}") for N in Ns]
                    row.append(fmt_exp(slope(Ns, [p.real_seconds if p and p.ok else None
                                                  for p in ps])))
                rows.append(row)
        if rows:
            out += ["", "Against N (one evaluation of the whole NLP):", "",
                    table(["model", "K", "points (N)", "constraints", "Jacobian", "Hessian"], rows)]
        rows = []
        for integrator in INTEGRATORS:
            for N in (25, 50, 100, 200, 400):
                pts = [solve_runs.get(f"solve/cartpendulum{n}/{integrator}/N:{N}/ipopt")
                       for n in (1, 2, 3)]
                ok = [(n, p) for n, p in zip((1, 2, 3), pts) if p and p.ok]
                if len(ok) < 2:
                    continue
                ns = [n for n, _ in ok]
                rows.append([integrator, N, ",".join(map(str, ns)),
                             fmt_exp(slope(ns, [p["s_per_iter"] for _, p in ok])),
                             fmt_exp(slope(ns, [p["eval_s_per_iter"] for _, p in ok])),
                             fmt_exp(slope(ns, [p["solve_s"] for _, p in ok]))])
        if rows:
            out += ["", "Against the number of rods n (cart-pendulum, Ipopt with the exact "
                    "Hessian, whole solves):", "",
                    table(["integrator", "N", "points (n)", "time per iteration",
                           "collo time per iteration", "solve time"], rows)]
        rows = []
        for K in range(1, 6):
            for N in (50, 200):
                ok = [(n, eval_runs.get(f"eval/cartpendulum{n}/radau{K}/N:{N}/hessian"))
                      for n in (1, 2, 3)]
                ok = [(n, p) for n, p in ok if p and p.ok]
                if len(ok) < 2:
                    continue
                ns = [n for n, _ in ok]
                row = [K, N, ",".join(map(str, ns))]
                for f in ("constraints", "jacobian", "hessian"):
                    ps = [eval_runs.get(f"eval/cartpendulum{n}/radau{K}/N:{N}/{f}") for n in ns]
                    row.append(fmt_exp(slope(ns, [p.real_seconds if p and p.ok else None
                                                  for p in ps])))
                rows.append(row)
        if rows:
            out += ["", "Against the number of rods n (cart-pendulum, one evaluation):", "",
                    table(["K", "N", "points (n)", "constraints", "Jacobian", "Hessian"], rows)]
        return "\n".join(out)

    def gait_runs(self):
        runs = {}
        for f in sorted(self.r.files):
            if f.startswith("gait-"):
                for run in self.r.runs(f):
                    runs[run.name] = (run, f[: -len(".json")])
        return runs

    def time_report(self, slug):
        text = self.r.text(f"{slug}.time") or ""
        peak = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
        wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([0-9:.]+)", text)
        seconds = None
        if wall:
            parts = [float(p) for p in wall.group(1).split(":")]
            seconds = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
        return (int(peak.group(1)) / 1024 if peak else None), seconds

    def baleka(self):
        runs = self.gait_runs()
        if not runs:
            return None
        rows = []
        for name, (r, slug) in runs.items():
            _, integrator, nodes, solver = r.parts
            peak, wall = self.time_report(slug)
            head = [integrator, nodes[2:], SOLVER_TITLE.get(solver, solver)]
            tail = [f"{peak:.0f} MiB" if peak else "-", fmt_time(wall)]
            if not r.ok:
                rows.append(head + [failure(r)] + [""] * 6 + tail)
                continue
            rows.append(head + [r.label or "-", fmt_num(r["solver_iterations"]), fmt_num(r["objective"], 6),
                                fmt_time(r["solve_s"]),
                                f"{fmt_time(r['eval_s'])} ({100 * r['eval_share']:.0f} %)",
                                fmt_time(r["hessian_s"]), fmt_time(r["s_per_iter"])] + tail)
        files = [slug + ".json" for _, slug in runs.values()]
        return "\n".join([
            self.provenance("baleka", files), "",
            "`baleka gait --speed 1.5 --schedule dissertation` as a benchmark (one Ipopt solve from "
            "the kinematic guess, `baleka::ipopt_options()`); each run is its own process under "
            "`/usr/bin/time -v`: `peak memory` is its maximum resident set, `process` its wall time "
            "(transcription included).", "",
            table(["integrator", "N", "solver", "status", "iterations", "objective", "solve",
                   "in collo (share)", "Hessian", "per iteration", "peak memory", "process"],
                  rows)])

    def compile_times(self):
        text = self.r.text("compile.tsv")
        if text is None:
            return None
        t = {}
        for line in text.splitlines():
            parts = line.split("\t")
            if len(parts) == 3:
                t[parts[0]] = (int(parts[1]) / 1000.0, int(parts[2]))
        env = self.r.env.get("compile", {})
        jobs = env.get("jobs", "?")

        def row(key, what):
            if key not in t:
                return None
            seconds, rc = t[key]
            return [what, fmt_minutes(seconds), "ok" if rc == 0 else f"**failed** (exit {rc})"]

        rows = [row("configure", "configure (fresh build directory)"),
                row("build", f"build everything (tests, examples, benchmarks), -j{jobs}"),
                row("ctest", "ctest -j2 (the whole test suite)")]
        if all(k in t for k in ("configure", "build", "ctest")):
            total = sum(t[k][0] for k in ("configure", "build", "ctest"))
            rows.append(["configure + build + ctest (CI without the package check)",
                         fmt_minutes(total),
                         "ok" if all(t[k][1] == 0 for k in ("configure", "build", "ctest"))
                         else "**failed**"])
        for key in sorted(k for k in t if k.startswith("target:")):
            rows.append(row(key, f"`{key[7:]}` alone (compile + link, with the project "
                                 f"libraries it links), -j{jobs}"))
        rows.append(row("tests", f"the tests alone (every object under tests/), -j{jobs}"))
        rows = [r for r in rows if r]
        return "\n".join([self.provenance("compile", commands=True), "",
                          table(["what", "wall", "status"], rows)])

    def targets(self):
        rows = []
        # Time per iteration against N.
        scaling = [s for s in self.scaling_rows_n() if s["solver"] == "ipopt" and s["per_iter"]
                   is not None and len(s["Ns"]) >= 3]
        if scaling:
            worst = max(scaling, key=lambda s: s["per_iter"])
            met = worst["per_iter"] <= 1.1
            rows.append(["time per Ipopt iteration grows at most like N^1.1 (N = 50..400)",
                         f"largest exponent {worst['per_iter']:.2f} ({MODEL_TITLE[worst['model']]}, "
                         f"{worst['integrator']}); {len(scaling)} cases",
                         "met" if met else "**not met**"])
        else:
            rows.append(["time per Ipopt iteration grows at most like N^1.1", "not measured", "-"])
        gaits = {name: run for name, (run, _) in self.gait_runs().items()}
        exact = gaits.get("baleka_gait/radau2/N:50/ipopt")
        lbfgs = gaits.get("baleka_gait/radau2/N:50/ipopt-lbfgs")
        if exact and lbfgs:
            if exact.ok and lbfgs.ok:
                met = exact["solve_s"] < lbfgs["solve_s"]
                measured = (f"exact {fmt_time(exact['solve_s'])} ({fmt_num(exact['solver_iterations'])} it), "
                            f"L-BFGS {fmt_time(lbfgs['solve_s'])} ({fmt_num(lbfgs['solver_iterations'])} it)")
            elif exact.ok:
                met = True
                measured = (f"exact {fmt_time(exact['solve_s'])}; L-BFGS did not converge "
                            f"({failure(lbfgs)[len('**failed**: '):]})")
            else:
                met = False
                measured = f"exact: {failure(exact)}"
            rows.append(["exact Hessian beats L-BFGS on wall time (Baleka gait, radau2, N = 50)",
                         measured, "met" if met else "**not met**"])
        else:
            rows.append(["exact Hessian beats L-BFGS on wall time (Baleka)", "not measured", "-"])
        compile_text = self.r.text("compile.tsv") or ""
        t = {p[0]: (int(p[1]) / 1000.0, int(p[2])) for p in
             (line.split("\t") for line in compile_text.splitlines()) if len(p) == 3}
        if "target:baleka" in t and t["target:baleka"][1] == 0:
            s = t["target:baleka"][0]
            rows.append(["the Baleka example compiles in at most 90 s", fmt_minutes(s),
                         "met" if s <= 90 else "**not met**"])
        else:
            rows.append(["the Baleka example compiles in at most 90 s", "not measured", "-"])
        if all(k in t for k in ("configure", "build", "ctest")):
            s = sum(t[k][0] for k in ("configure", "build", "ctest"))
            ok = all(t[k][1] == 0 for k in ("configure", "build", "ctest"))
            rows.append(["whole build with tests in at most 8 min (configure + build + ctest)",
                         fmt_minutes(s) + ("" if ok else " (a step failed)"),
                         "met" if ok and s <= 480 else "**not met**"])
        else:
            rows.append(["whole build with tests in at most 8 min", "not measured", "-"])
        if exact:
            if exact.ok:
                rows.append(["Baleka gait, radau2, N = 50 in at most 10 s",
                             f"{fmt_time(exact['solve_s'])} ({fmt_num(exact['solver_iterations'])} it)",
                             "met" if exact["solve_s"] <= 10 else "**not met**"])
            else:
                rows.append(["Baleka gait, radau2, N = 50 in at most 10 s", failure(exact),
                             "**not met**"])
        else:
            rows.append(["Baleka gait, radau2, N = 50 in at most 10 s", "not measured", "-"])
        shares = [(name, run) for name, run in gaits.items() if run.ok and "ipopt" == run.parts[-1]]
        if shares:
            worst_name, worst = max(shares, key=lambda nr: nr[1]["eval_share"])
            listed = ", ".join(f"{n.split('/')[1]} N = {n.split('/')[2][2:]}: "
                               f"{100 * r['eval_share']:.0f} %" for n, r in shares)
            rows.append(["collo's evaluations at most 20 % of Ipopt's wall time (Baleka gaits, "
                         "exact Hessian)", listed,
                         "met" if worst["eval_share"] <= 0.2 else "**not met**"])
        else:
            rows.append(["collo's evaluations at most 20 % of Ipopt's wall time", "not measured",
                         "-"])
        if all(row[1] == "not measured" for row in rows):
            return None
        runs = ", ".join(f"{step} {self.r.env[step].get('date', '?')}"
                         for step in ("solve", "baleka", "compile") if step in self.r.env)
        return "\n".join([f"_Generated by `bash scripts/benchmarks.sh` from the results of the "
                          f"steps above ({runs or 'no environment record'})._", "",
                          table(["target (speed issue)", "measured", ""], rows)])

    # --- docs ----------------------------------------------------------------------------------

    def render(self):
        return {
            "environment": self.environment(),
            "eval-cartpole": self.eval_cartpole(),
            "eval-models": self.eval_models(),
            "solves-cartpole": self.solves_cartpole(),
            "solves-cartpendulum": self.solves_cartpendulum(),
            "scaling": self.scaling(),
            "baleka": self.baleka(),
            "compile": self.compile_times(),
            "targets": self.targets(),
        }


def rewrite(docs_text, sections):
    """Replaces the text between each marker pair; returns (text, replaced names, kept names)."""
    out, replaced, kept, seen = [], [], [], set()
    lines = docs_text.splitlines(keepends=True)
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if not m:
            out.append(lines[i])
            i += 1
            continue
        name, kind = m.groups()
        if kind != "begin" or name not in SECTIONS or name in seen:
            raise SystemExit(f"benchmarks_report: line {i + 1}: unexpected marker "
                             f"'{lines[i].strip()}' (expected a begin marker of one of "
                             f"{', '.join(SECTIONS)}, once each)")
        seen.add(name)
        end = next((j for j in range(i + 1, len(lines))
                    if MARKER.match(lines[j]) and MARKER.match(lines[j]).groups() == (name, "end")),
                   None)
        if end is None:
            raise SystemExit(f"benchmarks_report: no end marker for '{name}'")
        out.append(lines[i])
        content = sections.get(name)
        if content is None:
            out += lines[i + 1:end]
            kept.append(name)
        else:
            out.append(content.rstrip("\n") + "\n")
            replaced.append(name)
        out.append(lines[end])
        i = end + 1
    missing = [s for s in SECTIONS if s not in seen]
    return "".join(out), replaced, kept, missing


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="build/bench-results", help="results directory")
    ap.add_argument("--docs", default="docs/benchmarks.md", help="markdown file to rewrite")
    ap.add_argument("--stdout", action="store_true", help="print the sections instead")
    args = ap.parse_args()
    if not os.path.isdir(args.results):
        raise SystemExit(f"benchmarks_report: no results directory {args.results}")
    sections = Report(Results(args.results), args.docs).render()
    if args.stdout:
        for name in SECTIONS:
            print(f"## {name}\n\n{sections[name] or '(no data)'}\n")
        return
    text, replaced, kept, missing = rewrite(open(args.docs).read(), sections)
    tmp = args.docs + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.docs)
    print(f"benchmarks_report: {args.docs}: regenerated {', '.join(replaced) or 'nothing'}"
          + (f"; kept (no data) {', '.join(kept)}" if kept else ""))
    if missing:
        print(f"benchmarks_report: {args.docs} has no markers for {', '.join(missing)}",
              file=sys.stderr)


if __name__ == "__main__":
    main()
