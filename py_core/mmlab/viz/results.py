"""A table of measured results over several runs, for the results chapter (computed by the build).

The spec lists runs (a label, a scenario file, overrides) and the metrics to show; every cell is
measured by running the scenario, never written by hand.  The thesis reports no numbers
(digest seed_thesis_control.md section 6), so the table has nothing of the thesis's to compare.
"""
from __future__ import annotations

import math
import os

from ..scenarios.load import load_file
from ..sim.runner import run

METRICS = {
    "tracking_error_rms": ("RMS position error", "m"),
    "tracking_error_max": ("largest position error", "m"),
    "tracking_error_final": ("final position error", "m"),
    "heading_error_max": ("largest heading error", "rad"),
    "settle_time": ("settles into 1 cm / 0.01 rad at", "s"),
    "lap_error_rms": ("RMS position error, lap by lap", "m"),
    "ee_error_rms": ("RMS end-effector error", "m"),
    "ee_error_rms_after_transient": ("RMS end-effector error after the first tenth", "m"),
    "ee_error_xy_rms": ("RMS error in x-y", "m"),
    "ee_error_z_rms": ("RMS error in z", "m"),
    "ee_error_max": ("largest end-effector error", "m"),
    "saturated_share": ("share of steps at a torque limit", ""),
    "joint_rate_roughness": ("joint-rate roughness (0 smooth, 4 chattering)", ""),
    "cmac_weight_norm_final": ("final CMAC weight norm", ""),
}


def _cell(value):
    if value is None:
        return "never"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, list):
        return ", ".join(_cell(v) for v in value)
    if value == 0 or not math.isfinite(value):
        return "{:g}".format(value)
    return "{:.3g}".format(value)


def results_table(spec, scenarios_dir):
    """{"columns": [(key, label, unit)], "rows": [{"label", "scenario", "cells": [...], "diverged"}]}."""
    metrics = spec["metrics"]
    unknown = [key for key in metrics if key not in METRICS]
    if unknown:
        raise ValueError("metrics: unknown {}; known: {}".format(", ".join(unknown), ", ".join(METRICS)))
    rows = []
    for entry in spec["runs"]:
        path = os.path.join(scenarios_dir, entry["scenario"])
        trace = run(load_file(path, entry.get("set") or {}))
        m = trace.metrics
        rows.append({"label": entry["label"], "scenario": entry["scenario"], "set": entry.get("set") or {},
                     "cells": [_cell(m.get(key)) if key in m else "n/a" for key in metrics],
                     "diverged": bool(m.get("diverged"))})
    return {"columns": [[key, METRICS[key][0], METRICS[key][1]] for key in metrics], "rows": rows}
