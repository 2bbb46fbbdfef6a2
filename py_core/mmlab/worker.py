"""The page's worker entry, and what a page widget receives: shared by the build (CPython) and the
worker (Pyodide).

``widget_payload`` runs (or evaluates) a scenario (:func:`mmlab.sim.run`) and packs what the
widget draws (:mod:`mmlab.viz`): the series for the plots, the meshcat commands and frames for
the 3D view, the metrics, the status, the warnings, the named views and the control specs (unit
and range from the schema, default and provenance from the scenario).  ``handle_request`` is the
worker's entry point: JSON in, JSON out, errors carried back as data.

Optional engines.  A scenario may ask for an engine that needs a package the page's Python may
lack: ``simulation.engine: pymunk`` needs pymunk, which the bundled runtime (Pyodide 0.17.1) cannot
have and the cdn runtime loads on demand (cffi from the Pyodide CDN, the wheel from the site).  The
rule is here, one place for both runtimes: when the package cannot be imported, ``handle_request``
runs the scenario with the engine that stands in (``lab``, the lab's own planar model) and says so in
the payload's notes, never silently.  ``missing_packages`` tells the page's worker what a request
would need, so that it can try to load it first; ``package_unavailable`` records why a load failed,
and the note then says that too.  The build's bake (``widget_payload``) has no such rule: a baked
run is drawn by the engine its scenario names, or the bake fails.

Live settings.  A scenario may also name the step and horizon of its live re-run (``simulation.live``, the
pair_transport kind's): ``handle_request`` runs those instead of the scenario's own ``simulation.dt`` and
``simulation.duration`` and says so in the payload's notes, with what they cost in accuracy
(:func:`choose_live`); the bake again never does.
"""
from __future__ import annotations

import importlib
import json
import platform
import sys
import time
import traceback

import numpy as np

from .scenarios.fields import Choice, Flag, Matrix, Quantity, Vector
from .scenarios.load import ScenarioError, from_dict
from .sim import run
from .viz.registry import payload_builder


class ControlRangeError(ValueError):
    """A widget's teaching range that cannot be: which control, why, and what is allowed."""


def control_specs(scenario, paths, ranges=None, labels_html=None):
    """For each dotted path: label, unit, range and step from the schema; value and provenance from the scenario.

    ``ranges`` (a widget block's ``ranges:``) maps a number control's path to its teaching range, [low, high] or
    [low, high, step]: the span of its slider, inside the schema's limits and holding the scenario's value
    (:meth:`mmlab.scenarios.fields.Quantity.teaching_range`).  A number control's spec then has ``range`` =
    [low, high] and that ``step``; without one, ``range`` is None and the page's slider spans the schema's limits.
    A range that cannot be, or one for a path that is not a number control of the list, is a ControlRangeError
    naming the control.  The number box still takes anything the schema allows (``minimum`` ... ``maximum``, in
    words ``allowed``).  ``labels_html`` ({tex: html}, the build's KaTeX of the TeX labels) gives a control whose
    field has a ``tex`` label its ``label_html``.
    """
    ranges = {} if ranges is None else ranges
    if not isinstance(ranges, dict):
        raise ControlRangeError("ranges: must be a mapping of control paths to [low, high] (or [low, high, step])")
    for path in ranges:
        if path not in paths:
            raise ControlRangeError("ranges: {}: not one of the widget's controls; allowed: {}".format(
                path, ", ".join(paths) or "(no controls)"))
    specs = []
    for path in paths:
        field = scenario.schema_field(path)
        if isinstance(field, Quantity):
            # a list field is edited as text on the page: "vector" (numbers), "matrix" (rows separated by ";")
            kind = "vector" if isinstance(field, Vector) else "matrix" if isinstance(field, Matrix) else "number"
            spec = dict(field.control_spec(), type=kind)
            spec.update({"path": path, "value": scenario.get(path), "provenance": scenario.provenance[path],
                         "range": None})
        elif isinstance(field, (Choice, Flag)):
            spec = {"type": "choice" if isinstance(field, Choice) else "flag", "path": path, "doc": field.doc,
                    "label": path.rsplit(".", 1)[-1].replace("_", " "), "value": scenario.get(path),
                    "options": list(field.options) if isinstance(field, Choice) else [True, False]}
        else:
            raise ValueError("control {}: not a number, choice or flag field of a {} scenario".format(
                path, scenario.kind))
        if path in ranges:
            if spec["type"] != "number":
                raise ControlRangeError("control {}: ranges: a {} control has no slider; a teaching range is for "
                                        "number controls".format(path, spec["type"]))
            try:
                low, high, step = field.teaching_range(ranges[path], spec["value"])
            except ValueError as error:
                raise ControlRangeError("control {}: ranges: {}: {}".format(path, _range_shown(ranges[path]), error))
            spec.update({"range": [low, high], "step": step})
        if spec["label"] is None:
            spec["label"] = path.rsplit(".", 1)[-1]
        html = (labels_html or {}).get(spec.get("tex"))
        if isinstance(html, str):
            spec["label_html"] = html
        specs.append(spec)
    return specs


