# SPDX-License-Identifier: MIT
"""animation.html: a self-contained page (no network; its script and data inside) that draws the
planar robot of a run from the program's kinematics, and a simulation over its plan."""

import html
import json
import os

import numpy as np

from . import style as S

HERE = os.path.dirname(os.path.abspath(__file__))
MAX_FRAMES = 6000      # a 20 s run at 300 frames/s; longer runs get a coarser step
FRAME_RATE = 300.0     # data frames per second of motion (the page interpolates between them)
PLOT_POINTS = 1500     # per series of the small Y_b / X_b' plot
GRF_SCALE = 0.0005     # arrow length per newton [m/N]: 200 N is 0.1 m
POINT_ORDER = ["hip_left", "knee_left", "ankle_left", "hip_right", "knee_right", "ankle_right",
               "foot"]


def _r(a, digits=5):
    return np.round(np.asarray(a, dtype=float), digits).tolist()


def _motion_data(motion, model, t0, dt, n):
    t = motion.t
    grid = t0 + dt * np.arange(n)
    grid = np.clip(grid, t[0], t[-1])
    at = {}

    def interp(y):
        return np.interp(grid, t, y)

    # Joints: interpolate q, then the kinematics (the page only draws points).
    cols = {c: interp(motion.table[c]) for c in
            ["x_b", "y_b"] + [f"{p}{leg}" for leg in "AB" for p in
                              ("th_UL", "th_LL", "th_UR", "th_LR", "D_")]}
    pts = []
    for leg in "AB":
        lp = model.leg_points(cols["x_b"], cols["y_b"], cols[f"th_UL{leg}"], cols[f"th_LL{leg}"],
                              cols[f"th_UR{leg}"], cols[f"th_LR{leg}"], cols[f"D_{leg}"])
        pts.extend(lp[name] for name in POINT_ORDER)
    points = np.stack(pts, axis=1)  # (n, 14, 2)
    at["points"] = _r(points.reshape(n, -1))
    at["body"] = _r(np.stack([cols["x_b"], cols["y_b"]], axis=1))
    pitch, yaw = model.boom_angles(cols["x_b"], cols["y_b"])
    at["boom"] = _r(np.degrees(np.stack([pitch, yaw], axis=1)), 3)
    if motion.grf is not None:
        at["grf"] = _r(np.concatenate([np.stack([interp(motion.grf[leg][:, 0]),
                                                 interp(motion.grf[leg][:, 1])], axis=1)
                                       for leg in "AB"], axis=1), 2)
    else:
        at["grf"] = None
    # The small plot: Y_b and X_b' on the motion's own rows, decimated.
    k = max(1, len(t) // PLOT_POINTS)
    dx = motion.rate("x_b")
    if dx is None:
        dx = np.gradient(motion.table["x_b"], t)
    at["plot"] = {"t": _r(t[::k]), "y_b": _r(motion.table["y_b"][::k]), "dx_b": _r(dx[::k], 4)}
    at["label"] = motion.label
    at["t_start"], at["t_end"] = float(t[0]), float(t[-1])
    return at


def page_data(run):
    motions = [m for m in (run.plan, run.sim) if m is not None]
    t0 = min(float(m.t[0]) for m in motions)
    t1 = max(float(m.t[-1]) for m in motions)
    duration = max(t1 - t0, 1e-9)
    n = int(min(MAX_FRAMES, max(2, np.ceil(duration * FRAME_RATE) + 1)))
    dt = duration / (n - 1)
    data = {
        "title": run.title(),
        "source": os.path.basename(run.path),
        "t0": t0, "t1": t1, "dt": dt, "frames": n,
        "phases": [list(p) for p in (run.plan.phases or [])],
        "grf_scale": GRF_SCALE,
        "point_order": POINT_ORDER,
        "colours": {"links": S.LINK_COLOURS, "feet": S.FOOT_COLOURS},
        "model": run.model.json,
        "motions": [_motion_data(m, run.model, t0, dt, n) for m in motions],
    }
    return data


def render(run):
    with open(os.path.join(HERE, "animation.html"), encoding="utf-8") as f:
        template = f.read()
    with open(os.path.join(HERE, "animation.js"), encoding="utf-8") as f:
        script = f.read()
    # JSON inside <script>: a "</" would end the element early.
    payload = json.dumps(page_data(run), separators=(",", ":")).replace("</", "<\\/")
    return (template.replace("/*TITLE*/", html.escape(run.title()))
            .replace("/*DATA*/", payload)
            .replace("/*SCRIPT*/", script))


def write(run, path):
    page = render(run)
    tmp = path + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(page)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path
