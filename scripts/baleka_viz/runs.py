# SPDX-License-Identifier: MIT
"""Reading a Baleka run: its CSV files, summary.json and model.json (written by the program).

A run is one of
  - a pipeline directory (stitched.csv and/or the phase CSVs gait.csv, acceleration.csv,
    deceleration.csv, search.csv, summary.json, model.json),
  - a single task's CSV (baleka high-drop --out file.csv; its model is file.model.json),
  - a simulation directory (sim.csv, sim_summary.json; its plan is the directory's parent run or
    the one given with --plan).
Every error is a RunError naming the file, so the command line can print it and exit non-zero.
"""

import json
import os

import numpy as np

# The coordinate order of baleka_model.hpp (B.22-B.23) and the CSV column names of
# baleka_csv.hpp's state_names().
Q_NAMES = ["x_b", "y_b", "th_ULA", "th_LLA", "th_URA", "th_LRA", "D_A",
           "th_ULB", "th_LLB", "th_URB", "th_LRB", "D_B"]
STATE_NAMES = Q_NAMES + ["d" + n for n in Q_NAMES]
TORQUE_NAMES = ["T_ULA", "T_URA", "T_ULB", "T_URB"]
PHASE_FILES = ["acceleration.csv", "gait.csv", "deceleration.csv"]
MODEL_FORMAT = "baleka-model/1"


class RunError(Exception):
    """A run's file is missing or malformed; the message names the file."""


class Table:
    """A CSV file as float columns (plus its text columns, e.g. stitched.csv's `phase`)."""

    def __init__(self, path, columns, text):
        self.path = path
        self.columns = columns  # name -> np.ndarray
        self.text = text        # name -> list of str

    def __contains__(self, name):
        return name in self.columns

    def __getitem__(self, name):
        try:
            return self.columns[name]
        except KeyError:
            raise RunError(f"{self.path}: no column '{name}'") from None

    def has(self, *names):
        return all(n in self.columns for n in names)

    @property
    def t(self):
        return self.columns["t"]

    def __len__(self):
        return len(self.columns["t"])


def read_csv(path, required=("t",), text_columns=("phase",)):
    """Reads a numeric CSV with a header line; text_columns are kept as strings."""
    if not os.path.isfile(path):
        raise RunError(f"{path}: no such file")
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise RunError(f"{path}: cannot read ({e})") from None
    lines = [ln for ln in lines if ln.strip()]
    if not lines:
        raise RunError(f"{path}: empty file (expected a header line and rows)")
    header = [h.strip() for h in lines[0].split(",")]
    if len(set(header)) != len(header) or any(not h for h in header):
        raise RunError(f"{path}: line 1: malformed header (empty or repeated column names)")
    for name in required:
        if name not in header:
            raise RunError(f"{path}: line 1: no column '{name}' (header: {','.join(header[:6])}...)")
    if len(lines) < 3:
        raise RunError(f"{path}: {len(lines) - 1} data rows (expected at least 2)")
    text_idx = [i for i, h in enumerate(header) if h in text_columns]
    num_idx = [i for i, h in enumerate(header) if h not in text_columns]
    data = np.empty((len(lines) - 1, len(num_idx)))
    texts = {header[i]: [] for i in text_idx}
    for row, line in enumerate(lines[1:]):
        fields = line.split(",")
        if len(fields) != len(header):
            raise RunError(f"{path}: line {row + 2}: {len(fields)} fields "
                           f"(expected {len(header)} as in the header)")
        try:
            data[row] = [float(fields[i]) for i in num_idx]
        except ValueError:
            bad = next(fields[i] for i in num_idx if not _is_float(fields[i]))
            raise RunError(f"{path}: line {row + 2}: '{bad}' is not a number") from None
        for i in text_idx:
            texts[header[i]].append(fields[i].strip())
    if not np.all(np.isfinite(data)):
        r, c = np.argwhere(~np.isfinite(data))[0]
        raise RunError(f"{path}: line {r + 2}: column '{header[num_idx[c]]}' is not finite")
    t = data[:, num_idx.index(header.index("t"))]
    if np.any(np.diff(t) < 0):
        r = int(np.argmax(np.diff(t) < 0))
        raise RunError(f"{path}: line {r + 3}: time goes backwards (t = {t[r + 1]} after {t[r]})")
    columns = {header[i]: data[:, k] for k, i in enumerate(num_idx)}
    return Table(path, columns, texts)


