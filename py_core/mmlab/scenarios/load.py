"""Reading, overriding and validating scenario files.

``load_file`` reads YAML (CPython only; needs PyYAML).  ``from_dict`` takes
an already-parsed mapping: that is how the page passes a scenario to the
worker (as JSON), so both interpreters validate with the same code.  Both
hold a scenario to the limits of ``limits.py`` (size, nesting, names, texts,
numbers) before the schema looks at it: a refusal, never an internal error.
"""
from __future__ import annotations

import copy
import os

from .fields import Problem, Quantity, Section, check_tree
from .limits import MAX_EXTENDS, MAX_FILE_BYTES, MAX_PROBLEMS, MAX_VALUES, cut, key_complaint
from .registry import CROSS_CHECKS, SCHEMAS


class ScenarioError(Exception):
    """A scenario that cannot be used; ``problems`` lists every reason, one per field."""

    def __init__(self, problems, source=None):
        self.problems = list(problems)
        if len(self.problems) > MAX_PROBLEMS:
            more = len(self.problems) - MAX_PROBLEMS
            self.problems = self.problems[:MAX_PROBLEMS] + [Problem("", None, "and {} more problem{} (the first {} "
                                                                    "are listed)".format(more, "s" if more > 1 else "",
                                                                                         MAX_PROBLEMS))]
        self.source = source
        Exception.__init__(self, "\n".join(p.format(source) for p in self.problems))


class Scenario(object):
    """A validated scenario.

    values: nested dict of plain values (numbers as float, choices as str);
    provenance: dotted path -> {source, ref|why, note} for every quantity;
    overrides: dotted path -> value set on top of the file (``--set`` or a page control);
    source: the file name, or a label for scenarios that came from elsewhere.

    The modelling assumptions a valid scenario may break (warnings, not problems) are the
    physics' to judge: :func:`mmlab.sim.preflight`.
    """

    def __init__(self, values, provenance, overrides, source, raw):
        self.values = values
        self.provenance = provenance
        self.overrides = overrides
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
    schema = SCHEMAS.get(kind) if isinstance(kind, str) else None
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
    if overrides is not None and not isinstance(overrides, dict):
        raise ScenarioError([Problem("overrides", overrides, "expected a mapping of field.path: value")], source)
    overrides = dict(overrides or {})
    limits = check_tree(data)  # before anything walks or copies it
    for path, value in overrides.items():
        complaint = key_complaint(path)
        if complaint:
            limits.append(Problem("--set", path, complaint.replace("field name", "field path")))
        else:
            limits += check_tree(value, path)
    if limits:
        raise ScenarioError(limits, source)
    if data is None:
        raise ScenarioError([Problem("", None, "the scenario is empty; it must be a mapping of fields")], source)
    if not isinstance(data, dict):
        raise ScenarioError([Problem("", data, "a scenario must be a mapping of fields, got {}".format(
            type(data).__name__))], source)
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in SCHEMAS:
        raise ScenarioError([Problem("kind", kind, "must be one of: " + ", ".join(sorted(SCHEMAS)),
                                     missing="kind" not in data)], source)
    merged, problems = apply_overrides(data, overrides)
    out = _Collector()
    values = SCHEMAS[kind].validate(merged, "", out)
    problems = problems + out.problems
    if not problems:
        problems += CROSS_CHECKS[kind](values)
    if problems:
        raise ScenarioError(problems, source)
    return Scenario(values, out.provenance, overrides, source, merged)


def read_yaml(path):
    """The parsed scenario file at ``path``, with ``extends`` resolved; ScenarioError when it cannot be read.

    A variant names the file it builds on and what it changes, each change a dotted field path
    with the whole new field (a quantity with its provenance)::

        extends: base_smc_cmac_circle.yaml        # relative to this file
        title: "S8-1 from an offset start"
        changes:
          initial_offset.along: {value: -0.2, source: assumed, why: "..."}

    Its other top-level fields (title, description) replace the parent's.  ``extends`` is a
    relative path to a file in the folder of the file read (``path``) or below it: never an
    absolute path, nor one leaving that folder (``../``, or a link pointing out of it).  A chain
    has at most MAX_EXTENDS steps, no file twice, and all its files together at most
    MAX_FILE_BYTES bytes and MAX_VALUES values (so a chain is read as fast as one file).
    """
    top = str(path)
    try:
        return _read_chain(top)
    except ScenarioError as error:
        if error.source == top:
            raise
        # a problem in a file this one extends: name both, so every file read is reported by its own name
        raise ScenarioError(error.problems, "{} (extended by {})".format(error.source, top))


