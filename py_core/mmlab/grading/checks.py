"""Checks: named, scored tests of a student's functions; one set serves the page and CI.

A check is a function of one argument, ``student``, decorated with :func:`check`::

    @check("straight line: both tracks at the same rate", points=2,
           hint="v is the mean of the track speeds, r (w_R + w_L) / 2")
    def straight_line(student):
        got = student.body_velocity(3.0, 3.0, 0.05, 0.4)
        expect_close(got, base.body_velocity_from_track_rates([3.0, 3.0], 0.05, 0.4),
                     call="body_velocity(3.0, 3.0, 0.05, 0.4)")

``student.NAME(...)`` calls the student's function NAME with copies of the arguments and returns
a copy of its result (:mod:`mmlab.grading.protocol`); the check computes the expected answer with
mmlab's reference implementation and judges.  A check passes when it returns; it fails when it
raises :class:`CheckFailed` (the helpers below do, with what was expected, what came back and on
which input) or when the student's code fails (:class:`StudentError`: missing, not written yet,
raised, too slow, crashed).
"""
from __future__ import annotations

import math

import numpy as np

from .protocol import short
from .text import quoted

DETAIL_CHARS = 4000  # what is kept of a student's message in feedback

VISIBILITIES = ("visible", "hidden", "after_due_date", "after_published")  # Gradescope's


class CheckFailed(Exception):
    """The student's answer is wrong; the message is for the student."""


class StudentError(Exception):
    """The student's code could not answer.

    kind: ``missing`` (no such function), ``not_written`` (raised NotImplementedError),
    ``raised``, ``unreadable`` (returned something that is not data), ``timeout``, ``crashed``
    (the process ended), ``load`` (the file failed to load), ``syntax`` (it does not parse under
    the page's Python 3.8: :mod:`mmlab.grading.syntax`), ``not_loaded`` (a check not run because the
    file did not load; the reason is reported once, for the whole file).  message: the grader's words;
    detail: the student's own text (an exception's message, a traceback), shown quoted line by
    line so that it can never pass for the grader's.
    """

    def __init__(self, kind, message, detail=None):
        Exception.__init__(self, message)
        self.kind, self.detail = kind, detail

    def __str__(self):
        message = Exception.__str__(self)
        if self.detail:
            message += "\n" + quoted(self.detail, DETAIL_CHARS)
        return message


class Check(object):
    """A check's declaration: name, points, hint, time limit [s], visibility, and its function."""

    __slots__ = ("name", "points", "hint", "time_limit", "visibility", "function")

    def __init__(self, name, points, hint, time_limit, visibility, function):
        self.name, self.points, self.hint = name, points, hint
        self.time_limit, self.visibility, self.function = time_limit, visibility, function

    def __repr__(self):
        return "Check({!r}, points={})".format(self.name, self.points)


def check(name, points=1.0, hint="", time_limit=2.0, visibility="visible"):
    """Declare a check (a decorator); see the module docstring.  time_limit: wall time [s] for its calls."""
    if not isinstance(name, str) or not name.strip():
        raise ValueError("check: name must be a non-empty string")
    if not (isinstance(points, (int, float)) and points > 0):
        raise ValueError("check {!r}: points must be a positive number, got {!r}".format(name, points))
    if not (isinstance(time_limit, (int, float)) and 0 < time_limit <= 600):
        raise ValueError("check {!r}: time_limit must be in (0, 600] s, got {!r}".format(name, time_limit))
    if visibility not in VISIBILITIES:
        raise ValueError("check {!r}: visibility must be one of {}, got {!r}".format(
            name, ", ".join(VISIBILITIES), visibility))

    def declare(function):
        function.mmlab_check = Check(name, float(points), hint, float(time_limit), visibility, function)
        return function
    return declare


def collect(namespace):
    """The checks declared in a module's namespace (a dict), in the order they are defined."""
    found = [value.mmlab_check for value in namespace.values() if hasattr(value, "mmlab_check")]
    names = [c.name for c in found]
    repeated = sorted(set(n for n in names if names.count(n) > 1))
    if repeated:
        raise ValueError("two checks share the name(s): {}".format(", ".join(repeated)))
    return found


