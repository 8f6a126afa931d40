#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Whole `baleka pipeline` runs that must hold up: killed at random moments, and repeated.

  python3 pipeline_runs.py kill         SIGKILL a small pipeline at random moments (12 times):
                                        its output directory is absent or complete, never
                                        partial; no process of the run outlives it; the stale
                                        staging a kill leaves does not break the next run.
  python3 pipeline_runs.py determinism  the same command and seed, run twice and with 1 and 2
                                        restarts at once: commands.csv byte for byte, and every
                                        objective in summary.json, identical.
  python3 pipeline_runs.py lock         a second run on the --out of a running one (with and
                                        without --overwrite) is refused at once, naming --out,
                                        the path and the first run's pid; the first completes
                                        whole; then a run on a lock a killed run left works.

BALEKA names the program. KILL_SEED changes the kill moments (default 17: reproducible).
"""

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

BALEKA = os.environ.get("BALEKA", "")
# A pipeline small enough to run a dozen times: no search, N = 20, one stitched cycle, no plots
# (the animation is still drawn, so a kill can land in every step that writes: the solves, the
# CSVs, the MuJoCo replay, the animation and the final move).
SMALL = ["pipeline", "--speed", "1.5", "--no-search", "--nodes", "20", "--accel-nodes", "20",
         "--decel-nodes", "20", "--cycles", "1", "--no-plots"]
RESTARTS = ["--seeds", "2", "--seed", "5"]


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def run(args, out, timeout=600):
    start = time.monotonic()
    p = subprocess.run([BALEKA] + args + ["--out", out], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=timeout)
    if p.returncode != 0:
        fail(f"{' '.join(args)} --out {out} exited {p.returncode}:\n{p.stdout[-3000:]}")
    return time.monotonic() - start


def listing(directory):
    """Every file under `directory` (relative path -> size in bytes)."""
    files = {}
    for root, _, names in os.walk(directory):
        for name in names:
            path = os.path.join(root, name)
            files[os.path.relpath(path, directory)] = os.path.getsize(path)
    return files


def objectives(summary):
    """Every "objective" and "J_T" value in a summary, by its path in the JSON."""
    found = {}

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                if k in ("objective", "J_T") and isinstance(v, (int, float)):
                    found[path + "/" + k] = v
                else:
                    walk(v, path + "/" + k)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{path}[{i}]")

    walk(summary, "")
    return found


def read_summary(directory):
    with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def check_complete(directory, reference, what):
    """`directory` holds exactly the reference run's files, each parseable and whole."""
    got = listing(directory)
    if sorted(got) != sorted(reference):
        fail(f"{what}: files {sorted(got)} (expected {sorted(reference)})")
    summary = read_summary(directory)  # a torn JSON file does not parse
    if "stitched" not in summary:
        fail(f"{what}: summary.json has no 'stitched' entry")
    with open(os.path.join(directory, "commands.csv"), encoding="utf-8") as f:
        rows = sum(1 for _ in f) - 1
    if rows != summary["stitched"]["commands"]:
        fail(f"{what}: commands.csv has {rows} rows (summary.json says "
             f"{summary['stitched']['commands']})")
    for name, size in got.items():
        if size == 0:
            fail(f"{what}: {name} is empty")


def processes_mentioning(text):
    """Pids of live processes whose command line contains `text` (zombies excluded)."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
            with open(f"/proc/{pid}/stat", encoding="utf-8") as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if text in cmdline and state != "Z":
            pids.append(int(pid))
    return pids


def wait_gone(text, seconds=2):
    """True when no live process mentions `text` within `seconds` (a killed run's children die
    with it: PR_SET_PDEATHSIG; an orphan that lives on, even to finish its work, is a failure)."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if not processes_mentioning(text):
            return True
        time.sleep(0.05)
    return False


# The files a run writes, in order: a kill is triggered by one of them appearing (then a short
# random delay), so that kills land in every step, the last ones included, whatever the load.
STEPS = ["gait.csv", "acceleration.csv", "deceleration.csv", "commands.csv", "summary.json",
         "sim.csv", "sim_summary.json", "animation.html"]


def kill_at(args, out, trigger, delay):
    """Starts a run; SIGKILLs it `delay` seconds after `trigger` (a number of seconds, or a file
    name: when it appears in the run's staging or, for a new path, final directory). Returns
    True if the run finished first."""
    watch = []
    if isinstance(trigger, str):
        watch.append(os.path.join(out + ".partial", os.path.basename(out), trigger))
        if not os.path.exists(out):
            watch.append(os.path.join(out, trigger))
    p = subprocess.Popen([BALEKA] + args + ["--out", out], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    try:
        if watch:
            while p.poll() is None and not any(os.path.exists(w) for w in watch):
                time.sleep(0.005)
            p.wait(timeout=delay)
        else:
            p.wait(timeout=trigger + delay)
        return True
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGKILL)
        p.wait()
        return False


