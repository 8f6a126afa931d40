# SPDX-License-Identifier: MIT
"""One colour and line style per quantity, shared by every plot and the animation.

The colours are Okabe-Ito's (colour-blind safe) and chosen so that the pairs drawn together
differ in lightness too; each pair also differs in line style and marker, so a greyscale print
keeps them apart.
"""

BODY = {"x_b": ("#000000", "-", None), "y_b": ("#666666", "-.", None)}
# Links: colour per link, line style per leg (A solid, B dashed).
# Greyscale lightness 0.23, 0.77, 0.47, 0.64: four levels (Okabe-Ito's blue darkened and its sky
# blue lightened, so that LL and LR do not share one grey).
LINK_COLOURS = {"UL": "#004E7A", "LL": "#9AD3F2", "UR": "#D55E00", "LR": "#E69F00"}
LINK_MARKERS = {"UL": "o", "LL": "^", "UR": "s", "LR": "v"}
LEG_STYLES = {"A": "-", "B": "--"}
# Feet (GRF, deflection, foot position, contact): colour per foot.
FOOT_COLOURS = {"A": "#009E73", "B": "#CC79A7"}
FOOT_MARKERS = {"A": "o", "B": "s"}
# Phase shading: light fills of distinct lightness.
PHASE_FILLS = {"acceleration": "#E8E8E8", "steady": "#FFFFFF", "deceleration": "#C8C8C8"}
BOUND = "#B00000"       # torque and deflection bounds, the motor line
PLAN_WIDTH, SIM_WIDTH = 1.6, 1.0
SIM_STYLE = ":"          # a simulation against its plan: dotted, thinner

# The dissertation's symbols, as matplotlib mathtext.
SYMBOLS = {
    "x_b": r"$X_b$", "y_b": r"$Y_b$",
    "dx_b": r"$\dot{X}_b$", "dy_b": r"$\dot{Y}_b$",
    "D_A": r"$\Delta_A$", "D_B": r"$\Delta_B$",
}
for _leg in "AB":
    for _link in ("UL", "LL", "UR", "LR"):
        SYMBOLS[f"th_{_link}{_leg}"] = rf"$\Theta_{{{_link}{_leg}}}$"
        SYMBOLS[f"dth_{_link}{_leg}"] = rf"$\dot{{\Theta}}_{{{_link}{_leg}}}$"
    for _m in ("UL", "UR"):
        SYMBOLS[f"T_{_m}{_leg}"] = rf"$T_{{{_m}{_leg}}}$"


def link_style(link, leg):
    return dict(color=LINK_COLOURS[link], linestyle=LEG_STYLES[leg], marker=LINK_MARKERS[link],
                markersize=3.5)


def foot_style(leg):
    return dict(color=FOOT_COLOURS[leg], linestyle=LEG_STYLES[leg], marker=FOOT_MARKERS[leg],
                markersize=3.5)