def as_array(got, shape, call):
    """``got`` as a float array of ``shape`` (None: any), or CheckFailed saying what came back."""
    try:
        array = np.array(got, dtype=float)
    except (TypeError, ValueError):
        raise CheckFailed("{} returned {}, which is not an array of numbers".format(call, short(got)))
    if shape is not None and array.shape != tuple(shape):
        raise CheckFailed("{} returned shape {}; expected shape {} (got {})".format(
            call, array.shape, tuple(shape), short(got)))
    return array


def expect_close(got, want, call, rtol=1e-9, atol=1e-9, labels=None):
    """Pass if ``got`` matches ``want`` elementwise within ``atol + rtol |want|``; else CheckFailed.

    call: how the student's function was called, e.g. ``"track_rates(0.5, 0.2, 0.05, 0.4)"``;
    labels: for a matrix, the names of its rows and columns, so a failure names the worst entry
    (``row q2, column dq3``).  Returns ``got`` as a float array.
    """
    want = np.asarray(want, dtype=float)
    got = as_array(got, want.shape, call)
    if not np.all(np.isfinite(got)):
        raise CheckFailed("{} returned {}, which is not finite; expected {}".format(call, short(got), short(want)))
    error = np.abs(got - want)
    allowed = atol + rtol * np.abs(want)
    if np.all(error <= allowed):
        return got
    worst = int(np.argmax(error - allowed)) if error.ndim else 0
    index = tuple(int(i) for i in np.unravel_index(worst, error.shape)) if error.ndim > 1 else worst
    if labels is not None and error.ndim == 2:
        place = "row {}, column {}".format(labels[0][index[0]], labels[1][index[1]])
    else:
        place = "index {}".format(index)
    where = " (largest difference {:.3g} at {}: {:.9g} where {:.9g} is expected)".format(
        float(error.flat[worst]), place, float(got.flat[worst]), float(want.flat[worst])) \
        if error.ndim else " (difference {:.3g})".format(float(error))
    raise CheckFailed("{} returned {}; expected {} within {:g} + {:g} |expected|{}".format(
        call, short(got, 600), short(want, 600), atol, rtol, where))


def expect(condition, message):
    """CheckFailed(message) unless ``condition``."""
    if not condition:
        raise CheckFailed(message)


def call_text(name, *args, **kwargs):
    """``name(arg, ..., key=value)`` with short renderings of the values, for messages."""
    parts = [short(a, 300) for a in args] + ["{}={}".format(k, short(v, 300)) for k, v in kwargs.items()]
    return "{}({})".format(name, ", ".join(parts))


def central_differences(student_function, name, x, step, *rest):
    """The Jacobian of the student's ``name(x, *rest)`` at ``x`` by central differences: (m, n).

    Column j is ``(f(x + step e_j) - f(x - step e_j)) / (2 step)``; each call's answer must be an
    array of the same shape (CheckFailed names the call otherwise).  For checks that hold a
    student's Jacobian against the derivative of the student's own function.
    """
    x = [float(v) for v in x]
    columns, shape = [], None
    for j in range(len(x)):
        plus, minus = list(x), list(x)
        plus[j] += step
        minus[j] -= step
        ahead = as_array(student_function(plus, *rest), shape, call_text(name, plus, *rest))
        shape = ahead.shape
        behind = as_array(student_function(minus, *rest), shape, call_text(name, minus, *rest))
        columns.append((ahead - behind) / (2.0 * step))
    return np.stack(columns, axis=-1)


def random_inputs(seed, count, low, high, decimals=None):
    """``count`` uniform draws in [low, high] per component (a seeded generator: the same in every run).

    With ``decimals`` each draw is rounded to that many decimals, so that a message shows the input whole.
    """
    generator = np.random.RandomState(seed)
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    draws = low + (high - low) * generator.random_sample((count,) + low.shape)
    return draws if decimals is None else np.round(draws, decimals)


class Named(object):
    """An argument shown by its name in a check's messages (a Jacobian is too long to print): ``Named("J(q)")``."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return self.text


def finite_number(value, call):
    """``value`` as a float, or CheckFailed if it is not one finite number."""
    try:
        number = float(np.asarray(value, dtype=float).reshape(()))
    except (TypeError, ValueError):
        raise CheckFailed("{} returned {}; expected one number".format(call, short(value)))
    if not math.isfinite(number):
        raise CheckFailed("{} returned {}; expected a finite number".format(call, short(value)))
    return number
