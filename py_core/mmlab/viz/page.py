"""What a page widget receives: one function shared by the build (CPython) and the worker (Pyodide).

``widget_payload`` runs a scenario and packs what the widget draws: the
series for the plots, the meshcat commands and frames for the 3D view, the
metrics, the status, and the control specs (unit and range from the schema,
default and provenance from the scenario).  ``handle_request`` is the
worker's entry point: JSON in, JSON out, errors carried back as data.
"""
from __future__ import annotations

import json
import platform
import sys
import time
import traceback

import numpy as np

from ..scenarios.fields import Quantity
from ..scenarios.load import ScenarioError, from_dict
from ..sim.runner import run
from .meshcat import scene_to_meshcat
from .scene import base_tracking_scene

SERIES_DECIMALS = 6  # 1 micrometre / microradian: finer than any plot shows


def control_specs(scenario, paths):
    """For each dotted path: label, unit, range and step from the schema; value and provenance from the scenario."""
    specs = []
    for path in paths:
        field = scenario.schema_field(path)
        if not isinstance(field, Quantity):
            raise ValueError("control {}: not a number field of a {} scenario".format(path, scenario.kind))
        spec = field.control_spec()
        spec.update({"path": path, "value": scenario.get(path), "provenance": scenario.provenance[path]})
        if spec["label"] is None:
            spec["label"] = path.rsplit(".", 1)[-1]
        specs.append(spec)
    return specs


def runtime_info():
    """Which interpreter produced a payload."""
    return {"python": platform.python_version(), "numpy": np.__version__,
            "implementation": "pyodide" if sys.platform == "emscripten" else platform.python_implementation()}


def widget_payload(scenario, controls=()):
    """Run ``scenario`` and return everything its widget shows (a JSON-ready dict)."""
    started = time.perf_counter()
    trace = run(scenario)
    simulated = time.perf_counter()
    series, units = trace.flat_columns(SERIES_DECIMALS)
    scene = base_tracking_scene(scenario.values["robot"], trace)
    packed = time.perf_counter()
    return {
        "scenario": {"title": scenario.values["title"], "kind": scenario.kind, "source": scenario.source,
                     "overrides": scenario.overrides,
                     "warnings": [w.as_dict() for w in scenario.warnings]},
        "controls": control_specs(scenario, controls),
        "series": series,
        "units": units,
        "metrics": trace.metrics,
        "status": trace.status,
        "meshcat": scene_to_meshcat(scene),
        "runtime": runtime_info(),
        "timing": {"simulate_s": simulated - started, "pack_s": packed - simulated},
    }


def handle_request(request_json):
    """The worker's entry: ``{"scenario": {...}, "overrides": {...}, "controls": [...], "source": "..."}``.

    Returns JSON: ``{"ok": true, "payload": ...}``, or ``{"ok": false, "error":
    {"kind": "invalid", "problems": [...]}}`` for a refused scenario, or
    ``{"ok": false, "error": {"kind": "exception", "message", "traceback"}}``.
    """
    try:
        request = json.loads(request_json)
        scenario = from_dict(request["scenario"], request.get("source", "<page>"), request.get("overrides"))
        response = {"ok": True, "payload": widget_payload(scenario, request.get("controls", ()))}
    except ScenarioError as error:
        response = {"ok": False, "error": {"kind": "invalid", "problems": [p.as_dict() for p in error.problems],
                                           "message": str(error)}}
    except Exception as error:  # carried back to the page as data, never lost
        response = {"ok": False, "error": {"kind": "exception", "message": "{}: {}".format(
            type(error).__name__, error), "traceback": traceback.format_exc()}}
    return json.dumps(response, allow_nan=False)
