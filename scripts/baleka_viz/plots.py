# SPDX-License-Identifier: MIT
"""The dissertation's figures (chapters 5 and 6) from a run, as PNG and SVG."""

import multiprocessing as mp
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

from . import style as S  # noqa: E402
from .runs import contact_from_table, phase_kind  # noqa: E402

MAX_POINTS = 1500  # per line: a 20 s simulation at 1 kHz is decimated, a plan never is

plt.rcParams.update({
    "font.size": 9, "axes.titlesize": 10, "axes.labelsize": 9, "legend.fontsize": 8,
    "axes.grid": True, "grid.alpha": 0.3, "svg.fonttype": "none", "figure.dpi": 100,
    "lines.linewidth": S.PLAN_WIDTH,
})


def _every(n):
    return max(1, n // MAX_POINTS)


def _line(ax, t, y, label=None, sim=False, markevery=None, **style):
    k = _every(len(t))
    style = dict(style)
    if sim:
        # One legend entry says "dotted: simulation" (_legend); the plan's entries name the lines.
        style.update(linestyle=S.SIM_STYLE, linewidth=S.SIM_WIDTH, marker=None)
        label = None
        ax.baleka_sim = True
    if style.get("marker"):
        style.setdefault("markevery", markevery or max(1, len(t[::k]) // 12))
    ax.plot(t[::k], y[::k], label=label, **style)


def _shade_phases(ax, spans, label=True):
    if not spans:
        return
    for kind, t0, t1 in spans:
        fill = S.PHASE_FILLS.get(kind)
        if fill and fill != "#FFFFFF":
            ax.axvspan(t0, t1, color=fill, zorder=0, linewidth=0)
    for kind, t0, t1 in spans[1:]:
        ax.axvline(t0, color="#444444", linewidth=0.6, linestyle=(0, (4, 2)), zorder=1)
    if label:
        ymax = ax.get_ylim()[1]
        merged = []
        for kind, t0, t1 in spans:
            if merged and merged[-1][0] == kind:
                merged[-1][2] = t1
            else:
                merged.append([kind, t0, t1])
        x0, x1 = ax.get_xlim()
        for kind, t0, t1 in merged:
            if t1 - t0 < 0.1 * (x1 - x0):  # too narrow for its name (a long simulation)
                continue
            ax.text(0.5 * (t0 + t1), ymax, kind, ha="center", va="bottom", fontsize=7,
                    color="#333333")


def _legend(ax, **kw):
    handles, labels = ax.get_legend_handles_labels()
    if getattr(ax, "baleka_sim", False):
        handles.append(Line2D([], [], color="#444444", linestyle=S.SIM_STYLE,
                              linewidth=S.SIM_WIDTH))
        labels.append("simulation (dotted)")
    if handles:
        ax.legend(handles, labels, loc=kw.pop("loc", "best"), ncol=kw.pop("ncol", 1),
                  framealpha=0.85, **kw)


class Writer:
    """Saves each figure as NAME.png and NAME.svg into a directory, and lists them."""

    def __init__(self, directory, formats=("png", "svg"), dpi=100):
        self.directory = directory
        self.formats = formats
        self.dpi = dpi
        self.files = []

    def save(self, fig, name, **margins):
        # Fixed margins: a "tight" bounding box draws every figure twice (half the time).
        layout = dict(left=0.1, right=0.98, bottom=0.07, top=0.92, hspace=0.22, wspace=0.3)
        layout.update(margins)
        fig.subplots_adjust(**layout)
        for fmt in self.formats:
            path = os.path.join(self.directory, f"{name}.{fmt}")
            fig.savefig(path, dpi=self.dpi)
            self.files.append(path)
        plt.close(fig)


def _motions(run):
    return [m for m in (run.plan, run.sim) if m is not None]


def _coordinates(run, w, rates):
    """The body's position and each leg's link angles over time (rates: their derivatives)."""
    kind = "rates" if rates else "states"
    symbol = (lambda n: "d" + n) if rates else (lambda n: n)
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for m in _motions(run):
        sim = m is run.sim
        values = m.rate if rates else m.q
        for name, ax in (("x_b", axes[0]), ("y_b", axes[1])):
            v = values(name)
            if v is not None:
                c, ls, _ = S.BODY[name]
                _line(ax, m.t, v, S.SYMBOLS[symbol(name)], sim, color=c, linestyle=ls)
        for ax, leg in ((axes[2], "A"), (axes[3], "B")):
            for link in ("UL", "LL", "UR", "LR"):
                n = f"th_{link}{leg}"
                v = values(n)
                if v is not None:
                    _line(ax, m.t, v, S.SYMBOLS[symbol(n)], sim, **S.link_style(link, leg))
    labels = ((r"$\dot{X}_b$ [m/s]", r"$\dot{Y}_b$ [m/s]", "leg A rates [rad/s]",
               "leg B rates [rad/s]") if rates else
              (r"$X_b$ [m]", r"$Y_b$ [m]", "leg A angles [rad]", "leg B angles [rad]"))
    for ax, label in zip(axes, labels):
        ax.set_ylabel(label)
    axes[3].set_xlabel("t [s]")
    for i, ax in enumerate(axes):
        _shade_phases(ax, run.plan.phases, label=i == 0)
        _legend(ax, ncol=4 if i >= 2 else 1)
    fig.suptitle(f"{run.title()}: {kind}")
    w.save(fig, kind)


def states(run, w):
    _coordinates(run, w, rates=False)


def rates(run, w):
    _coordinates(run, w, rates=True)


def torques(run, w):
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    lim = run.model.torque_limit
    for m in _motions(run):
        sim = m is run.sim
        for ax, leg in zip(axes, "AB"):
            for link in ("UL", "UR"):
                n = f"T_{link}{leg}"
                if n in m.table:
                    _line(ax, m.t, m.table[n], S.SYMBOLS[n], sim, **S.link_style(link, leg))
    for ax, leg in zip(axes, "AB"):
        for sign in (1, -1):
            ax.axhline(sign * lim, color=S.BOUND, linewidth=1, linestyle=(0, (6, 3)),
                       label=r"$\pm T_{Des}$" if sign > 0 else None)
        ax.set_ylabel(f"leg {leg} torque [N m]")
        ax.set_ylim(-1.15 * lim, 1.15 * lim)
        _shade_phases(ax, run.plan.phases, label=leg == "A")
        _legend(ax, ncol=3, loc="lower right")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{run.title()}: motor torques")
    w.save(fig, "torques", bottom=0.1, top=0.9)


def torque_speed(run, w):
    """Figs. 20, 23, 29-31: each motor's (angular velocity, torque) inside the motor line."""
    panels = [(label, t) for label, t in run.solution_tables()]
    if not panels:
        panels = [("plan", run.plan.table)]
    if run.sim is not None:
        panels.append(("simulation", run.sim.table))
    n = len(panels)
    cols = min(n, 2)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.0 * rows), squeeze=False)
    region = run.model.motor_region()
    wmax = run.model.no_load_speed * 1.45
    for i, (label, table) in enumerate(panels):
        ax = axes[i // cols][i % cols]
        ax.fill(region[:, 0], region[:, 1], color="#F2F2F2", zorder=0)
        ax.plot(region[:, 0], region[:, 1], color=S.BOUND, linewidth=1.2,
                label="motor line and $T_{Des}$ (eqs. 20-22)")
        for leg in "AB":
            for link in ("UL", "UR"):
                tn, wn = f"T_{link}{leg}", f"dth_{link}{leg}"
                if table.has(tn, wn):
                    k = _every(len(table))
                    st = S.link_style(link, leg)
                    ax.plot(table[wn][::k], table[tn][::k], color=st["color"],
                            linestyle=st["linestyle"], linewidth=1.0, marker=st["marker"],
                            markersize=2.5, label=S.SYMBOLS[tn])
        ax.set_xlim(-wmax, wmax)
        ax.set_ylim(-1.3 * run.model.torque_limit, 1.3 * run.model.torque_limit)
        ax.set_xlabel(r"upper-link speed $\dot{\Theta}_U$ [rad/s]")
        ax.set_ylabel(r"torque $T_U$ [N m]")
        ax.set_title(label)
        if i == 0:
            ax.legend(loc="lower left", fontsize=7, framealpha=0.85)
    for j in range(n, rows * cols):
        axes[j // cols][j % cols].set_visible(False)
    fig.suptitle(f"{run.title()}: torque-speed curves")
    w.save(fig, "torque_speed", bottom=0.1 if rows == 1 else 0.07, top=0.88 if rows == 1 else 0.92,
           hspace=0.35)


def grf(run, w):
    have = [m for m in _motions(run) if m.grf is not None]
    fig, axes = plt.subplots(3 if have else 1, 1, figsize=(8, 7.5 if have else 3), sharex=True,
                             squeeze=False)
    axes = axes[:, 0]
    for m in _motions(run):
        sim = m is run.sim
        for leg in "AB":
            if m.grf is not None:
                _line(axes[0], m.t, m.grf[leg][:, 1], f"$GRF_{{Y{leg}}}$", sim, **S.foot_style(leg))
                _line(axes[1], m.t, m.grf[leg][:, 0], f"$GRF_{{X{leg}}}$", sim, **S.foot_style(leg))
            _line(axes[-1], m.t, 1000 * m.q(f"D_{leg}"), S.SYMBOLS[f"D_{leg}"], sim,
                  **S.foot_style(leg))
    if have:
        axes[0].set_ylabel("vertical GRF [N]")
        axes[1].set_ylabel("horizontal GRF [N]")
    dmax = 1000 * run.model.max_deflection
    for sign in (1, -1):
        axes[-1].axhline(sign * dmax, color=S.BOUND, linewidth=1, linestyle=(0, (6, 3)),
                         label=r"$\pm\Delta_{max}$" if sign > 0 else None)
    axes[-1].set_ylabel("foot deflection [mm]")
    axes[-1].set_xlabel("t [s]")
    for i, ax in enumerate(axes):
        _shade_phases(ax, run.plan.phases, label=i == 0)
        _legend(ax, ncol=3)
    title = "ground reaction forces and foot deflections" if have else \
        "foot deflections (no GRF columns in this run)"
    fig.suptitle(f"{run.title()}: {title}")
    w.save(fig, "grf")


def feet(run, w):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5))
    for m in _motions(run):
        sim = m is run.sim
        for leg in "AB":
            f = m.foot(leg)
            st = S.foot_style(leg)
            _line(axes[0], m.t, f[:, 0], f"$PF_{{X{leg}}}$", sim, **st)
            _line(axes[1], m.t, 1000 * f[:, 1], f"$PF_{{Y{leg}}}$", sim, **st)
            _line(axes[2], f[:, 0], 1000 * f[:, 1], f"foot {leg}", sim, **st)
    axes[0].set_ylabel("foot X [m]")
    axes[1].set_ylabel("foot height Y [mm]")
    axes[1].set_xlabel("t [s]")
    axes[2].set_xlabel("foot X [m]")
    axes[2].set_ylabel("foot height Y [mm]")
    axes[2].set_title("foot paths")
    for i, ax in enumerate(axes[:2]):
        _shade_phases(ax, run.plan.phases, label=i == 0)
    for ax in axes:
        _legend(ax, ncol=2)
    axes[0].sharex(axes[1])
    fig.suptitle(f"{run.title()}: foot positions")
    w.save(fig, "feet", hspace=0.45)


def _orders(run):
    """(label, A, B) contact schedules, nodes 1..N ('#' contact), chosen first."""
    orders = []
    s = run.summary or {}
    co = s.get("contact_order")
    if co and co.get("A") and co.get("B"):
        source = co.get("source", "").split(",")[0].replace("the dissertation's order ", "")
        orders.append(("selected: " + source, co["A"], co["B"]))
    for i, entry in enumerate(s.get("search", []) or []):
        if entry.get("A") and entry.get("B"):
            orders.append((entry.get("label", f"search {i + 1}")[:60], entry["A"], entry["B"]))
    if not orders:
        for label, table in run.solution_tables():
            a, b = contact_from_table(table, "A"), contact_from_table(table, "B")
            if a is not None and len(a):
                orders.append((f"{label} (from the CSV)", "".join("#" if c else "." for c in a),
                               "".join("#" if c else "." for c in b)))
    return orders


def contact_order(run, w):
    """Fig. 28: nodes in contact of feet A and B, for the selected and the searched orders."""
    orders = _orders(run)
    if not orders:
        return False
    fig, ax = plt.subplots(figsize=(8, 1.3 + 0.7 * len(orders)))
    nmax = max(max(len(a), len(b)) for _, a, b in orders)
    yticks, ylabels = [], []
    for i, (label, a, b) in enumerate(orders):
        for j, (leg, sched) in enumerate((("A", a), ("B", b))):
            y = -(2.6 * i + j)
            on = [n + 1 for n, c in enumerate(sched) if c == "#"]
            ax.broken_barh([(n - 0.5, 1.0) for n in on], (y - 0.4, 0.8),
                           facecolors=S.FOOT_COLOURS[leg], edgecolors="#222222",
                           linewidth=0.3, hatch="" if leg == "A" else "////")
            ax.broken_barh([(0.5, len(sched))], (y - 0.4, 0.8), facecolors="none",
                           edgecolors="#999999", linewidth=0.5)
            yticks.append(y)
            ylabels.append(f"{label[:34]}, foot {leg}")
    ax.set_yticks(yticks, ylabels, fontsize=8)
    ax.set_xlim(0.5, nmax + 0.5)
    ax.set_xlabel("node n (filled: foot in contact)")
    ax.grid(False)
    ax.set_title(f"{run.title()}: contact order (fig. 28)")
    h = fig.get_figheight()
    w.save(fig, "contact_order", left=0.33, bottom=0.45 / h, top=1 - 0.35 / h)
    return True


def _rate_of(t, y):
    return np.gradient(y, t) if len(t) > 2 else np.zeros_like(y)


def phase_plots(run, w):
    """Figs. 47, 51, 55: body (Y_b against its rate) and each foot's X relative to the body
    against its rate."""
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.8))
    for m in _motions(run):
        sim = m is run.sim
        dy = m.rate("y_b")
        if dy is None:
            dy = _rate_of(m.t, m.q("y_b"))
        _line(axes[0], m.q("y_b"), dy, "body", sim, color=S.BODY["x_b"][0], linewidth=1.0)
        for ax, leg in zip(axes[1:], "AB"):
            rel = m.foot(leg)[:, 0] - m.q("x_b")
            st = S.foot_style(leg)
            st["linewidth"] = 1.0
            _line(ax, rel, _rate_of(m.t, rel), f"foot {leg}", sim, **st)
    axes[0].set_xlabel(r"$Y_b$ [m]")
    axes[0].set_ylabel(r"$\dot{Y}_b$ [m/s]")
    axes[0].set_title("body")
    for ax, leg in zip(axes[1:], "AB"):
        ax.set_xlabel(rf"$PF_{{X{leg}}} - X_b$ [m]")
        ax.set_ylabel(rf"$\dot{{PF}}_{{X{leg}}} - \dot{{X}}_b$ [m/s]")
        ax.set_title(f"foot {leg}")
    for ax in axes:
        _legend(ax)
    fig.suptitle(f"{run.title()}: phase plots")
    w.save(fig, "phase_plots", left=0.07, bottom=0.13, top=0.86, wspace=0.35)


