"""A table of measured results over several runs, for the results chapter (``mmlab results`` runs them).

The spec lists runs (a label, a scenario file, overrides) and the metrics to show; every cell is
measured by running the scenario, never written by hand.  The thesis reports no numbers
for these runs, so the table has nothing of the thesis's to compare.
"""
from __future__ import annotations

import math

from .registry import metric_labels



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
    rows = []
    for entry, trace in zip(spec["runs"], traces):
        m = trace.metrics
        rows.append({"label": entry["label"], "scenario": entry["scenario"], "set": entry.get("set") or {},
                     "cells": [_cell(m.get(key)) if key in m else "n/a" for key in metrics],
                     "diverged": bool(m.get("diverged"))})
    labels = metric_labels()
    return {"columns": [[key, labels[key][0], labels[key][1]] for key in metrics], "rows": rows}
