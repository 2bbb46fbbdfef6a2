"""Reading, overriding and validating scenario files.

``load_file`` reads YAML (CPython only; needs PyYAML).  ``from_dict`` takes
an already-parsed mapping: that is how the page passes a scenario to the
worker (as JSON), so both interpreters validate with the same code.
"""
from __future__ import annotations

import copy
import os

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


def read_yaml(path, _seen=()):
    """The parsed scenario file at ``path``, with ``extends`` resolved; ScenarioError when it cannot be read.

    A variant names the file it builds on and what it changes, each change a dotted field path
    with the whole new field (a quantity with its provenance)::

        extends: base_smc_cmac_circle.yaml        # relative to this file
        title: "S8-1 from an offset start"
        changes:
          initial_offset.along: {value: -0.2, source: assumed, why: "..."}

    Its other top-level fields (title, description) replace the parent's.
    """
    data = _parse_yaml(path)
    if not (isinstance(data, dict) and "extends" in data):
        return data
    return _resolve_variant(path, data, _seen)


def _resolve_variant(path, data, seen):
    where = str(path)
    parent_name = data["extends"]
    if not isinstance(parent_name, str) or not parent_name.strip():
        raise ScenarioError([Problem("extends", parent_name, "must name the scenario file this one builds on")], where)
    parent_path = os.path.join(os.path.dirname(where), parent_name)
    key = os.path.realpath(parent_path)
    if key in seen or key == os.path.realpath(where):
        raise ScenarioError([Problem("extends", parent_name, "extends itself (through {})".format(
            " -> ".join(os.path.basename(p) for p in seen) or "this file"))], where)
    parent = read_yaml(parent_path, tuple(seen) + (os.path.realpath(where),))
    if not isinstance(parent, dict):
        raise ScenarioError([Problem("extends", parent_name, "the file it names is not a scenario mapping")], where)
    merged = copy.deepcopy(parent)
    changes = data.get("changes") or {}
    if not isinstance(changes, dict):
        raise ScenarioError([Problem("changes", changes, "expected a mapping of field.path: new field")], where)
    problems = []
    for key_name, value in data.items():
        if key_name not in ("extends", "changes"):
            merged[key_name] = value
    schema = SCHEMAS.get(merged.get("kind"))
    for field_path, value in changes.items():
        field = schema.find(str(field_path)) if schema else None
        if field is None:
            problems.append(Problem("changes." + str(field_path), value, "no such field in a {} scenario".format(
                merged.get("kind"))))
            continue
        node = merged
        parts = str(field_path).split(".")
        for part in parts[:-1]:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        node[parts[-1]] = copy.deepcopy(value)
    if problems:
        raise ScenarioError(problems, where)
    return merged


def _parse_yaml(path):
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