def plan_vs_sim(run, w):
    """Figs. 41-54: the simulation against its plan: Y_b, X_b' and the motor positions."""
    if run.sim is None:
        return False
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for m in _motions(run):
        sim = m is run.sim
        c, ls, _ = S.BODY["y_b"]
        _line(axes[0], m.t, m.q("y_b"), r"$Y_b$", sim, color=c, linestyle="-")
        r = m.rate("x_b")
        if r is None:
            r = _rate_of(m.t, m.q("x_b"))
        _line(axes[1], m.t, r, r"$\dot{X}_b$", sim, color=S.BODY["x_b"][0])
        for ax, leg in zip(axes[2:], "AB"):
            for link in ("UL", "UR"):
                n = f"th_{link}{leg}"
                st = S.link_style(link, leg)
                st["linestyle"] = "-"
                _line(ax, m.t, m.q(n), S.SYMBOLS[n], sim, **st)
    for ax, lab in zip(axes, [r"$Y_b$ [m]", r"$\dot{X}_b$ [m/s]", "motors A [rad]",
                              "motors B [rad]"]):
        ax.set_ylabel(lab)
    axes[-1].set_xlabel("t [s]")
    for i, ax in enumerate(axes):
        _shade_phases(ax, run.plan.phases, label=i == 0)
        _legend(ax, ncol=2)
    fig.suptitle(f"{run.title()}: plan (solid) against simulation (dotted)")
    w.save(fig, "plan_vs_sim")
    return True


