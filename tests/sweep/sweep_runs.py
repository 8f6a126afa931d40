#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""`baleka sweep` runs (docs/sweep.md) on a small, quick grid: 7 tasks of about 1 s each.

  python3 sweep_runs.py local    the grid on this machine (2 at a time) with three failing tasks
                                 (the hidden --test-faults option: one aborts, one throws, one
                                 hangs past --task-timeout): each is recorded with its cause and
                                 the others solve; the table is complete; run again, the
                                 sweep resumes everything and rewrites the same table.
  python3 sweep_runs.py mpi      the same grid under `mpirun --oversubscribe -np 3`: the same
                                 table as `local` (every column but the times and the worker);
                                 then local's results file without three rows, resumed under
                                 `mpirun -np 2`: only those three run, the same table again.
  python3 sweep_runs.py resume   a sweep SIGKILLed after its first rows (no table yet), a torn
                                 line appended as a kill during a write would leave, then the
                                 same command: it runs only the missing tasks and its table is
                                 that of an uninterrupted run; a different grid on that
                                 directory is refused (exit 2) and the file is left as it was;
                                 so is a corrupt line inside the file (with its line number).
  python3 sweep_runs.py lock     a second sweep on the --out of a running one is refused at once
                                 (exit 2, --out, the path and the first's pid named, the
                                 directory untouched); the first completes its whole table.