def test_kill(work):
    rng = random.Random(int(os.environ.get("KILL_SEED", "17")))
    reference_dir = os.path.join(work, "reference")
    full = run(SMALL, reference_dir)
    reference = listing(reference_dir)
    commands = open(os.path.join(reference_dir, "commands.csv"), "rb").read()
    print(f"a complete run: {full:.1f} s, {len(reference)} files")

    kept = os.path.join(work, "kept")  # replaced with --overwrite, killed mid-way
    shutil.copytree(reference_dir, kept)
    kills, finished = 12, 0
    for k in range(kills):
        # Every third kill at a moment drawn over the whole run, the others after a step's file.
        trigger = rng.uniform(0.05, full) if k % 3 == 0 else STEPS[rng.randrange(len(STEPS))]
        delay = rng.uniform(0, 0.3)
        when = f"{trigger:.2f} s" if k % 3 == 0 else f"{delay:.2f} s after {trigger}"
        fresh = os.path.join(work, f"fresh-{k}")
        overwrite = k % 2 == 0
        target = kept if overwrite else fresh
        done = kill_at(SMALL + (["--overwrite"] if overwrite else []), target, trigger, delay)
        finished += done
        if not wait_gone(target):
            fail(f"kill {k}: processes of the killed run remain: {processes_mentioning(target)}")
        state = "finished first" if done else "killed"
        if os.path.exists(target):
            check_complete(target, reference, f"kill {k} at {when} ({state})")
            if open(os.path.join(target, "commands.csv"), "rb").read() != commands:
                fail(f"kill {k}: commands.csv differs from the reference run's")
            state += ", directory complete"
        else:
            if overwrite:
                fail(f"kill {k} at {when}: --overwrite lost the existing directory")
            state += ", directory absent"
        stale = [f for f in os.listdir(work) if f.endswith(".partial")]
        print(f"kill {k:2d} at {when} ({'--overwrite' if overwrite else 'new path'}): "
              f"{state}; stale staging: {len(stale)}")
    if finished == kills:
        fail("every run finished before its kill: no kill landed inside a run")

    # The next runs to the same paths, over whatever the kills left.
    stale = [f for f in os.listdir(work) if f.endswith(".partial")]
    reused = [f[: -len(".partial")] for f in stale if not f.startswith("kept")]
    again = os.path.join(work, reused[0]) if reused else os.path.join(work, "fresh-0")
    if os.path.exists(again):
        shutil.rmtree(again)
    run(SMALL, again)
    check_complete(again, reference, f"a new run to {os.path.basename(again)}")
    run(SMALL + ["--overwrite"], kept)
    check_complete(kept, reference, "a run with --overwrite after the kills")
    left = [f for f in os.listdir(work)
            if f.endswith(".partial") and f[: -len(".partial")] in (os.path.basename(again), "kept")]
    if left:
        fail(f"staging left after successful runs: {left}")
    print(f"{kills} kills ({kills - finished} inside a run), {len(stale)} stale staging "
          "directories, every directory absent or complete; the next runs completed")


def test_determinism(work):
    results = []
    for label, threads in (("first", 1), ("second", 1), ("parallel", 2)):
        out = os.path.join(work, label)
        seconds = run(SMALL + ["--no-simulate", "--no-animation"] + RESTARTS +
                      ["--parallel", str(threads)], out)
        with open(os.path.join(out, "commands.csv"), "rb") as f:
            results.append((label, threads, f.read(), objectives(read_summary(out))))
        print(f"{label}: {threads} at once, {seconds:.1f} s, {len(results[-1][3])} objectives")
    _, _, commands, objs = results[0]
    if len(objs) < 4:
        fail(f"summary.json holds only {len(objs)} objectives: {objs}")
    for label, threads, c, o in results[1:]:
        if c != commands:
            fail(f"commands.csv of the {label} run ({threads} at once) differs from the first's")
        if o != objs:
            diff = {k: (objs.get(k), o.get(k)) for k in set(objs) | set(o) if objs.get(k) != o.get(k)}
            fail(f"objectives of the {label} run differ from the first's: {diff}")
    print(f"3 runs: commands.csv ({len(commands)} bytes) and {len(objs)} objectives identical")