def _read_chain(top):
    root = os.path.dirname(os.path.realpath(top))
    where, budget = top, (MAX_FILE_BYTES, MAX_VALUES)  # shared by the files of a chain
    chain = []  # (file, its data) of each variant, from ``top`` towards the base
    while True:
        data, (size, count) = _parse_yaml(where, budget)
        budget = (budget[0] - size, budget[1] - count)
        if not (isinstance(data, dict) and "extends" in data):
            break
        chain.append((where, data))
        where = _parent_file(chain, root, top)
    if chain and not isinstance(data, dict):
        raise ScenarioError([Problem("extends", chain[-1][1]["extends"],
                                     "the file it names is not a scenario mapping")], chain[-1][0])
    for where, variant in reversed(chain):
        data = _apply_variant(where, variant, data)
    return data


def _parent_file(chain, root, top):
    """The file the last variant of ``chain`` extends, checked against the rules of ``read_yaml``."""
    where, data = chain[-1]
    name = data["extends"]

    def refuse(message):
        raise ScenarioError([Problem("extends", name, message)], where)

    if not isinstance(name, str) or not name.strip():
        refuse("must name the scenario file this one builds on")
    if os.path.isabs(name) or os.path.splitdrive(name)[0]:
        refuse("an absolute path; name the file relative to this file's folder (e.g. base_circle.yaml)")
    parent = os.path.normpath(os.path.join(os.path.dirname(where), name))
    real = os.path.realpath(parent)
    try:
        inside = os.path.commonpath([real, root]) == root
    except ValueError:  # another drive
        inside = False
    if not inside:
        refuse("leaves the folder of {} ({}); extends names a file in that folder or below it".format(
            cut(os.path.basename(top)), cut(os.path.dirname(top) or ".")))
    files = [os.path.realpath(w) for w, _ in chain]
    if real in files:
        loop = [w for w, _ in chain[files.index(real):]] + [parent]
        refuse("extends itself, through {}".format(" -> ".join(cut(os.path.basename(w)) for w in loop)))
    if len(chain) > MAX_EXTENDS:
        names = [cut(os.path.basename(w)) for w, _ in chain] + [cut(os.path.basename(parent))]
        raise ScenarioError([Problem("extends", chain[0][1]["extends"], (
            "a chain of more than {} extends ({} -> ...); a variant builds on at most {} files in turn").format(
                MAX_EXTENDS, " -> ".join(names[:4]), MAX_EXTENDS))], top)
    return parent


def _apply_variant(where, data, parent):
    """``parent`` (a scenario mapping) changed as the variant ``data`` says."""
    merged = copy.deepcopy(parent)
    changes = data.get("changes")
    if changes is None:
        changes = {}
    if not isinstance(changes, dict):
        raise ScenarioError([Problem("changes", changes, "expected a mapping of field.path: new field")], where)
    problems = []
    for key_name, value in data.items():
        if key_name not in ("extends", "changes"):
            merged[key_name] = value
    kind = merged.get("kind")
    schema = SCHEMAS.get(kind) if isinstance(kind, str) else None
    for field_path, value in changes.items():
        field = schema.find(field_path) if schema else None
        if field is None:
            problems.append(Problem("changes." + field_path, value, "no such field in a {} scenario".format(
                cut(kind) if isinstance(kind, str) else "(no valid kind)")))
            continue
        node = merged
        parts = field_path.split(".")
        for part in parts[:-1]:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        node[parts[-1]] = copy.deepcopy(value)
    if problems:
        raise ScenarioError(problems, where)
    return merged


def _parse_yaml(path, budget=(MAX_FILE_BYTES, MAX_VALUES)):
    """(the value of the YAML file at ``path``, (bytes, values)); ScenarioError when it cannot be used."""
    try:
        from . import yaml_file
    except ImportError:  # pragma: no cover - PyYAML is a dependency under CPython
        raise ScenarioError([Problem("", None, "reading YAML needs PyYAML: pip install pyyaml")], str(path))
    try:
        return yaml_file.read(path, budget)
    except yaml_file.FileProblems as error:
        raise ScenarioError(error.problems, str(path))


def load_file(path, overrides=None):
    """Read and validate the YAML scenario at ``path``."""
    return from_dict(read_yaml(path), str(path), overrides)
