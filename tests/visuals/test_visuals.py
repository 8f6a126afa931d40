#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Tests of scripts/baleka_plots.py: the plots, bad inputs, and the animation in a real headless
browser (Chromium). Run by ctest (tests/CMakeLists.txt) as

  /usr/bin/python3 tests/visuals/test_visuals.py GROUP    # GROUP: plots, bad_input, browser, program

The fixture tests/visuals/run/ is a real pipeline run (make_fixture.py says how it was made).
Without matplotlib or Chromium a group is skipped (exit 77) unless CI is set, where it fails.
"""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "scripts", "baleka_plots.py")
FIXTURE = os.path.join(HERE, "run")
PYTHON = "/usr/bin/python3"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
SKIP = 77

FIGURES = ["states", "rates", "torques", "torque_speed", "grf", "feet", "contact_order",
           "phase_plots"]
FOOT_RGB = {"A": (0x00, 0x9E, 0x73), "B": (0xCC, 0x79, 0xA7)}  # scripts/baleka_viz/style.py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(ROOT, "scripts"))


def run_script(*args, timeout=120):
    p = subprocess.run([PYTHON, SCRIPT, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def read_csv(path):
    with open(path) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    rows = [ln.split(",") for ln in lines[1:] if ln]
    cols = {}
    for i, h in enumerate(header):
        try:
            cols[h] = [float(r[i]) for r in rows]
        except ValueError:
            cols[h] = [r[i] for r in rows]
    return cols


def interp(t, ts, ys):
    import numpy as np
    return float(np.interp(t, ts, ys))


def copy_fixture(tmp):
    d = os.path.join(tmp, "run")
    shutil.copytree(FIXTURE, d)
    return d


def make_sim(run_dir, sim_dir, duration=None, rate=1000.0, plan_entry="file"):
    """A synthetic simulation of the plan: stitched.csv resampled at `rate` and perturbed (the
    format docs/visuals.md asks of sim.csv). With `duration`, the plan's motion is repeated (x_b
    shifted) to that length. sim_summary.json's "plan" names the plan file, as `baleka simulate`
    writes it (plan_entry "file"), or its directory ("directory")."""
    import numpy as np
    st = read_csv(os.path.join(run_dir, "stitched.csv"))
    names = [h for h in st if h not in ("t", "phase")]
    t = np.array(st["t"])
    T = t[-1] - t[0]
    end = duration if duration else T
    grid = np.arange(0, end, 1.0 / rate)
    os.makedirs(sim_dir, exist_ok=True)
    with open(os.path.join(sim_dir, "sim.csv"), "w") as f:
        f.write("t," + ",".join(names) + ",GRF_xA,GRF_yA,GRF_xB,GRF_yB\n")
        cycle = np.floor(grid / T)
        local = grid - cycle * T
        cols = []
        for n in names:
            y = np.interp(local, t, st[n])
            if n == "x_b":
                y = y + cycle * st["x_b"][-1]
            if n == "y_b":
                y = y + 0.01 * np.sin(2 * math.pi * grid)  # the simulation drifts from the plan
            cols.append(y)
        grf = [np.zeros_like(grid), 80 + 10 * np.sin(grid), np.zeros_like(grid),
               np.zeros_like(grid)]
        data = np.column_stack([grid] + cols + grf)
        np.savetxt(f, data, delimiter=",", fmt="%.7g")
    with open(os.path.join(sim_dir, "sim_summary.json"), "w") as f:
        plan = run_dir if plan_entry == "directory" else os.path.join(run_dir, "stitched.csv")
        json.dump({"plan": os.path.abspath(plan), "duration": float(end)}, f)
    return sim_dir


def png_stats(path):
    import matplotlib.image as mpimg
    import numpy as np
    img = mpimg.imread(path)
    rgb = img[..., :3]
    ink = np.mean(np.any(rgb < 0.9, axis=-1))
    colours = len(np.unique((rgb * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    return img.shape, ink, colours


class Plots(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="baleka-plots-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check_figures(self, plots_dir, names):
        for name in names:
            png, svg = (os.path.join(plots_dir, f"{name}.{ext}") for ext in ("png", "svg"))
            self.assertTrue(os.path.isfile(png), png)
            self.assertTrue(os.path.isfile(svg), svg)
            shape, ink, colours = png_stats(png)
            self.assertGreater(shape[0], 100, f"{png}: {shape}")
            self.assertGreater(shape[1], 400, f"{png}: {shape}")
            # Axes, labels and curves: a blank or single-colour image fails.
            self.assertGreater(ink, 0.01, f"{png}: only {ink:.3%} drawn")
            self.assertGreater(colours, 20, f"{png}: {colours} colours")
            with open(svg) as f:
                text = f.read()
            self.assertIn("<svg", text)
            self.assertGreater(text.count("<path"), 10, f"{svg}: too few paths")
            self.assertIn("Baleka II", text, f"{svg}: no title")

    def test_pipeline_directory(self):
        run = copy_fixture(self.tmp)
        rc, out, err = run_script(run)
        self.assertEqual(rc, 0, err)
        plots_dir = os.path.join(run, "plots")
        self.assertIn(f"plots in {plots_dir}/", out)
        self.check_figures(plots_dir, FIGURES)
        self.assertFalse(os.path.exists(os.path.join(plots_dir, "plan_vs_sim.png")),
                         "an overlay without a simulation")
        with open(os.path.join(plots_dir, "torques.svg")) as f:
            svg = f.read()
        self.assertIn("N m", svg)  # units on the labels
        for phase in ("acceleration", "steady", "deceleration"):
            self.assertIn(phase, svg, "phase boundaries labelled")
        with open(os.path.join(plots_dir, "torque_speed.svg")) as f:
            svg = f.read()
        self.assertIn("eqs. 20-22", svg)
        for title in ("acceleration", "steady (half gait)", "deceleration"):
            self.assertIn(title, svg, "one torque-speed panel per phase (figs. 29-31)")
        html = os.path.join(run, "animation.html")
        self.assertTrue(os.path.isfile(html))
        with open(html) as f:
            page = f.read()
        # Self-contained: no external script, style or image.
        for ref in ("<script src", "<link", "http://", "https://", "<img"):
            self.assertNotIn(ref, page)
        self.assertEqual(sorted(f for f in os.listdir(run) if ".partial" in f or ".tmp" in f), [])

    def test_searched_orders_in_contact_diagram(self):
        run = copy_fixture(self.tmp)
        summary = os.path.join(run, "summary.json")
        with open(summary) as f:
            j = json.load(f)
        j["search"] = [{"label": "setup 1", "A": "#" * 10 + "." * 10, "B": "." * 12 + "#" * 8},
                       {"label": "setup 2", "A": "#" * 8 + "." * 12, "B": "." * 10 + "#" * 10}]
        with open(summary, "w") as f:
            json.dump(j, f)
        rc, out, err = run_script(run, "--only", "contact_order", "--no-animation")
        self.assertEqual(rc, 0, err)
        with open(os.path.join(run, "plots", "contact_order.svg")) as f:
            svg = f.read()
        for label in ("selected", "setup 1", "setup 2"):
            self.assertIn(label, svg)

    def test_single_task_csv(self):
        src = os.path.join(self.tmp, "gait.csv")
        shutil.copy(os.path.join(FIXTURE, "gait.csv"), src)
        shutil.copy(os.path.join(FIXTURE, "model.json"), os.path.join(self.tmp, "gait.model.json"))
        rc, out, err = run_script(src)
        self.assertEqual(rc, 0, err)
        self.check_figures(os.path.join(self.tmp, "gait-plots"), FIGURES)
        self.assertTrue(os.path.isfile(os.path.join(self.tmp, "gait-animation.html")))

    def test_simulation_overlay(self):
        run = copy_fixture(self.tmp)
        sim = make_sim(run, os.path.join(run, "sim"))
        rc, out, err = run_script(sim)
        self.assertEqual(rc, 0, err)
        self.check_figures(os.path.join(sim, "plots"), FIGURES + ["plan_vs_sim"])
        with open(os.path.join(sim, "plots", "plan_vs_sim.svg")) as f:
            self.assertIn("simulation", f.read())
        self.assertTrue(os.path.isfile(os.path.join(sim, "animation.html")))
        # A summary whose "plan" is the run's directory is read the same way.
        sim_d = make_sim(run, os.path.join(run, "sim_d"), plan_entry="directory")
        rc, out, err = run_script(sim_d, "--only", "plan_vs_sim", "--no-animation")
        self.assertEqual(rc, 0, err)
        self.assertTrue(os.path.isfile(os.path.join(sim_d, "plots", "plan_vs_sim.svg")))
        # The same with --sim on the plan's directory.
        rc, out, err = run_script(run, "--sim", sim, "--out", os.path.join(self.tmp, "p2"))
        self.assertEqual(rc, 0, err)
        self.assertTrue(os.path.isfile(os.path.join(self.tmp, "p2", "plan_vs_sim.png")))
        # A sim.csv beside the plan's own files is overlaid too.
        shutil.copy(os.path.join(sim, "sim.csv"), os.path.join(run, "sim.csv"))
        rc, out, err = run_script(run, "--only", "plan_vs_sim", "--no-animation")
        self.assertEqual(rc, 0, err)
        self.assertTrue(os.path.isfile(os.path.join(run, "plots", "plan_vs_sim.svg")))

    def test_kinematics_match_the_program(self):
        """The scripts' forward kinematics with model.json reproduce the program's foot positions
        (PF columns of write_solution_csv)."""
        import numpy as np
        from baleka_viz.runs import Model, read_csv as rc
        model = Model(os.path.join(FIXTURE, "model.json"))
        for name in ("acceleration.csv", "gait.csv", "deceleration.csv"):
            table = rc(os.path.join(FIXTURE, name))
            legs = model.legs(table)
            for leg in "AB":
                err = np.max(np.abs(legs[leg]["foot"] - np.stack(
                    [table[f"PF_x{leg}"], table[f"PF_y{leg}"]], axis=-1)))
                self.assertLess(err, 1e-5, f"{name} foot {leg}")
                # The five-bar closes: LL's end meets LR's ankle point.
                gap = np.max(np.linalg.norm(legs[leg]["ankle_left"] - legs[leg]["ankle_right"],
                                            axis=-1))
                self.assertLess(gap, 1e-3, f"{name} leg {leg} closure")

    def test_colours_survive_greyscale(self):
        """Quantities drawn together differ in lightness (and in line style or marker)."""
        from baleka_viz import style as S

        def grey(hex_colour):
            r, g, b = (int(hex_colour[i:i + 2], 16) / 255 for i in (1, 3, 5))
            return 0.299 * r + 0.587 * g + 0.114 * b

        feet = [grey(S.FOOT_COLOURS[f]) for f in "AB"]
        self.assertGreater(abs(feet[0] - feet[1]), 0.1)
        self.assertNotEqual(S.LEG_STYLES["A"], S.LEG_STYLES["B"])
        # The four links of a leg, drawn in one panel: four greys.
        links = ["UL", "LL", "UR", "LR"]
        for i, a in enumerate(links):
            for b in links[i + 1:]:
                self.assertGreater(abs(grey(S.LINK_COLOURS[a]) - grey(S.LINK_COLOURS[b])), 0.1,
                                   (a, b))
        self.assertEqual(len(set(S.LINK_MARKERS.values())), 4)

    def test_twenty_seconds_in_a_few_seconds(self):
        run = copy_fixture(self.tmp)
        sim = make_sim(run, os.path.join(run, "sim"), duration=20.0)
        start = time.monotonic()
        rc, out, err = run_script(sim)
        seconds = time.monotonic() - start
        self.assertEqual(rc, 0, err)
        print(f"plots and animation of a 20 s simulation (20000 rows) and its plan: "
              f"{seconds:.1f} s", file=sys.stderr)
        self.assertLess(seconds, 30, "docs/visuals.md promises a few seconds")
        self.assertLess(os.path.getsize(os.path.join(sim, "animation.html")), 8e6)


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="baleka-bad-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_nothing_left(self, where):
        left = [f for f in os.listdir(where)
                if "plots" in f or f.endswith(".html") or ".partial" in f or f.endswith(".tmp")]
        self.assertEqual(left, [], f"partial output in {where}")

    def assert_fails(self, target, names, *extra):
        rc, out, err = run_script(target, *extra)
        self.assertNotEqual(rc, 0, out)
        self.assertEqual(rc, 2, err)
        self.assertIn(names, err)
        self.assertTrue(err.startswith("error: "), err)
        return err

    def test_missing_csv(self):
        missing = os.path.join(self.tmp, "high-drop.csv")
        self.assert_fails(missing, missing)
        self.assert_nothing_left(self.tmp)

    def test_empty_directory(self):
        empty = os.path.join(self.tmp, "empty")
        os.mkdir(empty)
        err = self.assert_fails(empty, empty)
        self.assertIn("no run outputs", err)
        self.assert_nothing_left(empty)

    def test_malformed_csv_in_run(self):
        run = copy_fixture(self.tmp)
        path = os.path.join(run, "gait.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        lines[5] = lines[5].replace(",", ",abc,", 1).rsplit(",", 1)[0]  # a word, same width
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        err = self.assert_fails(run, path)
        self.assertIn("line 6", err)
        self.assertIn("'abc' is not a number", err)
        self.assert_nothing_left(run)

    def test_truncated_csv(self):
        run = copy_fixture(self.tmp)
        path = os.path.join(run, "stitched.csv")
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text[: len(text) // 2])  # cut inside a row
        err = self.assert_fails(run, path)
        self.assertIn("fields", err)
        self.assert_nothing_left(run)

    def test_header_only_and_missing_columns(self):
        path = os.path.join(self.tmp, "task.csv")
        shutil.copy(os.path.join(FIXTURE, "model.json"), os.path.join(self.tmp, "task.model.json"))
        with open(path, "w") as f:
            f.write("t,node,x_b\n")
        self.assert_fails(path, path)
        with open(path, "w") as f:
            f.write("t,node,x_b\n0,0,0\n0.1,1,0.1\n")
        err = self.assert_fails(path, path)
        self.assertIn("y_b", err)
        self.assert_nothing_left(self.tmp)

    def test_missing_model(self):
        run = copy_fixture(self.tmp)
        os.remove(os.path.join(run, "model.json"))
        self.assert_fails(run, os.path.join(run, "model.json"))
        self.assert_nothing_left(run)

    def test_bad_simulation_keeps_old_plots(self):
        run = copy_fixture(self.tmp)
        rc, _, err = run_script(run, "--no-animation", "--only", "torques")
        self.assertEqual(rc, 0, err)
        before = sorted(os.listdir(os.path.join(run, "plots")))
        sim = os.path.join(self.tmp, "sim")
        os.mkdir(sim)
        with open(os.path.join(sim, "sim.csv"), "w") as f:
            f.write("t,x_b,y_b\n0,0,0.3\n0.001,nan,0.3\n")
        err = self.assert_fails(run, os.path.join(sim, "sim.csv"), "--sim", sim)
        self.assertIn("not finite", err)
        self.assertEqual(sorted(os.listdir(os.path.join(run, "plots"))), before)
        self.assertFalse(os.path.exists(os.path.join(run, "animation.html")))


class Browser(unittest.TestCase):
    """The animation in headless Chromium: what is drawn where, at a given t."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="baleka-browser-")
        cls.run_dir = copy_fixture(cls.tmp)
        rc, out, err = run_script(cls.run_dir, "--no-plots")
        assert rc == 0, err
        cls.page = os.path.join(cls.run_dir, "animation.html")
        cls.acc = read_csv(os.path.join(cls.run_dir, "acceleration.csv"))
        cls.stitched = read_csv(os.path.join(cls.run_dir, "stitched.csv"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def chromium(self, url, *mode):
        profile = tempfile.mkdtemp(prefix="chromium-", dir=self.tmp)
        cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking", "--disable-component-update",
               "--disable-sync", "--hide-scrollbars", "--force-device-scale-factor=1",
               "--enable-logging=stderr", "--v=0", f"--user-data-dir={profile}",
               "--window-size=1000,760", *mode, url]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr[-2000:])
        # The page's console (Chromium logs every message as INFO:CONSOLE, errors included):
        # the page logs nothing, so any line is a fault.
        console = [ln for ln in p.stderr.splitlines() if ":CONSOLE" in ln]
        if getattr(self, "expect_console", False):
            self.console = console
        else:
            self.assertEqual(console, [], "the page logged messages")
        return p.stdout

    def status(self, query, *flags):
        dom = self.chromium(f"file://{self.page}?{query}", "--dump-dom", *flags)
        start = dom.index('<pre id="status">') + len('<pre id="status">')
        s = json.loads(dom[start:dom.index("</pre>", start)].replace("&quot;", '"'))
        self.assertEqual(s["errors"], [])
        self.assertTrue(s["ready"])
        return s

    def screenshot(self, query, name):
        path = os.path.join(self.tmp, name)
        self.chromium(f"file://{self.page}?{query}", f"--screenshot={path}")
        import matplotlib.image as mpimg
        return (mpimg.imread(path)[..., :3] * 255).round().astype(int)

    @staticmethod
    def marker_centre(img, rgb, tol=6):
        import numpy as np
        mask = np.all(np.abs(img - np.array(rgb)) <= tol, axis=-1)
        ys, xs = np.nonzero(mask)
        return (float(xs.mean()), float(ys.mean()), int(mask.sum())) if len(xs) else None

    def expected_feet(self, s, t):
        """Screen positions of the feet from the CSV at t (acceleration.csv's PF columns: the
        stitched motion's first phase is that solution unshifted), through the page's view."""
        acc = self.acc
        camera = interp(t, acc["t"], acc["x_b"])
        self.assertAlmostEqual(s["view"]["camera"], camera, delta=1e-3)
        out = {}
        for leg in "AB":
            x = interp(t, acc["t"], acc[f"PF_x{leg}"])
            y = interp(t, acc["t"], acc[f"PF_y{leg}"])
            out[leg] = (s["canvas"]["left"] + s["view"]["centre_px"] +
                        s["view"]["scale"] * (x - camera),
                        s["canvas"]["top"] + s["view"]["ground_px"] - s["view"]["scale"] * y)
        return out

    def test_feet_drawn_where_the_csv_puts_them(self):
        for t in (0.12, 0.25):
            s = self.status(f"t={t}")
            self.assertAlmostEqual(s["t"], t)
            img = self.screenshot(f"t={t}", f"t{t}.png")
            expected = self.expected_feet(s, t)
            for leg in "AB":
                found = self.marker_centre(img, FOOT_RGB[leg])
                self.assertIsNotNone(found, f"no marker of foot {leg} at t = {t}")
                ex, ey = expected[leg]
                self.assertGreater(found[2], 30, f"foot {leg} marker too small")
                self.assertLess(math.hypot(found[0] - ex, found[1] - ey), 3.0,
                                f"foot {leg} at t = {t}: drawn at {found[:2]}, the CSV puts it "
                                f"at ({ex:.1f}, {ey:.1f})")

    def test_grf_arrow_to_scale(self):
        """In gait 1a's stance of foot A, its GRF arrow (drawn at 75 % opacity) ends where
        gait.csv's GRF at that local time puts it: 200 N is 0.1 m."""
        import numpy as np
        gait = read_csv(os.path.join(self.run_dir, "gait.csv"))
        st = self.stitched
        start = next(t for t, ph in zip(st["t"], st["phase"]) if ph == "gait 1a")
        tau = 0.12
        t = start + tau
        gx = interp(tau, gait["t"], np.subtract(gait["GRF_x+A"], gait["GRF_x-A"]))
        gy = interp(tau, gait["t"], gait["GRF_yA"])
        self.assertGreater(gy, 50, "the fixture's foot A is in stance there")
        s = self.status(f"t={t}")
        img = self.screenshot(f"t={t}", "grf.png")
        scale = 0.0005 * s["view"]["scale"]  # px per N (GRF_SCALE of baleka_viz/animation.py)
        foot = np.array(s["feet"]["A"]) + [s["canvas"]["left"], s["canvas"]["top"]]
        blend = 0.75 * np.array(FOOT_RGB["A"]) + 0.25 * 255
        mask = np.all(np.abs(img - blend) <= 10, axis=-1)
        ys, xs = np.nonzero(mask)
        self.assertGreater(len(xs), 20, "no GRF arrow of foot A")
        d = np.hypot(xs - foot[0], ys - foot[1])
        k = int(np.argmax(d))
        tip = np.array([xs[k], ys[k]])
        expected = foot + scale * np.array([gx, -gy])
        self.assertLess(np.linalg.norm(tip - expected), 4.0,
                        f"arrow tip at {tip}, GRF ({gx:.1f}, {gy:.1f}) N puts it at {expected}")

    def test_scrubbing_changes_the_frame(self):
        import numpy as np
        t0, t1 = self.stitched["t"][0], self.stitched["t"][-1]
        a = self.status("scrub=0.1")
        b = self.status("scrub=0.6")
        self.assertAlmostEqual(a["t"], t0 + 0.1 * (t1 - t0), places=6)
        self.assertAlmostEqual(b["t"], t0 + 0.6 * (t1 - t0), places=6)
        ia = self.screenshot("scrub=0.1", "s1.png")
        ib = self.screenshot("scrub=0.6", "s2.png")
        c = a["canvas"]
        region = (slice(int(c["top"]), int(c["top"] + c["height"])),
                  slice(int(c["left"]), int(c["left"] + c["width"])))
        changed = np.mean(np.any(ia[region] != ib[region], axis=-1))
        self.assertGreater(changed, 0.01, "the robot did not move between the two times")
        fa, fb = self.marker_centre(ia, FOOT_RGB["A"]), self.marker_centre(ib, FOOT_RGB["A"])
        self.assertGreater(math.hypot(fa[0] - fb[0], fa[1] - fb[1]), 2.0)

    def test_play_and_speed(self):
        """?play=1 runs the clock (on Chromium's virtual time); the playback speed scales the
        time that playing for 400 ms advances (?step=400, the page's own step of playing)."""
        t0 = self.stitched["t"][0]
        s = self.status("play=1", "--virtual-time-budget=1000")
        self.assertTrue(s["playing"])
        self.assertGreater(s["t"], t0, "playing did not advance the time")
        for speed in (0.1, 0.5, 2):
            s = self.status(f"speed={speed}&step=400")
            self.assertEqual(s["speed"], speed)
            self.assertAlmostEqual(s["t"] - t0, 0.4 * speed, places=9)

    def test_a_broken_page_is_caught(self):
        """The checks above can fail: a page whose script throws reports it in #status and on
        the console."""
        broken = os.path.join(self.run_dir, "broken.html")
        with open(self.page) as f:
            page = f.read()
        with open(broken, "w") as f:
            f.write(page.replace("</body>", "<script>window.baleka.setTime(NaN); nope();"
                                            "</script></body>"))
        self.expect_console = True
        try:
            dom = self.chromium(f"file://{broken}?t=0.1", "--dump-dom")
        finally:
            self.expect_console = False
        start = dom.index('<pre id="status">') + len('<pre id="status">')
        s = json.loads(dom[start:dom.index("</pre>", start)].replace("&quot;", '"'))
        self.assertTrue(any("nope" in e for e in s["errors"]), s["errors"])
        self.assertTrue(any("nope" in ln for ln in self.console), self.console)

    def test_plan_and_simulation_together(self):
        sim = make_sim(self.run_dir, os.path.join(self.run_dir, "sim"))
        rc, out, err = run_script(sim, "--no-plots")
        self.assertEqual(rc, 0, err)
        page = os.path.join(sim, "animation.html")
        dom = self.chromium(f"file://{page}?t=0.2", "--dump-dom")
        start = dom.index('<pre id="status">') + len('<pre id="status">')
        s = json.loads(dom[start:dom.index("</pre>", start)].replace("&quot;", '"'))
        self.assertEqual(s["errors"], [])
        self.assertEqual((s["solid"], s["ghost"]), ("simulation", "plan"))
        # The simulation's body is 10 mm * sin(2 pi t) above the plan's: the solid robot's body
        # is drawn that far above where the plan puts it.
        y_plan = interp(0.2, self.stitched["t"], self.stitched["y_b"])
        y_sim = y_plan + 0.01 * math.sin(2 * math.pi * 0.2)
        self.assertAlmostEqual(s["body"][1], s["view"]["ground_px"] - s["view"]["scale"] * y_sim,
                               delta=1.0)


