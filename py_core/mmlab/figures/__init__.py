"""The chapters' figures, drawn by the lab's own Python when the site is built (``mmlab figures``).

A figure is a function that returns SVG text (:class:`mmlab.viz.svg.Drawing`), registered under a
name with :func:`mmlab.figures.registry.figure`; a chapter shows it with a ``figure`` widget (its caption and alt text are
the page's).  Any number a figure shows comes from the lab's parameters, model or runs, never typed
in: the figure is computed, as the runs are.  One module per chapter; this package sits above the
views (it may ask the model, the control laws and the runs for what it draws).
"""
from __future__ import annotations

from .registry import FIGURES

def chapter_modules():
    """The modules of this package that define figures (all but the registry), sorted."""
    import pkgutil

    return sorted(m.name for m in pkgutil.iter_modules(__path__) if m.name != "registry")


def _load_all():
    import importlib

    for module in chapter_modules():
        importlib.import_module("." + module, __package__)


def names():
    """Every figure's name, sorted."""
    _load_all()
    return sorted(FIGURES)


def render(name):
    """The SVG text of figure ``name``; ValueError naming the known figures for an unknown one."""
    _load_all()
    if name not in FIGURES:
        raise ValueError("no figure {!r}; known: {}".format(name, ", ".join(sorted(FIGURES)) or "none"))
    return FIGURES[name]()
