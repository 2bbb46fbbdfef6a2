"""Exercises on disk: ``exercises/<name>/`` holds

    statement.md   the task, Markdown with $math$, rendered into its chapter
    starter.py     the functions to complete (docstrings; bodies raise NotImplementedError)
    checks.py      the public checks (:mod:`mmlab.grading.checks`), with TITLE and FUNCTIONS
    solution.py    the reference solution (full marks; never shown to the student)

Hidden checks live elsewhere, in ``HIDDEN_DIR/<name>/checks.py`` (the instructor passes
``--hidden HIDDEN_DIR`` in CI); the page runs only the public ones.
"""
from __future__ import annotations

import hashlib
import os
import types

from .checks import collect

FILES = ("statement.md", "starter.py", "checks.py", "solution.py")


class ExerciseError(ValueError):
    """An exercise folder that cannot be used: the message names the file and what is wrong."""


def default_root():
    """Where the exercises are: $MMLAB_EXERCISES, else the repository's ``exercises/`` folder."""
    if os.environ.get("MMLAB_EXERCISES"):
        return os.environ["MMLAB_EXERCISES"]
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "exercises"))


def content_version(text):
    """A short fingerprint of a file's text (the page compares the starter's against saved work)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:12]


def checks_module(source, label):
    """Execute a checks file's source as a module; (module, checks)."""
    module = types.ModuleType("mmlab_checks_" + "".join(c if c.isalnum() else "_" for c in label))
    module.__file__ = label
    try:
        exec(compile(source, label, "exec"), module.__dict__)
        checks = collect(module.__dict__)
    except Exception as error:
        raise ExerciseError("{}: {}: {}".format(label, type(error).__name__, error))
    return module, checks


def list_exercises(root=None):
    """The names of the exercise folders under ``root`` (those with a checks.py), sorted."""
    root = root or default_root()
    if not os.path.isdir(root):
        raise ExerciseError("{}: no exercises folder here (pass --exercises DIR or set MMLAB_EXERCISES)".format(root))
    return sorted(name for name in os.listdir(root) if os.path.isfile(os.path.join(root, name, "checks.py")))


class Exercise(object):
    """One exercise: name, title, functions, statement, starter, its checks (public, then hidden)."""

    def __init__(self, name, folder, hidden_dir=None):
        self.name, self.folder = name, folder
        texts = {}
        for file_name in FILES:
            path = os.path.join(folder, file_name)
            if not os.path.isfile(path):
                raise ExerciseError("{}: missing (an exercise folder holds {})".format(path, ", ".join(FILES)))
            with open(path, encoding="utf-8") as handle:
                texts[file_name] = handle.read()
        self.statement, self.starter, self.checks_source = texts["statement.md"], texts["starter.py"], texts["checks.py"]
        self.solution_path = os.path.join(folder, "solution.py")
        self.checks_path = os.path.join(folder, "checks.py")
        module, self.checks = checks_module(self.checks_source, self.checks_path)
        for constant in ("TITLE", "FUNCTIONS"):
            if not hasattr(module, constant):
                raise ExerciseError("{}: defines no {} (the exercise's title, and the functions the student writes)"
                                    .format(self.checks_path, constant))
        self.title, self.functions = module.TITLE, tuple(module.FUNCTIONS)
        if not self.checks:
            raise ExerciseError("{}: declares no checks".format(self.checks_path))
        for c in self.checks:
            if c.visibility == "hidden":
                raise ExerciseError("{}: check {!r} is hidden; hidden checks belong in the --hidden folder"
                                    .format(self.checks_path, c.name))
        self.hidden_checks = []
        if hidden_dir:
            path = os.path.join(hidden_dir, name, "checks.py")
            if os.path.isfile(path):
                with open(path, encoding="utf-8") as handle:
                    _, self.hidden_checks = checks_module(handle.read(), path)
                for c in self.hidden_checks:
                    if c.visibility == "visible":
                        c.visibility = "hidden"
        self.version = content_version(self.starter)

    def all_checks(self):
        return list(self.checks) + list(self.hidden_checks)

    def page_data(self):
        """What the page's exercise widget needs (public checks only)."""
        return {"name": self.name, "title": self.title, "functions": list(self.functions), "starter": self.starter,
                "version": self.version, "checks_source": self.checks_source,
                "checks": [{"name": c.name, "points": c.points, "time_limit": c.time_limit} for c in self.checks]}


def load_exercise(name_or_folder, root=None, hidden_dir=None):
    """An Exercise by name (a folder under ``root``) or by folder path."""
    if os.path.isdir(name_or_folder) and os.path.isfile(os.path.join(name_or_folder, "checks.py")):
        folder = os.path.abspath(name_or_folder)
        name = os.path.basename(folder.rstrip(os.sep))
    else:
        root = root or default_root()
        folder = os.path.join(root, name_or_folder)
        name = name_or_folder
        if not os.path.isdir(folder):
            if not os.path.isdir(root):
                raise ExerciseError("no exercise {!r}: {} is not a folder (pass --exercises DIR or set "
                                    "MMLAB_EXERCISES)".format(name, root))
            raise ExerciseError("no exercise {!r} in {}; known: {}".format(name, root,
                                                                      ", ".join(list_exercises(root)) or "none"))
    return Exercise(name, folder, hidden_dir)
