"""What passes between a check and the student's code: plain data, never objects.

Arguments and results cross as JSON-ready data (numbers, strings, booleans, None, lists, dicts
with string keys, and NumPy arrays tagged as ``{"__ndarray__": rows, "dtype": kind}``); tuples
arrive as lists.  The same round trip runs in the page (where the student's module is loaded in
the worker) and in CI (where it runs in a child process): so a function behaves the same in both,
the student's code cannot keep a reference to the judge's inputs, and the judge never unpickles
anything the submission produced.

This file imports nothing from mmlab: the sandbox's child process loads it by path before it runs
the submission (:mod:`mmlab.grading.sandbox`).
"""
from __future__ import annotations

import json
import math

import numpy as np

ARRAY_TAG = "__ndarray__"
MAX_DEPTH = 32
MAX_ITEMS = 5000000  # numbers in one message: far above any exercise, well below a memory problem


class Unreadable(TypeError):
    """A value that cannot cross: its message says what was found and what is allowed."""


def _kind(dtype):
    if dtype.kind == "b":
        return "bool"
    if dtype.kind in "iu":
        return "int"
    if dtype.kind == "f":
        return "float"
    return None


def encode(value, _depth=0, _count=None):
    """``value`` as JSON-ready data; Unreadable if it holds anything but numbers, text, lists, dicts and arrays."""
    count = [0] if _count is None else _count
    if _depth > MAX_DEPTH:
        raise Unreadable("nested deeper than {} levels".format(MAX_DEPTH))
    count[0] += 1
    if count[0] > MAX_ITEMS:
        raise Unreadable("more than {} values".format(MAX_ITEMS))
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, np.generic):
        if _kind(value.dtype) is None:
            raise Unreadable("a NumPy {} (use real numbers)".format(value.dtype))
        return value.item()
    if isinstance(value, np.ndarray):
        kind = _kind(value.dtype)
        if kind is None:
            raise Unreadable("a NumPy array of {} (use real numbers)".format(value.dtype))
        count[0] += value.size
        if count[0] > MAX_ITEMS:
            raise Unreadable("more than {} values".format(MAX_ITEMS))
        return {ARRAY_TAG: value.tolist(), "dtype": kind, "shape": list(value.shape)}
    if isinstance(value, (list, tuple)):
        return [encode(item, _depth + 1, count) for item in value]
    if isinstance(value, dict):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str) or key == ARRAY_TAG:
                raise Unreadable("a dict with the key {!r} (keys must be strings)".format(key))
            out[key] = encode(item, _depth + 1, count)
        return out
    raise Unreadable("a {} (allowed: numbers, strings, booleans, None, lists, tuples, dicts and NumPy arrays)"
                     .format(type(value).__name__))


def decode(data, _depth=0):
    """The inverse of :func:`encode`: arrays rebuilt as NumPy arrays; Unreadable on anything malformed."""
    if _depth > MAX_DEPTH + 1:
        raise Unreadable("nested deeper than {} levels".format(MAX_DEPTH))
    if data is None or isinstance(data, (bool, str, int, float)):
        return data
    if isinstance(data, list):
        return [decode(item, _depth + 1) for item in data]
    if isinstance(data, dict):
        if ARRAY_TAG in data:
            kind = data.get("dtype")
            if kind not in ("bool", "int", "float") or not isinstance(data.get("shape"), list):
                raise Unreadable("a malformed array")
            try:
                array = np.array(data[ARRAY_TAG], dtype={"bool": bool, "int": np.int64, "float": float}[kind])
                return array.reshape([int(n) for n in data["shape"]])
            except (TypeError, ValueError) as error:
                raise Unreadable("a malformed array ({})".format(error))
        return {str(key): decode(item, _depth + 1) for key, item in data.items()}
    raise Unreadable("a {}".format(type(data).__name__))


def dumps(value):
    """JSON text of :func:`encode` (NaN and infinities kept: a wrong answer may hold them)."""
    return json.dumps(encode(value), allow_nan=True)


def loads(text):
    """The value :func:`dumps` wrote."""
    try:
        data = json.loads(text)
    except ValueError as error:
        raise Unreadable("not JSON ({})".format(error))
    return decode(data)


def round_trip(value):
    """``value`` as the other side receives it (tuples as lists, arrays copied)."""
    return loads(dumps(value))


def short(value, limit=200):
    """A one-line rendering of a value for messages, cut at ``limit`` characters."""
    if isinstance(value, np.ndarray):
        text = np.array2string(value, precision=6, separator=", ", threshold=20, max_line_width=10000)
    elif isinstance(value, float):
        text = repr(value) if math.isfinite(value) else str(value)
    else:
        text = repr(value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit - 3] + "..."
