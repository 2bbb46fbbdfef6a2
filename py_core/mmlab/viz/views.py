"""The view specs a page renders, and helpers to build them.

A payload's ``views`` maps a name (what a page's widget block lists) to a view
spec the page renders without knowing any physics:

* ``{"type": "meshcat"}``: the 3D view of ``meshcat`` (with playback when it has frames);
* ``{"type": "line", "title", "caption", "x", "x_label", "series": [{"key", "label", "unit", "axis",
  "reference_for"}], "marker", "log"}``: curves over ``series[x]``; ``marker`` is ``"playback"`` (follows the 3D
  view), a number, or None; a series with ``reference_for`` (a signal's key) is drawn in its signal's colour,
  dashed;
* ``{"type": "path", "title", "caption", "paths": [{"x", "y", "label", "role"}]}``: curves in a plane, equal axes;
  ``role`` ("reference", "robot", "end_effector") gives the colour the 3D view's caption names;

A plot's ``title`` is a few words (it names the figure); its ``caption`` says what it shows, with the equation or
the thesis figure it redraws.  The page picks the colours and dashes (lab/views/palette.js).
* ``{"type": "matrix", "title", "rows", "row_labels", "col_labels", "unit", "caption"}``;
* ``{"type": "values", "title", "items": [{"key", "label", "value", "unit"}]}``.
"""
from __future__ import annotations

import numpy as np

SERIES_DECIMALS = 6  # 1 micrometre / microradian: finer than any plot shows
TORQUE_LABELS = {"tau_R": "τ_R", "tau_L": "τ_L", "tau1": "τ1", "tau2": "τ2", "tau3": "τ3"}  # plot labels
OK = {"diverged": False, "diverged_at": None, "reason": None}


def rounded(values):
    return np.round(np.asarray(values, dtype=float), SERIES_DECIMALS).tolist()


def significant(values, digits=6):
    """Round to significant digits, for small quantities plotted on log axes (errors, drifts)."""
    values = np.asarray(values, dtype=float)
    return [float("{:.{}g}".format(v, digits)) for v in values]


def value_item(key, label, value, unit=""):
    return {"key": key, "label": label, "value": None if value is None else float(value), "unit": unit}


def line_view(title, series, x="t", x_label="time", x_unit="s", marker="playback", log=False, caption=None):
    """A line plot: ``title`` a few words, ``caption`` (optional) what it shows.

        >>> line_view("Errors", [curve("e1", "e1", "m")], caption="e1 over time.")["caption"]
        'e1 over time.'
    """
    spec = {"type": "line", "title": title, "x": x, "x_label": x_label, "x_unit": x_unit, "series": series,
            "marker": marker, "log": log}
    if caption:
        spec["caption"] = caption
    return spec


def curve(key, label, unit, axis="left", dash=None, reference_for=None):
    """One line of a line view.  ``reference_for`` (the key of a signal in the same view) marks a reference or true
    value: the page draws it in its signal's colour, dashed.  ``dash`` [on, off] in pixels draws a stand-alone
    series dashed (a cap, a bound)."""
    spec = {"key": key, "label": label, "unit": unit, "axis": axis}
    if dash is not None:
        spec["dash"] = [float(v) for v in dash]
    if reference_for is not None:
        spec["reference_for"] = reference_for
    return spec


def path_view(title, paths, caption=None):
    """A path plot (x-y, equal axes): ``paths`` from :func:`path`."""
    spec = {"type": "path", "title": title, "paths": paths}
    if caption:
        spec["caption"] = caption
    return spec


def path(x, y, label, role=None):
    """One curve of a path view: the series keys of its x and y, its label, and its ``role`` ("reference", "robot",
    "end_effector": the colour the 3D view's caption names; the reference dashed), or None."""
    spec = {"x": x, "y": y, "label": label}
    if role is not None:
        spec["role"] = role
    return spec


def feedforward_view(what, channel, unit):
    """One channel's unknown dynamics f (from the real robot), the feed-forward f_hat and the feedback; ``what``
    names the channel in a word or two (the title: "Yaw moment: feed-forward")."""
    return line_view("{}: feed-forward".format(what), [
        curve("f_" + channel, "f (true)", unit), curve("ff_" + channel, "feed-forward", unit),
        curve("fb_" + channel, "feedback K_s s + robust", unit)],
        caption="{}: the unknown dynamics f (from the real robot), the CMAC's feed-forward f̂ that should cancel "
                "it, and the feedback K_s s + robust term that handles the rest.".format(what))


def run_notes(metrics):
    """What a student should be told about a run that finished: saturation, chattering, clipped CMAC inputs."""
    notes = [metrics[key] for key in ("saturation_note", "chattering_note") if metrics.get(key)]
    clipped = metrics.get("cmac_clipped_share") or 0.0
    if clipped > 0.0:
        notes.append("{:.1f} % of the CMAC's inputs fell outside its input ranges and were clipped".format(
            100.0 * clipped))
    return notes
