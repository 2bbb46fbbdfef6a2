"""The figures by name: :func:`figure` registers a drawing function under a name."""
from __future__ import annotations

FIGURES = {}


def figure(name):
    """Register the decorated function (no arguments, returns SVG text) as figure ``name``."""
    def register(function):
        if name in FIGURES:
            raise ValueError("two figures are named {!r}".format(name))
        FIGURES[name] = function
        return function
    return register