def _range_shown(given):
    try:
        return json.dumps(given)
    except (TypeError, ValueError):
        return repr(given)[:80]


def runtime_info():
    """Which interpreter produced a payload."""
    return {"python": platform.python_version(), "numpy": np.__version__,
            "implementation": "pyodide" if sys.platform == "emscripten" else platform.python_implementation()}


def widget_payload(scenario, controls=(), views=None, progress=None, ranges=None, labels_html=None):
    """Run or evaluate ``scenario`` and return everything its widget shows (a JSON-ready dict).

    ``views`` names the views to show, in order (default: the kind's own choice); an unknown
    name is a ValueError that lists the kind's views.  ``progress(fraction)`` is handed to the run
    (:func:`mmlab.sim.run`: the kinds that report progress call it).  ``ranges``: the controls' teaching
    ranges (:func:`control_specs`), checked before the run; ``labels_html`` their typeset labels.
    """
    specs = control_specs(scenario, controls, ranges, labels_html)
    started = time.perf_counter()
    trace = run(scenario, progress)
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
        "controls": specs,
        "view_order": chosen,
        "runtime": runtime_info(),
        "timing": {"compute_s": computed - started},
    })
    engine = engine_record(scenario)
    if engine is not None:  # which engines drew it (the build and the page's worker read it)
        payload["engine"] = engine
    return payload


# The scenario fields that name an engine, and the engines that need a package the page's Python may lack:
# engine -> (the package it imports, the engine that stands in for it).
ENGINE_FIELD, COMPARE_FIELD = "simulation.engine", "simulation.compare_engine"
OPTIONAL_ENGINES = {"pymunk": ("pymunk", "lab")}
_UNAVAILABLE = {}  # package -> why the page's worker could not load it (package_unavailable)


def package_unavailable(package, reason):
    """Record that ``package`` could not be loaded here, and why (the page's worker calls this)."""
    _UNAVAILABLE[str(package)] = str(reason)


def importable(package):
    """Whether ``package`` can be imported in this interpreter."""
    try:
        importlib.import_module(package)
    except ImportError:
        return False
    return True


def _engines(scenario):
    """``{field: engine}`` for the engine fields the scenario has (none: an empty dict)."""
    found = {}
    for path in (ENGINE_FIELD, COMPARE_FIELD):
        if scenario.schema_field(path) is None:
            continue
        try:
            found[path] = scenario.get(path)
        except KeyError:  # an optional field left out
            pass
    return found


def _packages(engines):
    return sorted(set(OPTIONAL_ENGINES[e][0] for e in engines.values() if e in OPTIONAL_ENGINES))


def missing_packages(request_json):
    """The optional packages the request's scenario asks for that cannot be imported here (JSON list).

    The page's worker calls it before a run, to load what it can; a request that does not validate
    needs nothing (handle_request then reports its problems).
    """
    try:
        request = json.loads(request_json)
        scenario = from_dict(request["scenario"], request.get("source", "<page>"), request.get("overrides"))
        packages = _packages(_engines(scenario))
    except Exception:  # the run itself reports what is wrong
        packages = []
    return json.dumps([name for name in packages if not importable(name)])


def engine_record(scenario, requested=None, reason=None):
    """What a payload says about its engines: ``{"requested", "used", "packages", "reason"}``, or None."""
    used = _engines(scenario)
    if not used:
        return None
    return {"requested": dict(requested or used), "used": used, "packages": _packages(used), "reason": reason}


def choose_engine(scenario, baked=None):
    """The scenario to run here, its engine record and a note: ``(scenario, engine, note)``.

    When an engine the scenario names (``simulation.engine``, ``simulation.compare_engine``) needs a
    package that cannot be imported, the scenario is re-made without it: the run's engine becomes the
    stand-in (the ``lab`` engine; a comparison with the stand-in, now the run itself, is dropped),
    a comparison with it is dropped, and ``note`` says so and why (and, when ``baked`` -- the scenario
    the build baked -- was drawn by the missing engine, that the baked result was).  ``engine`` is
    None for a scenario without engine fields.
    """
    requested = _engines(scenario)
    if not requested:
        return scenario, None, None
    engine = requested.get(ENGINE_FIELD)
    compare = requested.get(COMPARE_FIELD, "none")
    missing = [e for e in (engine, compare) if e in OPTIONAL_ENGINES and not importable(OPTIONAL_ENGINES[e][0])]
    if not missing:
        return scenario, engine_record(scenario), None
    overrides = dict(scenario.overrides)
    clauses = []
    if engine in missing:
        stand_in = OPTIONAL_ENGINES[engine][1]
        overrides[ENGINE_FIELD] = stand_in
        if compare == stand_in:
            overrides[COMPARE_FIELD] = "none"
        clauses.append("this re-run used the {} engine (the lab's own planar model) instead of {}".format(
            stand_in, engine))
    if compare in missing:
        overrides[COMPARE_FIELD] = "none"
        clauses.append("this re-run leaves out the comparison with {}".format(compare))
    swapped = from_dict(scenario.raw, scenario.source, overrides)
    reasons = []
    for name in sorted(set(m for m in missing)):
        package = OPTIONAL_ENGINES[name][0]
        why = _UNAVAILABLE.get(package)
        reasons.append("{} could not be loaded in this page ({})".format(package, why) if why else
                       "{} needs the online runtime (this Python has no {})".format(package, package))
    reason = "; ".join(reasons)
    note = "{}, so {}".format(reason, " and ".join(clauses))
    drawn = _engines(baked) if baked is not None else {}
    if engine in missing and drawn.get(ENGINE_FIELD) == engine:
        note += "; the baked result, computed when the site was built, was drawn by {}".format(drawn[ENGINE_FIELD])
    return swapped, engine_record(swapped, requested, reason), note


