"""A table of measured results over several runs, for the results chapter (``mmlab results`` runs them).

The spec lists runs (a label, a scenario file, overrides) and the metrics to show; every cell is
measured by running the scenario, never written by hand.  The thesis reports no numbers
for these runs, so the table has nothing of the thesis's to compare.
"""
from __future__ import annotations

import math

from .registry import metric_labels



FIXED_RANGE = (1e-3, 1e3)  # a column whose nonzero numbers all lie in this range is printed fixed, else scientific


def _numbers(value):
    if isinstance(value, bool) or value is None:
        return []
    if isinstance(value, list):
        return [n for v in value for n in _numbers(v)]
    return [value] if isinstance(value, (int, float)) and math.isfinite(value) and value != 0 else []


def column_style(values):
    """"fixed" when every nonzero finite number of a column's ``values`` lies within FIXED_RANGE in size, else
    "scientific": one number format per column, so 0.00015 never stands beside 4.18e-05."""
    sizes = [abs(v) for v in _numbers(list(values))]
    return "fixed" if all(FIXED_RANGE[0] <= v < FIXED_RANGE[1] for v in sizes) else "scientific"


def _cell(value, style="fixed"):
    """One cell in its column's ``style``: three significant digits, fixed (``0.0123``) or scientific
    (``1.23e-02``); 0, infinities and NaN as themselves; None "never"; booleans "yes" / "no".

        >>> _cell(0.000152, "scientific"), _cell(4.18e-05, "scientific"), _cell(0.0123), _cell(12.345)
        ('1.52e-04', '4.18e-05', '0.0123', '12.3')
    """
    if value is None:
        return "never"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, list):
        return ", ".join(_cell(v, style) for v in value)
    if value == 0 or not math.isfinite(value):
        return "{:g}".format(value)
    if style == "scientific":
        return "{:.2e}".format(value)
    return "{:.3g}".format(value)


def check_spec(spec):
    """ValueError naming the metrics a table spec asks for that no kind measures."""
    known = metric_labels()
    unknown = [key for key in spec["metrics"] if key not in known]
    if unknown:
        raise ValueError("metrics: unknown {}; known: {}".format(", ".join(unknown), ", ".join(known)))


def results_table(spec, traces):
    """The table of ``spec``'s runs, one finished Trace each (in the order of ``spec["runs"]``).

    {"columns": [(key, label, unit)], "rows": [{"label", "scenario", "set", "cells": [...], "diverged"}]}.
    """
    check_spec(spec)
    metrics = spec["metrics"]
    traces = list(traces)
    styles = [column_style(t.metrics.get(key) for t in traces) for key in metrics]
    rows = []
    for entry, trace in zip(spec["runs"], traces):
        m = trace.metrics
        rows.append({"label": entry["label"], "scenario": entry["scenario"], "set": entry.get("set") or {},
                     "cells": [_cell(m.get(key), style) if key in m else "n/a" for key, style in zip(metrics, styles)],
                     "diverged": bool(m.get("diverged"))})
    labels = metric_labels()
    return {"columns": [[key, labels[key][0], labels[key][1]] for key in metrics], "rows": rows}
