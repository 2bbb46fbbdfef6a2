"""Running checks against a student and reporting in Gradescope's results.json format.

Gradescope's format: ``{"score", "max_score", "execution_time", "output", "output_format",
"tests": [{"name", "score", "max_score", "output", "output_format", "visibility", "status",
"extra_data": {"seconds"}}]}``;
the same record feeds the page.  Feedback is plain text (``output_format: text``), made printable
and bounded here whatever the student's code put in it (:mod:`.text`).
"""
from __future__ import annotations

import os
import time
import traceback

from .checks import CheckFailed, StudentError
from .text import printable

STATUS_PASSED, STATUS_FAILED = "passed", "failed"
NOT_LOADED = "not run: your file did not load (the reason is given once, above the checks)"
OUTPUT_FORMAT = "text"
MESSAGE_CHARS = 12000  # one check's feedback: the verdict, a quoted student message and output


class CheckResult(object):
    """One check's outcome: score out of points, its message and how long it took [s]."""

    __slots__ = ("name", "points", "score", "passed", "message", "hint", "visibility", "seconds", "kind", "printed")

    def __init__(self, check, passed, message, seconds, kind=None, printed=""):
        self.name, self.points, self.hint, self.visibility = check.name, check.points, check.hint, check.visibility
        self.passed, self.seconds, self.kind = passed, seconds, kind
        message = printable(message)
        if len(message) > MESSAGE_CHARS:
            message = message[:MESSAGE_CHARS] + "\n[... {} more characters cut by the grader]".format(
                len(message) - MESSAGE_CHARS)
        self.message, self.printed = message, printed
        self.score = check.points if passed else 0.0

    def output(self):
        """The text the student reads: the verdict, the hint when it failed, what the code printed."""
        text = self.message
        if not self.passed and self.hint and self.kind != "not_loaded":  # no hint for a check that did not run
            text += "\nHint: " + self.hint
        if self.printed:
            text += "\nYour code printed during this check:\n" + self.printed
        return text

    def as_test(self):
        return {"name": self.name, "score": self.score, "max_score": self.points, "output": self.output(),
                "output_format": OUTPUT_FORMAT, "visibility": self.visibility,
                "status": STATUS_PASSED if self.passed else STATUS_FAILED,
                "extra_data": {"seconds": round(self.seconds, 3)}}


def run_check(check, student):
    """Run one check; never raises for anything the student's code did (GraderStopped passes through)."""
    started = time.perf_counter()
    student._begin_check(check)
    try:
        message = check.function(student)
        passed, kind = True, None
        message = message if isinstance(message, str) and message else "passed"
    except CheckFailed as failure:
        passed, message, kind = False, str(failure), "wrong"
    except StudentError as error:
        passed, message, kind = False, str(error), error.kind
    except Exception as error:  # the check could not judge what came back: no points, and say so
        passed, kind = False, "check_error"
        message = "the check could not judge your answer ({}: {})".format(type(error).__name__, error)
        frames = traceback.extract_tb(error.__traceback__)
        if frames:
            message += " [{} line {}]".format(os.path.basename(frames[-1].filename), frames[-1].lineno)
    return CheckResult(check, passed, message, time.perf_counter() - started, kind, student._output_of(check.name))


def run_checks(checks, student, progress=None, results=None):
    """Run ``checks`` in order against ``student``; a list of CheckResult.

    progress(i, n, name, results) before each check; results: a list to append to (so a caller
    keeps the results so far when grading is stopped part way).
    """
    results = [] if results is None else results
    refused = student._load_problem()
    if refused is not None:  # one reason for the whole file, reported once by the caller; each check scores 0
        student._close()
        results.extend(CheckResult(check, False, NOT_LOADED, 0.0, "not_loaded") for check in checks)
        return results
    try:
        for index, check in enumerate(checks):
            if progress is not None:
                progress(index, len(checks), check.name, results)
            results.append(run_check(check, student))
    finally:
        student._close()
    return results


def results_json(results, seconds, output="", load_error=None):
    """Gradescope's results.json for one submission.

    load_error: the StudentError that kept the file from loading (:meth:`Student._load_problem`);
    the record then has ``load_error``: ``{"kind", "message"}`` and, for a syntax error, ``syntax``
    (line, column, construct, since, message) for the page to mark the line.
    """
    record = {"score": sum(r.score for r in results), "max_score": sum(r.points for r in results),
              "execution_time": round(seconds, 3), "output": printable(output), "output_format": OUTPUT_FORMAT,
              "tests": [r.as_test() for r in results]}
    if load_error is not None:
        record["load_error"] = {"kind": load_error.kind, "message": printable(str(load_error))}
        if getattr(load_error, "syntax", None):
            record["load_error"]["syntax"] = dict(load_error.syntax)
    return record


def summary_line(results):
    """``7/10 points, 3 of 4 checks passed``."""
    score, total = sum(r.score for r in results), sum(r.points for r in results)
    return "{:g}/{:g} points, {} of {} checks passed".format(score, total, sum(r.passed for r in results),
                                                             len(results))