# The live rule: a scenario may name the step and horizon of its live re-run (``simulation.live``: dt, duration, a
# note with what they cost in accuracy), for runtimes where the baked run's would take too long.  Only the page's
# worker applies it (handle_request); the bake never does.
LIVE_FIELD = "simulation.live"
LIVE_APPLIES = (("dt", "simulation.dt"), ("duration", "simulation.duration"))


def _ms(seconds):
    return "{:g} ms".format(round(seconds * 1e3, 6))


def choose_live(scenario):
    """The scenario to re-run live in the page and a note: ``(scenario, note)``.

    With a ``simulation.live`` section, and a run (and its comparison, if any) in the engine the section was
    measured for (``simulation.live.engine``), the re-run takes its ``dt`` and ``duration`` for ``simulation.dt`` and
    ``simulation.duration`` (either one the request itself overrides stays the request's), and ``note`` says what
    it used against the scenario's own settings, what the metrics then cover, and the section's ``note`` (what
    the live settings cost in accuracy).  Without one, or when it changes nothing: ``(scenario, None)``.
    """
    if scenario.schema_field(LIVE_FIELD) is None:
        return scenario, None
    try:
        live = scenario.get(LIVE_FIELD)
    except KeyError:  # the optional section left out
        return scenario, None
    engines = set(e for e in _engines(scenario).values() if e != "none")
    if engines != {live["engine"]}:  # measured for one engine (pymunk at the lab's live step drops the beam)
        return scenario, None
    overrides = dict(scenario.overrides)
    changed = {}
    for key, path in LIVE_APPLIES:
        if path not in overrides and live[key] != scenario.get(path):
            overrides[path] = live[key]
            changed[key] = (scenario.get(path), live[key])
    if not changed:
        return scenario, None
    swapped = from_dict(scenario.raw, scenario.source, overrides)
    dt, duration = swapped.get("simulation.dt"), swapped.get("simulation.duration")
    used = "this live re-run used the control period dt = {} over {:g} s".format(_ms(dt), duration)
    baked = []
    if "dt" in changed:
        baked.append("dt = {}".format(_ms(changed["dt"][0])))
    if "duration" in changed:
        baked.append("{:g} s".format(changed["duration"][0]))
    note = "{} (the baked run: {}), to keep it short in this browser's Python".format(used, " over ".join(baked))
    if "duration" in changed and changed["duration"][1] < changed["duration"][0]:
        note += "; its plots and metrics cover those {:g} s".format(duration)
    if live.get("note"):
        note += "; " + live["note"]
    return swapped, note


def handle_request(request_json, progress=None):
    """The worker's entry: ``{"scenario": {...}, "overrides": {...}, "controls": [...], "source": "..."}``.

    ``progress(fraction)`` (optional; the page's worker passes a JavaScript function) is called as a long run
    goes, fraction in [0, 1].

    ``views`` (optional) selects the views.  Returns JSON: ``{"ok": true, "payload": ...}``, or ``{"ok": false, "error":
    {"kind": "invalid", "problems": [...]}}`` for a refused scenario, or
    ``{"ok": false, "error": {"kind": "exception", "message", "traceback"}}``.
    """
    try:
        request = json.loads(request_json)
        source = request.get("source", "<page>")
        scenario = from_dict(request["scenario"], source, request.get("overrides"))
        baked = from_dict(request["scenario"], source) if request.get("overrides") else scenario
        scenario, engine, note = choose_engine(scenario, baked)
        scenario, live_note = choose_live(scenario)
        payload = widget_payload(scenario, request.get("controls", ()), request.get("views"), progress)
        if engine is not None:
            payload["engine"] = engine
        notes = [n for n in (note, live_note) if n]
        if notes:
            payload["notes"] = list(payload.get("notes") or []) + notes
        response = {"ok": True, "payload": payload}
    except ScenarioError as error:
        response = {"ok": False, "error": {"kind": "invalid", "problems": [p.as_dict() for p in error.problems],
                                           "message": str(error)}}
    except Exception as error:  # carried back to the page as data, never lost
        response = {"ok": False, "error": {"kind": "exception", "message": "{}: {}".format(
            type(error).__name__, error), "traceback": traceback.format_exc()}}
    return json.dumps(response, allow_nan=False)
