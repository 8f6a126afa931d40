# SPDX-License-Identifier: MIT
"""Plots and animation of Baleka II runs (scripts/baleka_plots.py, docs/visuals.md)."""
