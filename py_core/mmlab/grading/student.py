"""The student's functions as the checks see them: ``student.NAME(...)``.

:class:`LocalStudent` loads the submission's source into a fresh module in this interpreter: the
page's worker uses it (the worker is the sandbox there: the page terminates it past the time
limit), and so do the tests of the exercises.  :class:`mmlab.grading.sandbox.SandboxedStudent`
runs the submission in a child process with limits, for CI.  Both pass copies through
:mod:`mmlab.grading.protocol`, so a function behaves the same in both.
"""
from __future__ import annotations

import errno
import traceback
import types
import warnings

from .checks import StudentError
from .protocol import Unreadable, round_trip
from .syntax import syntax_problem

SUBMISSION_FILE = "submission.py"
MESSAGE_CHARS = 4000  # what is kept of an exception's message


class Student(object):
    """The calls a check makes; subclasses define ``_call(name, args, kwargs)``."""

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)

        def call(*args, **kwargs):
            return self._call(name, args, kwargs)
        call.__name__ = name
        return call

    def _begin_check(self, check):
        """A new check starts (its time limit applies from here)."""

    def _close(self):
        """Release what the student holds (a process)."""

    def _load_problem(self):
        """The StudentError that stops the file loading when it is known before any check (else None)."""
        return getattr(self, "_known_load_error", None)

    def _output_of(self, phase):
        """What the student's code printed while loading (phase None) or during the named check."""
        return ""


def student_traceback(error, file_name=SUBMISSION_FILE, limit=6):
    """The last frames of ``error`` that lie in the student's file, then the error line."""
    frames = [frame for frame in traceback.extract_tb(error.__traceback__) if frame.filename == file_name]
    lines = ["  {} line {}, in {}: {}".format(file_name, f.lineno, f.name, (f.line or "").strip())
             for f in frames[-limit:]]
    message = str(error)
    if len(message) > MESSAGE_CHARS:  # a message of any size must not be copied whole into another
        message = message[:MESSAGE_CHARS] + "\n[... {} more characters cut by the grader]".format(
            len(message) - MESSAGE_CHARS)
    return "\n".join(lines + ["{}: {}".format(type(error).__name__, message)])


def describe_raise(name, error, file_name=SUBMISSION_FILE):
    """(kind, message) for an exception the student's function ``name`` raised."""
    if isinstance(error, NotImplementedError):
        return "not_written", "{} is not written yet (it raised NotImplementedError)".format(name)
    if isinstance(error, SystemExit):
        return "raised", "{} called sys.exit({!r}); a graded function must return its answer".format(name, error.code)
    if isinstance(error, OSError) and error.errno == errno.EFBIG:  # RLIMIT_FSIZE on the output file (CI)
        return "raised", "{} printed more output than the grader keeps (the limit is about 1 MiB)".format(name)
    if isinstance(error, KeyboardInterrupt):
        return "raised", "{} raised KeyboardInterrupt".format(name)
    return "raised", "{} raised {}:\n{}".format(name, type(error).__name__, student_traceback(error, file_name))


def syntax_error(source, file_name=SUBMISSION_FILE):
    """StudentError(syntax) when ``source`` does not parse under the page's Python 3.8, else None.

    The error's ``syntax`` is where and what (:meth:`mmlab.grading.syntax.SyntaxProblem.as_dict`),
    for the page to mark the line in the editor.
    """
    problem = syntax_problem(source, file_name)
    if problem is None:
        return None
    error = StudentError("syntax", problem.message)
    error.syntax = problem.as_dict()
    return error


def load_source(source, file_name=SUBMISSION_FILE):
    """The student's file as a fresh module, or StudentError(load) saying what went wrong where."""
    module = types.ModuleType("submission")
    module.__file__ = file_name
    refused = syntax_error(source, file_name)
    if refused is not None:
        raise refused
    try:
        code = compile(source, file_name, "exec")
    except (SyntaxError, ValueError) as error:  # syntax_problem compiled it already: not expected here
        raise StudentError("load", "your file does not compile: {}".format(error))
    try:
        exec(code, module.__dict__)
    except BaseException as error:  # SystemExit and KeyboardInterrupt too: the file must load
        if isinstance(error, SystemExit):
            raise StudentError("load", "your file called sys.exit({!r}) while loading".format(error.code))
        raise StudentError("load", "your file raised {} while loading:\n{}".format(
            type(error).__name__, student_traceback(error, file_name)))
    return module


def call_function(module, name, args, kwargs, file_name=SUBMISSION_FILE):
    """Call ``module.name`` and return its result; StudentError for a missing function or a raise."""
    function = getattr(module, name, None)
    if function is None:
        raise StudentError("missing", "your file has no function {}".format(name))
    if not callable(function):
        raise StudentError("missing", "{} in your file is a {}, not a function".format(name, type(function).__name__))
    try:
        with warnings.catch_warnings():  # the student's RuntimeWarnings are not the grader's to print
            warnings.simplefilter("ignore")
            return function(*args, **kwargs)
    except BaseException as error:
        kind, message = describe_raise(name, error, file_name)
        raise StudentError(kind, message)


class LocalStudent(Student):
    """The submission's source loaded in this interpreter (the page's worker, and tests)."""

    def __init__(self, source, file_name=SUBMISSION_FILE):
        self._file_name = file_name
        try:
            self._module, self._load_error = load_source(source, file_name), None
        except StudentError as error:
            self._module, self._load_error = None, error
        self._known_load_error = self._load_error

    def _call(self, name, args, kwargs):
        if self._load_error is not None:
            raise self._load_error
        args, kwargs = round_trip(list(args)), round_trip(dict(kwargs))
        result = call_function(self._module, name, args, kwargs, self._file_name)
        try:
            return round_trip(result)
        except Unreadable as error:
            raise StudentError("unreadable", "{} returned {}; return numbers, lists or NumPy arrays".format(
                name, error))
