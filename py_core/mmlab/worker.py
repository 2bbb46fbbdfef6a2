"""The page's worker entry, and what a page widget receives: shared by the build (CPython) and the
worker (Pyodide).

``widget_payload`` runs (or evaluates) a scenario (:func:`mmlab.sim.run`) and packs what the
widget draws (:mod:`mmlab.viz`): the series for the plots, the meshcat commands and frames for
the 3D view, the metrics, the status, the warnings, the named views and the control specs (unit
and range from the schema, default and provenance from the scenario).  ``handle_request`` is the
worker's entry point: JSON in, JSON out, errors carried back as data.
"""
from __future__ import annotations

import json
import platform
import sys
import time
import traceback

import numpy as np

from .scenarios.fields import Choice, Flag, Quantity
from .scenarios.load import ScenarioError, from_dict
from .sim import run
from .viz.registry import payload_builder


def control_specs(scenario, paths):
    """For each dotted path: label, unit, range and step from the schema; value and provenance from the scenario."""
    specs = []
    for path in paths:
        field = scenario.schema_field(path)
        if isinstance(field, Quantity):
            spec = dict(field.control_spec(), type="number")
            spec.update({"path": path, "value": scenario.get(path), "provenance": scenario.provenance[path]})
        elif isinstance(field, (Choice, Flag)):
            spec = {"type": "choice" if isinstance(field, Choice) else "flag", "path": path, "doc": field.doc,
                    "label": path.rsplit(".", 1)[-1].replace("_", " "), "value": scenario.get(path),
                    "options": list(field.options) if isinstance(field, Choice) else [True, False]}
        else:
            raise ValueError("control {}: not a number, choice or flag field of a {} scenario".format(
                path, scenario.kind))
        if spec["label"] is None:
            spec["label"] = path.rsplit(".", 1)[-1]
        specs.append(spec)
    return specs


def runtime_info():
    """Which interpreter produced a payload."""
    return {"python": platform.python_version(), "numpy": np.__version__,
            "implementation": "pyodide" if sys.platform == "emscripten" else platform.python_implementation()}


def widget_payload(scenario, controls=(), views=None):
    """Run or evaluate ``scenario`` and return everything its widget shows (a JSON-ready dict).

    ``views`` names the views to show, in order (default: the kind's own choice); an unknown
    name is a ValueError that lists the kind's views.
    """
    started = time.perf_counter()
    trace = run(scenario)
    payload = payload_builder(scenario.kind)(scenario, trace)
    computed = time.perf_counter()
    chosen = list(views) if views else payload["default_views"]
    unknown = [name for name in chosen if name not in payload["views"]]
    if unknown:
        raise ValueError("view(s) {} not available for a {} scenario; available: {}".format(
            ", ".join(unknown), scenario.kind, ", ".join(payload["views"])))
    payload.update({
        "scenario": {"title": scenario.values["title"], "kind": scenario.kind, "source": scenario.source,
                     "overrides": scenario.overrides, "warnings": [w.as_dict() for w in trace.warnings]},
        "controls": control_specs(scenario, controls),
        "view_order": chosen,
        "runtime": runtime_info(),
        "timing": {"compute_s": computed - started},
    })
    return payload


def handle_request(request_json):
    """The worker's entry: ``{"scenario": {...}, "overrides": {...}, "controls": [...], "source": "..."}``.

    ``views`` (optional) selects the views.  Returns JSON: ``{"ok": true, "payload": ...}``, or ``{"ok": false, "error":
    {"kind": "invalid", "problems": [...]}}`` for a refused scenario, or
    ``{"ok": false, "error": {"kind": "exception", "message", "traceback"}}``.
    """
    try:
        request = json.loads(request_json)
        scenario = from_dict(request["scenario"], request.get("source", "<page>"), request.get("overrides"))
        response = {"ok": True, "payload": widget_payload(scenario, request.get("controls", ()), request.get("views"))}
    except ScenarioError as error:
        response = {"ok": False, "error": {"kind": "invalid", "problems": [p.as_dict() for p in error.problems],
                                           "message": str(error)}}
    except Exception as error:  # carried back to the page as data, never lost
        response = {"ok": False, "error": {"kind": "exception", "message": "{}: {}".format(
            type(error).__name__, error), "traceback": traceback.format_exc()}}
    return json.dumps(response, allow_nan=False)
