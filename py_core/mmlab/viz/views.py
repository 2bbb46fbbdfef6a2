"""The view specs a page renders, and helpers to build them.

A payload's ``views`` maps a name (what a page's widget block lists) to a view
spec the page renders without knowing any physics:

* ``{"type": "meshcat"}``: the 3D view of ``meshcat`` (with playback when it has frames);
* ``{"type": "line", "title", "x", "x_label", "series": [{"key", "label", "unit", "axis"}], "marker", "log"}``:
  curves over ``series[x]``; ``marker`` is ``"playback"`` (follows the 3D view), a number, or None;
* ``{"type": "path", "title", "paths": [{"x", "y", "label", "color", "dash"}]}``: curves in a plane, equal axes;
* ``{"type": "matrix", "title", "rows", "row_labels", "col_labels", "unit", "caption"}``;
* ``{"type": "values", "title", "items": [{"key", "label", "value", "unit"}]}``.
"""
from __future__ import annotations

import numpy as np

SERIES_DECIMALS = 6  # 1 micrometre / microradian: finer than any plot shows
OK = {"diverged": False, "diverged_at": None, "reason": None}


def rounded(values):
    return np.round(np.asarray(values, dtype=float), SERIES_DECIMALS).tolist()


def significant(values, digits=6):
    """Round to significant digits, for small quantities plotted on log axes (errors, drifts)."""
    values = np.asarray(values, dtype=float)
    return [float("{:.{}g}".format(v, digits)) for v in values]


def value_item(key, label, value, unit=""):
    return {"key": key, "label": label, "value": None if value is None else float(value), "unit": unit}


def line_view(title, series, x="t", x_label="time", x_unit="s", marker="playback", log=False):
    return {"type": "line", "title": title, "x": x, "x_label": x_label, "x_unit": x_unit, "series": series,
            "marker": marker, "log": log}


def curve(key, label, unit, axis="left", dash=None):
    """One line of a line view; ``dash`` [on, off] in pixels draws it dashed (a true value beside its estimate)."""
    spec = {"key": key, "label": label, "unit": unit, "axis": axis}
    if dash is not None:
        spec["dash"] = [float(v) for v in dash]
    return spec


BASE_PATH_COLORS = {"reference": "#d1495b", "robot": "#00798c"}


def feedforward_view(what, channel, unit):
    """One channel's unknown dynamics f (from the real robot), the feed-forward f_hat and the feedback."""
    return line_view("{}: the unknown dynamics f, the feed-forward, the feedback".format(what), [
        curve("f_" + channel, "f (true)", unit), curve("ff_" + channel, "feed-forward", unit),
        curve("fb_" + channel, "feedback K_s s + robust", unit)])


def run_notes(metrics):
    """What a student should be told about a run that finished: saturation, chattering, clipped CMAC inputs."""
    notes = [metrics[key] for key in ("saturation_note", "chattering_note") if metrics.get(key)]
    clipped = metrics.get("cmac_clipped_share") or 0.0
    if clipped > 0.0:
        notes.append("{:.1f} % of the CMAC's inputs fell outside its input ranges and were clipped".format(
            100.0 * clipped))
    return notes