class Program(unittest.TestCase):
    """The program writes model.json, the plots and the animation with its run, and a failure
    to plot does not fail a solved run."""

    BALEKA = os.environ.get("BALEKA", "")

    def setUp(self):
        if not os.path.isfile(self.BALEKA):
            self.skipTest("BALEKA (the program) not given")
        self.tmp = tempfile.mkdtemp(prefix="baleka-program-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def baleka(self, *args, env=None):
        e = dict(os.environ, **(env or {}))
        return subprocess.run([self.BALEKA, *args], capture_output=True, text=True, timeout=300,
                              env=e)

    def test_task_writes_its_visuals(self):
        out = os.path.join(self.tmp, "high-drop.csv")
        p = self.baleka("high-drop", "--nodes", "10", "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        stem = os.path.join(self.tmp, "high-drop")
        self.assertIn(f"plots in {stem}-plots/", p.stdout)
        self.assertIn(f"animation in {stem}-animation.html", p.stdout)
        with open(stem + ".model.json") as f:
            model = json.load(f)
        self.assertEqual(model["motor"]["torque_limit"], 30.0)
        for name in FIGURES:
            self.assertTrue(os.path.isfile(os.path.join(stem + "-plots", name + ".png")), name)
        self.assertTrue(os.path.isfile(stem + "-animation.html"))

    def test_stitch_writes_plots_into_its_directory(self):
        out = os.path.join(self.tmp, "out")
        p = self.baleka("stitch", "--speed", "1.5", "--nodes", "20", "--accel-nodes", "20",
                        "--decel-nodes", "20", "--cycles", "1", "--rate", "100", "--out", out,
                        "--no-animation")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"plots in {out}/plots/", p.stdout)
        for name in FIGURES:
            self.assertTrue(os.path.isfile(os.path.join(out, "plots", name + ".svg")), name)
        self.assertTrue(os.path.isfile(os.path.join(out, "model.json")))
        self.assertFalse(os.path.exists(os.path.join(out, "animation.html")))

    def test_json_stays_alone_on_stdout(self):
        out = os.path.join(self.tmp, "j.csv")
        p = self.baleka("high-drop", "--nodes", "10", "--out", out, "--json", "--no-animation")
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.splitlines()
        self.assertEqual(len(lines), 1, p.stdout)
        self.assertEqual(json.loads(lines[0])["status"], "Solve_Succeeded")
        self.assertIn("plots in", p.stderr)

    def test_no_plots_no_animation(self):
        out = os.path.join(self.tmp, "low.csv")
        p = self.baleka("high-drop", "--nodes", "10", "--out", out, "--no-plots",
                        "--no-animation")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["low.csv", "low.model.json"])

    def test_missing_script_is_reported_and_the_run_stands(self):
        out = os.path.join(self.tmp, "hd.csv")
        p = self.baleka("high-drop", "--nodes", "10", "--out", out,
                        env={"BALEKA_PLOTS_SCRIPT": "/nonexistent/baleka_plots.py"})
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("the plotting script '/nonexistent/baleka_plots.py' is missing", p.stderr)
        self.assertTrue(os.path.isfile(out))


GROUPS = {"plots": [Plots], "bad_input": [BadInput], "browser": [Browser], "program": [Program]}


def missing_dependency(group):
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        return f"{PYTHON} has no matplotlib/numpy ({e}); install python3-matplotlib"
    if group == "browser" and not os.path.exists(CHROMIUM):
        return "no chromium; install it (scripts/install-deps.sh)"
    return None


if __name__ == "__main__":
    group = sys.argv[1] if len(sys.argv) > 1 else "plots"
    why = missing_dependency(group)
    if why:
        if os.environ.get("CI"):
            print(f"FAIL: {why} (CI must run this test)")
            sys.exit(1)
        print(f"SKIP: {why}")
        sys.exit(SKIP)
    suite = unittest.TestSuite()
    for cls in GROUPS[group]:
        suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(cls))
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    sys.exit(0 if result.wasSuccessful() else 1)