BALEKA names the program, MPIEXEC mpirun (mpi only), SWEEP_WORK a directory shared by the
groups (`local` writes its table there, `mpi` compares with it).
"""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

BALEKA = os.environ.get("BALEKA", "")
MPIEXEC = os.environ.get("MPIEXEC", "")
WORK = os.environ.get("SWEEP_WORK", "")
# 7 tasks: setup 0 (no order stage) and setups 1-3 x seeds 0, 1 at N = 10, every solve on a small
# iteration budget (a row that ends at Maximum_Iterations_Exceeded is as good a row as any).
GRID = ["sweep", "--speeds", "1.5", "--setups", "0,1,2,3", "--seeds", "0,1", "--nodes", "10",
        "--gait-nodes", "10", "--order-max-iter", "30", "--homotopy-step-iter", "10",
        "--max-iter", "40", "--no-acceleration"]
FAULTS = ["--test-faults", "2:crash,4:throw,6:hang"]
TIMEOUT = ["--task-timeout", "15"]  # the hanging task's end; the real ones take about 1 s
# Columns that differ between runs by design.
VARYING = {"worker", "wall_seconds", "cpu_seconds", "order_seconds", "gait_seconds", "acceleration_seconds"}


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def environment():
    env = dict(os.environ)
    # CI runs as root; Open MPI's mpirun refuses root without these.
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    return env


def run(command, expect=0, timeout=300):
    start = time.monotonic()
    p = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout, env=environment())
    print(f"$ {' '.join(command)}  ({time.monotonic() - start:.1f} s, exit {p.returncode})")
    print(p.stdout[-4000:])
    check(p.returncode == expect, f"exit {p.returncode} (expected {expect})")
    return p.stdout


def sweep(out, extra=(), faults=False, ranks=0, expect=0):
    command = [BALEKA] + GRID + list(extra) + (FAULTS if faults else []) + ["--out", out]
    if ranks:
        command = [MPIEXEC, "--oversubscribe", "-np", str(ranks)] + command
    return run(command, expect)


def table(out):
    """sweep.csv without the columns that vary between runs, and its header."""
    with open(os.path.join(out, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k not in VARYING} for r in rows]


def same_table(a, b):
    ta, tb = table(a), table(b)
    check(len(ta) == len(tb), f"{a}: {len(ta)} rows, {b}: {len(tb)}")
    for ra, rb in zip(ta, tb):
        diff = {k: (ra[k], rb.get(k)) for k in ra if ra[k] != rb.get(k)}
        check(not diff, f"task {ra['index']} differs between {a} and {b}: {diff}")


def results_lines(out):
    with open(os.path.join(out, "results.jsonl")) as f:
        return f.read().split("\n")


def fresh(name):
    path = os.path.join(WORK, name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def test_local():
    out = fresh("local")
    text = sweep(out, TIMEOUT + ["--parallel", "2"], faults=True)
    rows = {int(r["index"]): r for r in table(out)}
    check(sorted(rows) == list(range(7)), f"rows {sorted(rows)} (expected tasks 0..6)")
    check(rows[2]["run_status"] == "signaled" and "SIGABRT" in rows[2]["error"],
          f"the aborting task's row: {rows[2]}")
    check(rows[4]["run_status"] == "exception" and "task 4 throws" in rows[4]["error"],
          f"the throwing task's row: {rows[4]}")
    check(rows[6]["run_status"] == "timed_out" and "--task-timeout 15" in rows[6]["error"],
          f"the hanging task's row: {rows[6]}")
    for i in (0, 1, 3, 5):
        r = rows[i]
        check(r["run_status"] == "ok" and r["error"] == "", f"task {i} did not run cleanly: {r}")
        if i == 0:
            check(r["order_status"] == "skipped", f"setup 0 ran an order stage: {r}")
        else:
            check(r["order_status"] not in ("", "not_run", "skipped") and
                  int(r["order_iterations"]) > 0, f"task {i}'s order stage did not run: {r}")
    # Setup 0 has no order stage: seeds, integrators and N do not make it another task.
    check(rows[0]["setup"] == "0" and rows[1]["setup"] == "1", "the grid's order")
    check(rows[1]["seed"] == "0" and rows[2]["seed"] == "1" and rows[2]["setup"] == "1",
          "seeds within setups")
    check("7 tasks" in text and "3 whose process failed" in text, "the summary line")
    summary = json.load(open(os.path.join(out, "sweep.json")))
    check(len(summary["rows"]) == 7 and summary["grid"]["budgets"]["max_iter"] == 40,
          "sweep.json's rows and grid")
    # Run again: nothing left to do, the same table, the results file unchanged.
    before = results_lines(out)
    again = sweep(out, TIMEOUT + ["--parallel", "2"], faults=True)
    check("7 of 7 tasks already have a row" in again, "the second run did not resume")
    check(results_lines(out) == before, "the second run changed results.jsonl")


def test_mpi():
    local = os.path.join(WORK, "local")
    check(os.path.exists(os.path.join(local, "sweep.csv")),
          f"{local}/sweep.csv missing (the sweep:local test makes it)")
    out = fresh("mpi")
    text = sweep(out, TIMEOUT, faults=True, ranks=3)
    check("on 3 MPI ranks" in text, "not run on 3 MPI ranks")
    same_table(local, out)
    workers = {r["worker"] for r in csv.DictReader(open(os.path.join(out, "sweep.csv")))}
    check(len(workers) >= 2 and workers <= {"rank 0", "rank 1", "rank 2"},
          f"the tasks ran on {workers} (expected several of ranks 0-2)")
    # Resume under MPI from local's results file without the rows of tasks 1, 3 and 5 (the
    # format is the same in both modes; the failing tasks stay recorded, so they do not rerun).
    partial = fresh("mpi-resume")
    os.makedirs(partial)
    lines = [l for l in results_lines(local) if l]
    kept = [lines[0]] + [l for l in lines[1:] if json.loads(l)["index"] not in (1, 3, 5)]
    with open(os.path.join(partial, "results.jsonl"), "w") as f:
        f.write("\n".join(kept) + "\n")
    text = sweep(partial, TIMEOUT, faults=True, ranks=2)
    check("4 of 7 tasks already have a row" in text, "the MPI sweep did not resume")
    check(text.count("] task ") == 3, "the resumed MPI sweep ran other tasks than 1, 3 and 5")
    same_table(local, partial)


def test_resume():
    reference = fresh("resume-reference")
    sweep(reference, ["--parallel", "1"])
    out = fresh("resume")
    command = [BALEKA] + GRID + ["--parallel", "1", "--out", out]
    p = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         env=environment())
    log = os.path.join(out, "results.jsonl")
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if os.path.exists(log) and len([l for l in results_lines(out) if l]) >= 3:
            break
        check(p.poll() is None, "the sweep ended before it could be killed")
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    check(not os.path.exists(os.path.join(out, "sweep.csv")),
          "a killed sweep left a table (expected only results.jsonl)")
    kept = [l for l in results_lines(out) if l]
    done = len(kept) - 1
    check(1 <= done < 7, f"{done} rows before the kill (expected 1 .. 6)")
    with open(log, "a") as f:  # a row cut short, as a kill in the middle of a write leaves it
        f.write('{"index": 6, "task": {"speed"')
    text = sweep(out, ["--parallel", "1"])
    check(f"{done} of 7 tasks already have a row" in text, f"resumed without its {done} rows")
    check(text.count("] task ") == 7 - done, f"ran {text.count('] task ')} tasks (expected "
          f"{7 - done}, the ones without a row)")
    final = [l for l in results_lines(out) if l]
    check(final[:len(kept)] == kept, "the rows written before the kill were changed")
    indices = [json.loads(l)["index"] for l in final[1:]]
    check(sorted(indices) == list(range(7)), f"results.jsonl rows {indices} (expected each of "
          "0..6 once)")
    same_table(reference, out)
    check(open(log).read().endswith("\n"), "the resumed results.jsonl does not end with a newline")
    # A header whose newline was lost (the only line): before, the first append landed on the
    # header's line, the sweep exited 0 and the next resume refused the file. One task (setup 0).
    single = [a for a in GRID]
    single[single.index("0,1,2,3")] = "0"
    one = fresh("resume-header-torn")
    run([BALEKA] + single + ["--out", one])
    header = results_lines(one)[0]
    with open(os.path.join(one, "results.jsonl"), "w") as f:
        f.write(header)
    run([BALEKA] + single + ["--out", one])
    text = open(os.path.join(one, "results.jsonl")).read()
    lines = text.split("\n")
    check(text.endswith("\n") and len(lines) == 3 and lines[0] == header,
          f"the resumed file is not the header and one row, each on its line: {text[:300]!r}")
    check(json.loads(lines[1])["index"] == 0, "the resumed file's row is not task 0's")
    again = run([BALEKA] + single + ["--out", one])
    check("1 of 1 tasks already have a row" in again, "the repaired file did not resume")
    # A different grid on this directory: refused before any work, the file untouched.
    other = [("0,1,2" if a == "0,1" else a) for a in GRID]  # seeds 0, 1, 2
    text = run([BALEKA] + other + ["--out", out], expect=2)
    check("belongs to a different grid" in text, "a different grid was not refused by name")
    check([l for l in results_lines(out) if l] == final, "the refused run changed the file")
    # A corrupt line inside the file (a whole line, not a torn last one): refused with its line
    # number and the file left as it was (the line and every row after it were dropped).
    second = json.loads(final[2])["index"]
    for name, line in [("resume-corrupt-line", final[2][:40] + "#" + final[2][40:]),
                       ("resume-fractional-index",
                        final[2].replace(f'"index":{second},', f'"index":{second}.5,', 1))]:
        check(line != final[2], f"{name}: the line was not changed")
        corrupt = fresh(name)
        shutil.copytree(out, corrupt)
        lines = final[:2] + [line] + final[3:]
        with open(os.path.join(corrupt, "results.jsonl"), "w") as f:
            f.write("\n".join(lines) + "\n")
        text = run([BALEKA] + GRID + ["--out", corrupt], expect=2)
        check("results.jsonl' line 3 is not a row of this sweep" in text,
              f"{name}: not refused with its line number")
        check([l for l in results_lines(corrupt) if l] == lines, f"{name}: the file was changed")


def test_lock():
    out = fresh("lock")
    first = subprocess.Popen([BALEKA] + GRID + ["--parallel", "1", "--out", out],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             env=environment())
    log = os.path.join(out, "results.jsonl")
    deadline = time.monotonic() + 120
    while not (os.path.exists(out + ".lock") and os.path.exists(log)):
        check(first.poll() is None, "the first sweep ended before the second could start")
        check(time.monotonic() < deadline, "the first sweep made no lock or results.jsonl")
        time.sleep(0.02)
    for extra in ([], ["--overwrite"]):
        start = time.monotonic()
        p = subprocess.run([BALEKA] + GRID + extra + ["--out", out], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60, env=environment())
        seconds = time.monotonic() - start
        expected = f"--out '{out}' is in use: another run (pid {first.pid}) holds '{out}.lock'"
        check(p.returncode == 2 and expected in p.stderr,
              f"the second sweep {extra} exited {p.returncode} (expected 2 with {expected!r}): "
              f"{p.stderr[-2000:]}")
        check(seconds < 10, f"the second sweep took {seconds:.1f} s to refuse")
        print(f"second sweep {' '.join(extra)}: refused in {seconds:.2f} s")
    text, _ = first.communicate(timeout=300)
    print(text[-2000:])
    check(first.returncode == 0, f"the first sweep exited {first.returncode}")
    rows = sorted(int(r["index"]) for r in table(out))
    check(rows == list(range(7)), f"the first sweep's table has rows {rows} (expected 0..6)")
    lines = [l for l in results_lines(out) if l]
    check(sorted(json.loads(l)["index"] for l in lines[1:]) == list(range(7)),
          "results.jsonl does not hold each row once")
    check(not os.path.exists(out + ".lock"), "the first sweep left its lock file")


if __name__ == "__main__":
    check(BALEKA and os.path.exists(BALEKA), "BALEKA must name the baleka program")
    check(WORK, "SWEEP_WORK must name a working directory")
    os.makedirs(WORK, exist_ok=True)
    group = sys.argv[1] if len(sys.argv) > 1 else ""
    tests = {"local": test_local, "mpi": test_mpi, "resume": test_resume, "lock": test_lock}
    check(group in tests, f"group '{group}' (expected one of {', '.join(tests)})")
    if group == "mpi":
        check(MPIEXEC and os.path.exists(MPIEXEC), "MPIEXEC must name mpirun")
    tests[group]()
    print(f"sweep:{group}: passed")
