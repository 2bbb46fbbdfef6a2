"""The figures by name: :func:`figure` registers a drawing function under a name; :func:`scenario` loads a
scenario file a figure draws from."""
from __future__ import annotations

import os

from ..scenarios import load_file

FIGURES = {}


def figure(name):
    """Register the decorated function (no arguments, returns SVG text) as figure ``name``."""
    def register(function):
        if name in FIGURES:
            raise ValueError("two figures are named {!r}".format(name))
        FIGURES[name] = function
        return function
    return register


def scenario(name, overrides=None):
    """A scenario of the lab's ``scenarios/`` folder (beside ``py_core``, or in the working directory)."""
    here = os.path.dirname(os.path.abspath(__file__))
    for folder in (os.path.join(here, "..", "..", "..", "scenarios"), "scenarios"):
        path = os.path.join(folder, name)
        if os.path.isfile(path):
            return load_file(path, overrides)
    raise FileNotFoundError("scenarios/{}: not found beside py_core nor in the working directory".format(name))