FIGURES = [states, rates, torques, torque_speed, grf, feet, contact_order, phase_plots,
           plan_vs_sim]


_JOB = None  # (run, directory, formats, dpi) for the forked workers


def _draw(name):
    run, directory, formats, dpi = _JOB
    w = Writer(directory, formats, dpi)
    next(f for f in FIGURES if f.__name__ == name)(run, w)
    return w.files


def _warm_up(formats, dpi):
    """Loads the fonts and builds the mathtext parser once, before the workers fork: each would
    otherwise pay for it again (about 1 s of CPU a worker)."""
    import io
    fig, ax = plt.subplots(figsize=(2, 1))
    ax.plot([0, 1], [0, 1], label=r"$\Theta_{ULA}$")
    ax.set_xlabel(r"$\dot{X}_b$ [m/s]")
    ax.legend()
    for fmt in formats:
        fig.savefig(io.BytesIO(), format=fmt, dpi=dpi)
    plt.close(fig)


def write_all(run, directory, formats=("png", "svg"), dpi=100, only=None, jobs=2):
    """Draws every figure (or those named in `only`) into `directory`; returns the files. With
    jobs > 1 the figures are drawn by that many forked processes (saving them is most of the
    time: about 0.2 s a file)."""
    global _JOB
    names = [f.__name__ for f in FIGURES if not only or f.__name__ in only]
    _JOB = (run, directory, formats, dpi)
    try:
        if jobs > 1 and len(names) > 1 and "fork" in mp.get_all_start_methods():
            _warm_up(formats, dpi)
            with mp.get_context("fork").Pool(min(jobs, len(names))) as pool:
                lists = pool.map(_draw, names, chunksize=1)
        else:
            lists = [_draw(n) for n in names]
    finally:
        _JOB = None
    return [f for files in lists for f in files]


__all__ = ["write_all", "FIGURES", "phase_kind"]
