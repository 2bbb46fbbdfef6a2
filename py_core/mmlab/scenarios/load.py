"""Reading, overriding and validating scenario files.

``load_file`` reads YAML (CPython only; needs PyYAML).  ``from_dict`` takes
an already-parsed mapping: that is how the page passes a scenario to the
worker (as JSON), so both interpreters validate with the same code.
"""
from __future__ import annotations

import copy

from .fields import Problem, Quantity, Section
from .schema import CROSS_CHECKS, SCHEMAS


class ScenarioError(Exception):
    """A scenario that cannot be used; ``problems`` lists every reason, one per field."""

    def __init__(self, problems, source=None):
        self.problems = list(problems)
        self.source = source
        Exception.__init__(self, "\n".join(p.format(source) for p in self.problems))


class Scenario(object):
    """A validated scenario.

    values: nested dict of plain values (numbers as float, choices as str);
    provenance: dotted path -> {source, ref|why, note} for every quantity;
    overrides: dotted path -> value set on top of the file (``--set`` or a page control);
    warnings: Problems that do not stop a run (a broken modelling assumption);
    source: the file name, or a label for scenarios that came from elsewhere.
    """

    def __init__(self, values, provenance, overrides, warnings, source, raw):
        self.values = values
        self.provenance = provenance
        self.overrides = overrides
        self.warnings = warnings
        self.source = source
        self.raw = raw

    @property
    def kind(self):
        return self.values["kind"]

    def get(self, path):
        """The value at dotted ``path`` (``controller.gains.K1``)."""
        node = self.values
        for part in path.split("."):
            node = node[part]
        return node

    def schema_field(self, path):
        return SCHEMAS[self.kind].find(path)


class _Collector(object):
    def __init__(self):
        self.problems = []
        self.provenance = {}


def parse_override(text):
    """``path=value`` from the command line: (path, value), value a number when it reads as one."""
    if "=" not in text:
        raise ScenarioError([Problem("--set", text, "expected path=value, e.g. controller.gains.K1=2.5")])
    path, _, raw = text.partition("=")
    path = path.strip()
    raw = raw.strip()
    try:
        value = float(raw)
    except ValueError:
        value = raw
    return path, value


def apply_overrides(data, overrides):
    """A deep copy of the raw mapping ``data`` with ``overrides`` (path -> value) applied.

    A quantity keeps its provenance tags and gets the new value; the override
    itself is recorded on the Scenario.  Returns (data, problems): an
    override naming an unknown field is a problem, never silently ignored.
    """
    data = copy.deepcopy(data)
    problems = []
    kind = data.get("kind") if isinstance(data, dict) else None
    schema = SCHEMAS.get(kind)
    for path, value in overrides.items():
        field = schema.find(path) if schema else None
        if field is None or isinstance(field, Section):
            problems.append(Problem(path, value, "no such field to set in a {} scenario".format(kind)
                                    if schema else "cannot set fields before 'kind' is valid"))
            continue
        parts = path.split(".")
        node = data
        for part in parts[:-1]:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        leaf = parts[-1]
        if isinstance(field, Quantity):
            if not isinstance(node.get(leaf), dict):
                node[leaf] = {"source": "assumed", "why": "set as an override"}
            node[leaf]["value"] = value
        else:
            node[leaf] = value
    return data, problems


def from_dict(data, source="<scenario>", overrides=None):
    """Validate the mapping ``data`` (with optional overrides) into a Scenario.

    Raises ScenarioError listing every problem found.
    """
    overrides = dict(overrides or {})
    if data is None:
        raise ScenarioError([Problem("", None, "the scenario is empty; it must be a mapping of fields")], source)
    if not isinstance(data, dict):
        raise ScenarioError([Problem("", data, "a scenario must be a mapping of fields, got {}".format(
            type(data).__name__))], source)
    kind = data.get("kind")
    if kind not in SCHEMAS:
        raise ScenarioError([Problem("kind", kind, "must be one of: " + ", ".join(sorted(SCHEMAS)),
                                     missing="kind" not in data)], source)
    merged, problems = apply_overrides(data, overrides)
    out = _Collector()
    values = SCHEMAS[kind].validate(merged, "", out)
    problems = problems + out.problems
    warnings = []
    if not problems:
        more, warnings = CROSS_CHECKS[kind](values)
        problems += more
    if problems:
        raise ScenarioError(problems, source)
    return Scenario(values, out.provenance, overrides, warnings, source, merged)


def read_yaml(path):
    """The parsed YAML of the file at ``path``; ScenarioError when it cannot be read or parsed."""
    try:
        import yaml
    except ImportError:  # pragma: no cover - PyYAML is a dependency under CPython
        raise ScenarioError([Problem("", None, "reading YAML needs PyYAML: pip install pyyaml")], str(path))
    try:
        with open(str(path), "r", encoding="utf-8") as handle:
            return yaml.safe_load(handle)
    except OSError as error:
        raise ScenarioError([Problem("", None, "cannot read the file: {}".format(error.strerror))], str(path))
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = " at line {}, column {}".format(mark.line + 1, mark.column + 1) if mark else ""
        reason = getattr(error, "problem", None) or str(error)
        raise ScenarioError([Problem("", None, "not valid YAML{}: {}".format(where, reason))],
                            str(path))


def load_file(path, overrides=None):
    """Read and validate the YAML scenario at ``path``."""
    return from_dict(read_yaml(path), str(path), overrides)
