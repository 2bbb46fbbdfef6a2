"""The page's "Check" button: the public checks on the editor's content, in the worker.

``check_request`` is the worker's entry for exercises (JSON in, JSON out, like
:func:`mmlab.viz.page.handle_request`).  The worker is the sandbox in the page: the main thread
terminates it when a check goes over its time limit, and the editor keeps the code.
"""
from __future__ import annotations

import json
import time
import traceback

from .exercise import ExerciseError, checks_module
from .runner import results_json, run_checks, summary_line
from .student import LocalStudent


def check_source(checks_source, code, label="checks.py"):
    """Gradescope-style results of the public checks in ``checks_source`` on the student's ``code``."""
    started = time.perf_counter()
    _, checks = checks_module(checks_source, label)
    student = LocalStudent(code)
    results = run_checks(checks, student)
    return results_json(results, time.perf_counter() - started, summary_line(results), student._load_problem())


def check_request(request_json):
    """``{"exercise": name, "checks_source": text, "code": text}`` -> JSON ``{"ok": true, "results": {...}}``.

    Errors come back as data: ``{"ok": false, "error": {"kind", "message"}}``.
    """
    try:
        request = json.loads(request_json)
        label = "exercises/{}/checks.py".format(request.get("exercise", "exercise"))
        response = {"ok": True, "results": check_source(request["checks_source"], request["code"], label)}
    except ExerciseError as error:
        response = {"ok": False, "error": {"kind": "exercise", "message": str(error)}}
    except Exception as error:
        response = {"ok": False, "error": {"kind": "exception", "message": "{}: {}".format(type(error).__name__, error),
                                           "traceback": traceback.format_exc()}}
    return json.dumps(response, allow_nan=False)