def wait_for(path, process, what, limit=120):
    deadline = time.monotonic() + limit
    while not os.path.exists(path):
        if process.poll() is not None:
            fail(f"{what} ended (exit {process.returncode}) before {path} appeared")
        if time.monotonic() > deadline:
            fail(f"{path} did not appear within {limit} s")
        time.sleep(0.02)


def check_whole(directory, what):
    summary = read_summary(directory)
    with open(os.path.join(directory, "commands.csv"), encoding="utf-8") as f:
        rows = sum(1 for _ in f) - 1
    if rows != summary["stitched"]["commands"]:
        fail(f"{what}: commands.csv has {rows} rows (summary.json says "
             f"{summary['stitched']['commands']})")


def test_lock(work):
    args = SMALL + ["--no-simulate", "--no-animation"]
    out = os.path.join(work, "run")
    first = subprocess.Popen([BALEKA] + args + ["--out", out], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    wait_for(out + ".lock", first, "the first run")
    for extra in ([], ["--overwrite"]):
        start = time.monotonic()
        p = subprocess.run([BALEKA] + args + extra + ["--out", out], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60)
        seconds = time.monotonic() - start
        expected = f"--out '{out}' is in use: another run (pid {first.pid}) holds '{out}.lock'"
        if p.returncode != 2 or expected not in p.stderr:
            fail(f"the second run {extra} exited {p.returncode} (expected 2 with \"{expected}\"):"
                 f"\n{p.stderr[-2000:]}")
        if seconds > 10:
            fail(f"the second run took {seconds:.1f} s to refuse (expected at once)")
        print(f"second run {' '.join(extra) or '(new path)'}: refused in {seconds:.2f} s: "
              f"{p.stderr.strip().splitlines()[-1]}")
    text, _ = first.communicate(timeout=600)
    if first.returncode != 0:
        fail(f"the first run exited {first.returncode}:\n{text[-3000:]}")
    check_whole(out, "the first run")
    for left in (out + ".lock", out + ".partial"):
        if os.path.exists(left):
            fail(f"the first run left {left}")
    print("the first run completed whole; no lock or staging left")
    # `simulate --out DIR` holds DIR the same way (30 s of hold after the commands keep it busy).
    sim = os.path.join(work, "sim")
    sim_args = ["simulate", "--commands", os.path.join(out, "commands.csv"), "--hold", "30",
                "--no-plots", "--no-animation", "--out", sim]
    first_sim = subprocess.Popen([BALEKA] + sim_args, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True)
    wait_for(sim + ".lock", first_sim, "the first simulate")
    p = subprocess.run([BALEKA] + sim_args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=60)
    expected = f"--out '{sim}' is in use: another run (pid {first_sim.pid}) holds '{sim}.lock'"
    if p.returncode != 2 or expected not in p.stderr:
        fail(f"the second simulate exited {p.returncode} (expected 2 with \"{expected}\"):"
             f"\n{p.stderr[-2000:]}")
    text, _ = first_sim.communicate(timeout=600)
    if first_sim.returncode != 0:
        fail(f"the first simulate exited {first_sim.returncode}:\n{text[-3000:]}")
    for name in ("sim.csv", "sim_summary.json"):
        if not os.path.isfile(os.path.join(sim, name)):
            fail(f"the first simulate did not write {name}")
    if os.path.exists(sim + ".lock"):
        fail(f"the first simulate left {sim}.lock")
    print("a second simulate on the same --out was refused; the first completed")
    # A killed run's lock file does not block the next run (the kernel dropped the lock).
    again = os.path.join(work, "again")
    killed = subprocess.Popen([BALEKA] + args + ["--out", again], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    wait_for(again + ".lock", killed, "the run to kill")
    killed.send_signal(signal.SIGKILL)
    killed.wait()
    if not os.path.exists(again + ".lock"):
        fail("the killed run left no lock file (nothing tested)")
    run(args, again)
    check_whole(again, "the run after a kill")
    print("a run on the lock file a killed run left completed")


def main():
    groups = {"kill": test_kill, "determinism": test_determinism, "lock": test_lock}
    if len(sys.argv) != 2 or sys.argv[1] not in groups:
        print(__doc__, file=sys.stderr)
        return 2
    if not BALEKA or not os.access(BALEKA, os.X_OK):
        print(f"error: BALEKA is '{BALEKA}' (expected the baleka program)", file=sys.stderr)
        return 2
    work = tempfile.mkdtemp(prefix=f"collo-{sys.argv[1]}-")
    try:
        groups[sys.argv[1]](work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