def _is_float(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def read_json(path, what):
    if not os.path.isfile(path):
        raise RunError(f"{path}: no such file ({what})")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise RunError(f"{path}: malformed JSON ({e})") from None


class Model:
    """The geometry and motor line the program wrote (model.json): nothing is copied by hand."""

    def __init__(self, path):
        j = read_json(path, "the model the program writes beside its outputs")
        if j.get("format") != MODEL_FORMAT:
            raise RunError(f"{path}: format is {j.get('format')!r} (expected '{MODEL_FORMAT}')")
        try:
            k, m = j["kinematics"], j["motor"]
            self.hip_half_spacing = float(k["hip_half_spacing"])
            self.hip_drop = float(k["hip_drop"])
            self.upper = float(k["upper_length"])
            self.lower_left = float(k["lower_left_length"])
            self.lower_right = float(k["lower_right_length"])
            self.foot_length = float(k["foot_length"])
            self.foot_angle = float(k["foot_angle"])
            self.ankle_offset = float(k["ankle_offset"])
            self.torque_limit = float(m["torque_limit"])
            self.no_load_speed = float(m["no_load_speed"])
            self.slope = float(m["torque_speed_slope"])
            self.stall_torque = float(m["stall_torque"])
            self.max_deflection = float(j["foot"]["max_deflection"])
            self.max_force = float(j["max_force"])
            self.boom_radius_x = float(j["boom"]["radius_x"])
            self.boom_radius_y = float(j["boom"]["radius_y"])
            self.boom_pivot_height = float(j["boom"]["pivot_height"])
        except (KeyError, TypeError, ValueError) as e:
            raise RunError(f"{path}: missing or malformed entry {e}") from None
        self.path = path
        self.json = j

    def leg_points(self, xb, yb, ul, ll, ur, lr, d):
        """Baleka's Kinematics (baleka_model.hpp) for arrays: hip_left, knee_left, ankle_left,
        hip_right, knee_right, ankle_right, foot, each an (n, 2) array."""
        def vec(x, y):
            return np.stack([x, y], axis=-1)

        def direction(a):
            return vec(np.cos(a), np.sin(a))

        hl = vec(xb - self.hip_half_spacing, yb - self.hip_drop)
        hr = vec(xb + self.hip_half_spacing, yb - self.hip_drop)
        kl = hl - self.upper * direction(ul)
        kr = hr - self.upper * direction(ur)
        al = kl - self.lower_left * direction(ll)
        ar = kr - self.lower_right * direction(lr - self.ankle_offset)
        a = self.foot_angle - lr - self.ankle_offset
        foot = ar + (self.foot_length + d)[:, None] * vec(np.cos(a), -np.sin(a))
        return {"hip_left": hl, "knee_left": kl, "ankle_left": al, "hip_right": hr,
                "knee_right": kr, "ankle_right": ar, "foot": foot}

    def legs(self, table):
        """Joint positions of legs A and B for every row of a table with the q columns."""
        out = {}
        for leg in "AB":
            cols = [table[c] for c in ("x_b", "y_b", f"th_UL{leg}", f"th_LL{leg}", f"th_UR{leg}",
                                       f"th_LR{leg}", f"D_{leg}")]
            out[leg] = self.leg_points(*cols)
        return out

    def motor_region(self):
        """Vertices (omega, T) of the allowed torque-speed region: |T| <= T_Des and the motor
        lines T <= slope w + T_stall, T >= slope w - T_stall (eqs. 20-22)."""
        s, st, td = self.slope, self.stall_torque, self.torque_limit
        wa, wb = (td - st) / s, (-td - st) / s  # where the lines meet +T_Des and -T_Des
        return np.array([[-wb, td], [wa, td], [wb, -td], [-wa, -td], [-wb, td]])

    def boom_angles(self, xb, yb):
        """Boom pitch [rad], asin((y_b - y0) / R_y) as in appendix A, and the yaw travelled round
        the pivot, x_b / R_x [rad]: the model's asin(x_b / R_x) is its small-arc form (the same
        to first order) and has no value past R_x, where a 20 s run goes round several times."""
        pitch = np.arcsin(np.clip((yb - self.boom_pivot_height) / self.boom_radius_y, -1, 1))
        yaw = xb / self.boom_radius_x
        return pitch, yaw


def phase_kind(name):
    """acceleration / steady / deceleration of a stitched phase name ('gait 1a' is steady)."""
    if name.startswith("acc"):
        return "acceleration"
    if name.startswith("dec"):
        return "deceleration"
    if name.startswith("gait"):
        return "steady"
    return name


class Motion:
    """One motion (a plan or a simulation) on its own rows: q, rates, torques, and where known
    GRFs, foot positions and phase names."""

    def __init__(self, label, table, model, phases=None, grf=None):
        self.label = label
        self.table = table
        self.t = table.t
        missing = [c for c in STATE_NAMES[:12] if c not in table]
        if missing:
            raise RunError(f"{table.path}: no column '{missing[0]}' (expected the q columns "
                           f"{','.join(Q_NAMES)})")
        self.legs = model.legs(table)
        self.phases = phases  # list of (kind, t0, t1) or None
        # GRFs per foot: (n, 2) arrays [GRF_x, GRF_y], from the table or reconstructed.
        self.grf = grf if grf is not None else grf_of(table)

    def q(self, name):
        return self.table[name]

    def rate(self, name):
        return self.table["d" + name] if ("d" + name) in self.table else None

    def foot(self, leg):
        """Foot point (n, 2): the CSV's PF columns where written, else the kinematics."""
        if self.table.has(f"PF_x{leg}", f"PF_y{leg}"):
            return np.stack([self.table[f"PF_x{leg}"], self.table[f"PF_y{leg}"]], axis=-1)
        return self.legs[leg]["foot"]


def grf_of(table):
    """GRF_x = GRF_x+ - GRF_x- and GRF_y of feet A and B (eq. 23), or None if not in the table."""
    out = {}
    for leg in "AB":
        if table.has(f"GRF_y{leg}", f"GRF_x+{leg}", f"GRF_x-{leg}"):
            out[leg] = np.stack([table[f"GRF_x+{leg}"] - table[f"GRF_x-{leg}"],
                                 table[f"GRF_y{leg}"]], axis=-1)
        elif table.has(f"GRF_x{leg}", f"GRF_y{leg}"):  # a simulation's plain columns
            out[leg] = np.stack([table[f"GRF_x{leg}"], table[f"GRF_y{leg}"]], axis=-1)
    return out if len(out) == 2 else None


def phase_spans(t, names):
    """(kind, t0, t1) of consecutive rows with the same phase kind."""
    spans = []
    for time, name in zip(t, names):
        kind = phase_kind(name)
        if spans and spans[-1][0] == kind:
            spans[-1][2] = time
        else:
            if spans:
                spans[-1][2] = time
            spans.append([kind, time, time])
    return [tuple(s) for s in spans]


def stitched_grf(stitched, phase_tables):
    """GRFs along stitched.csv from the phase CSVs, which carry the forces stitched.csv lacks:
    'acceleration' from acceleration.csv, 'gait Na' from gait.csv, 'gait Nb' from gait.csv with
    feet A and B swapped (the leg swap of stitch_locomotion), 'deceleration' from deceleration.csv.
    Each phase's first row is its table's row 0 (the stitch replaces the previous phase's last
    row with it), so its local time starts there. None if a table is missing."""
    names = stitched.text.get("phase")
    if names is None or any(phase_tables.get(f) is None for f in PHASE_FILES):
        return None
    out = {leg: np.zeros((len(stitched), 2)) for leg in "AB"}
    t = stitched.t
    start = 0
    while start < len(names):
        end = start
        while end < len(names) and names[end] == names[start]:
            end += 1
        name = names[start]
        t0 = t[start]
        if name.startswith("acc"):
            src, swap = phase_tables["acceleration.csv"], False
        elif name.startswith("dec"):
            src, swap = phase_tables["deceleration.csv"], False
        else:
            src, swap = phase_tables["gait.csv"], name.endswith("b")
        grf = grf_of(src)
        if grf is None:
            return None
        local = t[start:end] - t0 + src.t[0]
        for leg in "AB":
            from_leg = {"A": "B", "B": "A"}[leg] if swap else leg
            for c in range(2):
                out[leg][start:end, c] = np.interp(local, src.t, grf[from_leg][:, c])
        start = end
    return out


class Run:
    """What the plots and the animation read from a run's path."""

    def __init__(self, path, sim=None, model_path=None):
        self.path = os.path.abspath(path)
        self.tables = {}
        self.summary = None
        self.sim = None
        self.sim_summary = None
        if os.path.isdir(self.path):
            self._read_directory(model_path)
        elif os.path.isfile(self.path) or self.path.endswith(".csv"):
            self._read_single(model_path)
        else:
            raise RunError(f"{path}: no such file or directory")
        if sim is not None:
            self._read_sim(os.path.abspath(sim))
        self.plan = self._plan_motion()

    # -- layouts ---------------------------------------------------------------------------
    def _find_model(self, candidates, model_path):
        if model_path:
            return Model(model_path)
        for c in candidates:
            if os.path.isfile(c):
                return Model(c)
        raise RunError(f"{candidates[0]}: no such file (the model the program writes with every "
                       "run; rerun the program, or pass --model)")

    def _read_directory(self, model_path):
        d = self.path
        self.out_dir = d
        sim_csv = os.path.join(d, "sim.csv")
        plan_files = ["stitched.csv"] + PHASE_FILES + ["search.csv"]
        has_plan = any(os.path.isfile(os.path.join(d, f)) for f in plan_files)
        if os.path.isfile(sim_csv) and not has_plan:
            # A simulation directory: its plan is the run it simulated (sim_summary.json's
            # "plan", else the parent directory).
            self.sim_dir = d
            ss = os.path.join(d, "sim_summary.json")
            plan = None
            if os.path.isfile(ss):
                plan = read_json(ss, "the simulation's summary").get("plan")
                if plan and not os.path.isabs(plan):
                    plan = os.path.join(d, plan)
            if not plan:
                plan = os.path.dirname(d)
            elif os.path.isfile(plan):
                # `baleka simulate` names the plan file it read (DIR/stitched.csv): its run is
                # the directory that holds it.
                plan = os.path.dirname(os.path.abspath(plan))
            self.path = os.path.abspath(plan)
            if not os.path.isdir(self.path) or not any(
                    os.path.isfile(os.path.join(self.path, f)) for f in plan_files):
                raise RunError(f"{os.path.join(d, 'sim_summary.json')}: the simulated plan "
                               f"'{self.path}' is not a run directory (expected its 'plan' entry "
                               "or the parent directory to hold stitched.csv)")
            self._read_directory(model_path)
            self.out_dir = d
            self._read_sim(d)
            return
        if not has_plan:
            raise RunError(f"{d}: no run outputs (expected stitched.csv, gait.csv, "
                           "acceleration.csv, deceleration.csv or sim.csv)")
        self.model = self._find_model([os.path.join(d, "model.json")], model_path)
        for f in plan_files:
            p = os.path.join(d, f)
            if os.path.isfile(p):
                self.tables[f] = read_csv(p)
        s = os.path.join(d, "summary.json")
        if os.path.isfile(s):
            self.summary = read_json(s, "the run's summary")
        self.kind = "pipeline"
        self.plots_dir = os.path.join(d, "plots")
        self.animation_path = os.path.join(d, "animation.html")
        if os.path.isfile(sim_csv):  # a simulation written beside its plan's files
            self._read_sim(d)

    def _read_single(self, model_path):
        p = self.path
        stem = os.path.splitext(p)[0]
        self.kind = "task"
        self.out_dir = os.path.dirname(p)
        # Read the CSV first, so a missing or malformed CSV is the error named.
        self.tables[os.path.basename(p)] = read_csv(p)
        self.model = self._find_model([stem + ".model.json",
                                       os.path.join(os.path.dirname(p), "model.json")], model_path)
        self.plots_dir = stem + "-plots"
        self.animation_path = stem + "-animation.html"

    def _read_sim(self, d):
        p = d if d.endswith(".csv") else os.path.join(d, "sim.csv")
        self.sim_table = read_csv(p)
        ss = os.path.join(os.path.dirname(p), "sim_summary.json")
        if os.path.isfile(ss):
            self.sim_summary = read_json(ss, "the simulation's summary")
        self.sim = Motion("simulation", self.sim_table, self.model)
        if "t_plan" in self.sim_table:
            # baleka simulate's clock starts with rest and standby; draw it on the plan's, where
            # the commands start at t = 0 (rest and standby at negative times).
            self.sim.t = self.sim_table["t_plan"]

    def _plan_motion(self):
        st = self.tables.get("stitched.csv")
        if st is not None:
            spans = phase_spans(st.t, st.text["phase"]) if "phase" in st.text else None
            return Motion("plan", st, self.model, spans,
                          stitched_grf(st, {f: self.tables.get(f) for f in PHASE_FILES}))
        # Without stitched.csv (accelerate, decelerate): the transition is the motion to see.
        for f in ["acceleration.csv", "deceleration.csv", "gait.csv", "search.csv"]:
            if f in self.tables:
                return Motion("plan", self.tables[f], self.model,
                              [(phase_kind(f), self.tables[f].t[0], self.tables[f].t[-1])])
        name, table = next(iter(self.tables.items()))
        return Motion("plan", table, self.model, None)

    def solution_tables(self):
        """The tables with every stage variable (write_solution_csv), as (label, table)."""
        labels = {"acceleration.csv": "acceleration", "gait.csv": "steady (half gait)",
                  "deceleration.csv": "deceleration", "search.csv": "searched gait (BWE)"}
        out = [(labels.get(f, os.path.splitext(f)[0]), t) for f, t in self.tables.items()
               if t.has("GRF_yA")]
        order = list(labels.values())
        return sorted(out, key=lambda lt: order.index(lt[0]) if lt[0] in order else -1)

    def title(self):
        if self.summary and "speed" in self.summary:
            return f"Baleka II, {self.summary['speed']:g} m/s"
        return "Baleka II, " + os.path.basename(self.path)


def contact_from_table(table, leg):
    """Contact per collocation node (row where the `node` changes): the metrics' rule (foot
    below 1 mm or GRF_y > 1 N)."""
    if not table.has("node", f"PF_y{leg}", f"GRF_y{leg}"):
        return None
    node = table["node"].astype(int)
    first = np.r_[True, np.diff(node) != 0]
    contact = (table[f"PF_y{leg}"] < 1e-3) | (table[f"GRF_y{leg}"] > 1.0)
    # Nodes 1..N as in schedule_string (node 0 is the initial point).
    rows = [i for i in np.nonzero(first)[0] if node[i] >= 1]
    return np.array([contact[i] for i in rows], dtype=bool)
