"""Graded exercises: one set of checks for the page's "Check" button and for CI.

- :mod:`.checks`: declare checks (:func:`check`) and judge answers (:func:`expect_close` ...);
- :mod:`.exercise`: exercise folders (statement, starter, checks, solution; hidden checks);
- :mod:`.student`: the student's functions as the checks call them, loaded here (page, tests);
- :mod:`.sandbox`: the same in a child process with time and memory limits (CI; CPython only);
- :mod:`.runner`: running checks, and Gradescope's results.json;
- :mod:`.page`: the worker's entry for the page's exercise widget.
"""
from .checks import (Check, CheckFailed, StudentError, as_array, call_text, central_differences, check, expect,
                     expect_close, finite_number, Named, random_inputs)
from .exercise import Exercise, ExerciseError, list_exercises, load_exercise
from .runner import CheckResult, results_json, run_checks
from .student import LocalStudent

__all__ = ["Check", "CheckFailed", "StudentError", "as_array", "call_text", "central_differences", "check",
           "expect", "expect_close", "finite_number", "Named", "random_inputs", "Exercise", "ExerciseError",
           "list_exercises", "load_exercise", "CheckResult", "results_json", "run_checks", "LocalStudent"]
