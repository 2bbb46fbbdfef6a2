"""Field types of the scenario schema, their validation and their JSON Schema.

A scenario file is a tree of sections.  Its leaves are

* quantities: a number with a unit and an allowed range.  In a file every
  quantity carries its provenance (sources.html#provenance)::

      K1: {value: 2.0, source: assumed, why: "a critically damped choice"}
      wheel_radius: {value: 0.06, source: thesis, ref: "Table 8.1"}

  ``source`` is ``thesis`` or ``paper`` (then ``ref`` says where: table,
  equation, section) or ``assumed`` (then ``why`` gives a one-line reason);
  ``note`` is optional free text.
* choices: one string out of a fixed list (``type: circle``);
* texts: free strings (titles, descriptions).

Unknown fields are errors, so a typo is never silently ignored.
"""
from __future__ import annotations

import math

from .limits import (MAX_DEPTH, MAX_INT, MAX_SHOWN, MAX_VALUES, cut, integer_size, key_complaint, leaf_complaint,
                     one_line, short_name)

SOURCES = ("thesis", "paper", "assumed")
PROVENANCE_KEYS = ("value", "source", "ref", "why", "note")


class Problem(object):
    """One thing wrong with a scenario: where (dotted field path), the value found, and what is allowed."""

    def __init__(self, path, value, message, missing=False, shown=None):
        self.path = path
        self.value = value
        self.message = message
        self.missing = missing
        self.shown = shown  # what to print instead of the value (e.g. "(twice)" for a repeated field)

    def format(self, filename=None):
        """``file: field.path: value: what is allowed``; a missing field shows ``(missing)``.

        A problem with the file as a whole (unreadable, not YAML) has no
        path and shows ``file: message``.  The value is quoted cut short, and
        nothing unprintable is printed (a file name or a field name may hold anything).
        """
        parts = [one_line(str(filename))] if filename else []
        if self.path:
            parts.append(one_line(cut(self.path, 4 * MAX_SHOWN)))
            if self.missing:
                parts.append("(missing)")
            else:
                parts.append(one_line(self.shown) if self.shown is not None else _show(self.value))
        parts.append(one_line(self.message))
        return ": ".join(parts)

    def as_dict(self):
        return {"path": cut(self.path, 4 * MAX_SHOWN),
                "value": None if self.missing else self.shown if self.shown is not None else _jsonable(self.value),
                "message": one_line(self.message)}

    def __repr__(self):
        return "Problem({})".format(self.format())


def _show(value, limit=MAX_SHOWN):
    """``value`` for a message, at most about ``limit`` characters whatever its size.

    Never calls repr() on the whole value: a mapping of a million fields, or one that
    shares its parts (a YAML alias bomb), costs no more than a short one.
    """
    if isinstance(value, str):
        if len(value) > limit:
            return '"{}..." ({} characters)'.format(one_line(value[:limit]), len(value))
        return '"{}"'.format(one_line(value))
    if isinstance(value, (dict, list, tuple)):
        return _show_container(value, limit)
    return _show_leaf(value, limit)


def _show_leaf(value, limit):
    if isinstance(value, bool) or value is None or isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return repr(value) if abs(value) <= MAX_INT else "(a {} whole number)".format(integer_size(value))
    if isinstance(value, str):
        return repr(value[:limit]) + ("..." if len(value) > limit else "")  # repr escapes the unprintable
    return "(a {} value)".format(one_line(type(value).__name__)[:limit])


class _Full(Exception):
    pass


def _show_container(value, limit):
    """A Python-like rendering of a mapping or list, stopped once it passes ``limit`` characters."""
    pieces = []
    used = [0]

    def put(text):
        pieces.append(text)
        used[0] += len(text)
        if used[0] > limit:
            raise _Full()

    def walk(node):
        if isinstance(node, dict):
            put("{")
            for i, (key, item) in enumerate(node.items()):
                put(", " if i else "")
                put(_show_leaf(key, limit) + ": ")
                walk(item)
            put("}")
        elif isinstance(node, (list, tuple)):
            put("[")
            for i, item in enumerate(node):
                put(", " if i else "")
                walk(item)
            put("]")
        else:
            put(_show_leaf(node, limit))

    try:
        walk(value)  # recursion is bounded too: each level puts at least one character
        return "".join(pieces)
    except _Full:
        size = "a mapping of {} fields" if isinstance(value, dict) else "a list of {} items"
        return "".join(pieces)[:limit] + "... (" + size.format(len(value)) + ")"


def _jsonable(value):
    """``value`` for the page (JSON): plain values as they are, anything large or odd as its short text."""
    if isinstance(value, str):
        return value if len(value) <= MAX_SHOWN else value[:MAX_SHOWN] + "..."
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, float) and math.isfinite(value):
        return value
    if isinstance(value, int) and abs(value) <= MAX_INT:
        return value
    return _show(value)  # nan and inf are not JSON; large numbers, mappings and lists are cut short


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


# The TeX of the symbols that field names and labels use (a name as the files spell it -> its math), for the labels
# the helpers build from names ("disturbance amplitude tau_R" -> "disturbance amplitude $\tau_R$").
SYMBOL_TEX = {"tau_R": r"\tau_R", "tau_L": r"\tau_L", "tau1": r"\tau_1", "tau2": r"\tau_2", "tau3": r"\tau_3",
              "x": "x", "y": "y", "z": "z", "theta": r"\theta", "q1": "q_1", "q2": "q_2", "q3": "q_3",
              "v": "v", "omega": r"\omega", "dq1": r"\dot q_1", "dq2": r"\dot q_2", "dq3": r"\dot q_3"}


def symbol_label(words, name):
    """The TeX label "words $symbol$" of a field named after a symbol of SYMBOL_TEX, or None for another name.

    >>> symbol_label("initial", "dq1")
    'initial $\\\\dot q_1$'
    """
    return "{} ${}$".format(words, SYMBOL_TEX[name]).strip() if name in SYMBOL_TEX else None


class Quantity(object):
    """A physical number: unit, allowed range, and a label for controls (plain ``label``; ``tex`` with math)."""

    def __init__(self, unit, doc, minimum=None, maximum=None, exclusive_minimum=False,
                 exclusive_maximum=False, label=None, step=None, integer=False, tex=None):
        self.unit = unit
        self.integer = integer
        self.doc = doc
        self.minimum = minimum
        self.maximum = maximum
        self.exclusive_minimum = exclusive_minimum
        self.exclusive_maximum = exclusive_maximum
        self.label = label  # plain text: the control's accessible name, and what chapter prose calls it
        self.tex = tex  # the label as the page shows it, math in $...$ (rendered by the build with KaTeX)
        self.step = step

    def limits_text(self):
        """The allowed range in words without the unit, e.g. ``> 0 and <= 20``."""
        parts = []
        if self.minimum is not None:
            parts.append("{} {}".format(">" if self.exclusive_minimum else ">=", _num(self.minimum)))
        if self.maximum is not None:
            parts.append("{} {}".format("<" if self.exclusive_maximum else "<=", _num(self.maximum)))
        text = " and ".join(parts) if parts else "any finite number"
        if self.integer:
            text = "a whole number " + text
        return text

    def range_text(self):
        """The allowed range in words, e.g. ``> 0 and <= 20 1/s``."""
        return "{} {}".format(self.limits_text(), self.unit).strip()

    def teaching_range(self, given, value):
        """A page slider's span for this field: ``(low, high, step)`` from ``given`` = [low, high] or [low, high, step].

        The span is where a lesson's values lie, inside what the field allows (its ends allowed values, exclusive
        bounds respected, whole numbers for an integer field), low < high, holding the scenario's ``value``.  The
        step is the given one, else the schema's (1 for an integer field), else about a hundredth of the span
        rounded to 1, 2 or 5 times a power of ten (:func:`nice_step`); the ends are whole multiples of it, so every
        slider position is a short decimal.  Raises ValueError saying why and what is allowed.

        >>> Quantity("1/s", "a gain", 0.0, 100.0, exclusive_minimum=True).teaching_range([1, 20], 2.0)
        (1.0, 20.0, 0.2)
        """
        allowed = "[low, high] or [low, high, step]: numbers with low < high, each {}, holding the scenario's " \
                  "value {}".format(self.range_text(), _num(value))
        if not isinstance(given, (list, tuple)) or len(given) not in (2, 3) or not all(_is_number(x) for x in given):
            raise ValueError("not a list of two or three numbers; allowed: {}".format(allowed))
        low, high = given[0], given[1]
        for end, number in (("low", low), ("high", high)):
            complaint = self.check_number(number)
            if complaint:
                raise ValueError("its {} end {} is outside what the field accepts ({}); allowed: {}".format(
                    end, _num(number), complaint, allowed))
        if not low < high:
            raise ValueError("low {} is not below high {}; allowed: {}".format(_num(low), _num(high), allowed))
        if not low <= value <= high:
            raise ValueError("the scenario's value {} is outside it, so the slider could not show it; allowed: {}"
                             .format(_num(value), allowed))
        if len(given) == 3:
            step = given[2]
            if not 0 < step <= high - low or (self.integer and step != int(step)):
                raise ValueError("step {} must be > 0 and at most high - low = {}{}".format(
                    _num(step), _num(high - low), ", a whole number" if self.integer else ""))
        elif self.step is not None:
            step = self.step
        else:
            step = 1 if self.integer else nice_step(high - low)
        for end, number in (("low", low), ("high", high)):
            if not _on_grid(number, step):
                raise ValueError("its {} end {} is not a whole multiple of the step {}; allowed: ends on the "
                                 "step's grid (or give a step as the third number)".format(end, _num(number), _num(step)))
        return (self.cast(low), self.cast(high), int(step) if self.integer else float(step))

    def check_number(self, number):
        """None when ``number`` is allowed, otherwise what is allowed."""
        if not _is_number(number) or (isinstance(number, int) and abs(number) > MAX_INT) \
                or not math.isfinite(number):  # an int beyond 2**53: math.isfinite would overflow
            return "must be a finite number {}".format(self.range_text())
        low_bad = self.minimum is not None and (
            number <= self.minimum if self.exclusive_minimum else number < self.minimum)
        high_bad = self.maximum is not None and (
            number >= self.maximum if self.exclusive_maximum else number > self.maximum)
        if low_bad or high_bad or (self.integer and number != int(number)):
            return "must be {}".format(self.range_text())
        return None

    def validate(self, data, path, out):
        if _is_number(data):
            out.problems.append(Problem(path, data, (
                "a bare number; write {{value: {}, source: thesis|paper|assumed, ref or why: ...}} "
                "so the number carries its provenance").format(_num(data))))
            return None
        if not isinstance(data, dict):
            out.problems.append(Problem(path, data, "expected {value, source, ref|why} with a number "
                                        + self.range_text()))
            return None
        ok = True
        for key in data:
            if key not in PROVENANCE_KEYS:
                out.problems.append(Problem("{}.{}".format(path, key), data[key],
                                            "unknown field; allowed: " + ", ".join(PROVENANCE_KEYS)))
                ok = False
        if "value" not in data:
            out.problems.append(Problem(path + ".value", None, "a number " + self.range_text(),
                                        missing=True))
            ok = False
        else:
            complaint = self.check_number(data["value"])
            if complaint:
                out.problems.append(Problem(path, data["value"], complaint))
                ok = False
        source = data.get("source")
        if source not in SOURCES:
            if "source" in data:
                out.problems.append(Problem(path + ".source", source, "must be one of: " + ", ".join(SOURCES)))
            else:
                out.problems.append(Problem(path + ".source", None, "one of: " + ", ".join(SOURCES),
                                            missing=True))
            ok = False
        elif source in ("thesis", "paper") and not _nonempty_text(data.get("ref")):
            out.problems.append(Problem(path + ".ref", data.get("ref"),
                                        "a value from the {} needs 'ref': where it is stated "
                                        "(table, equation or section)".format(source),
                                        missing="ref" not in data))
            ok = False
        elif source == "assumed" and not _nonempty_text(data.get("why")):
            out.problems.append(Problem(path + ".why", data.get("why"),
                                        "an assumed value needs 'why': a one-line reason",
                                        missing="why" not in data))
            ok = False
        for key in ("ref", "why", "note"):
            if key in data and not isinstance(data[key], str):
                out.problems.append(Problem("{}.{}".format(path, key), data[key], "must be text"))
                ok = False
        if not ok:
            return None
        out.provenance[path] = {k: data[k] for k in ("source", "ref", "why", "note") if k in data}
        return self.cast(data["value"])

    def cast(self, value):
        """The checked value as the core uses it."""
        return int(value) if self.integer else float(value)

    def json_schema(self):
        value = {"type": "integer" if self.integer else "number"}
        if self.minimum is not None:
            value["exclusiveMinimum" if self.exclusive_minimum else "minimum"] = self.minimum
        if self.maximum is not None:
            value["exclusiveMaximum" if self.exclusive_maximum else "maximum"] = self.maximum
        return {
            "description": self.doc,
            "x-unit": self.unit,
            "x-label": self.label,
            **({"x-label-tex": self.tex} if self.tex else {}),
            "type": "object",
            "properties": {
                "value": value,
                "source": {"enum": list(SOURCES)},
                "ref": {"type": "string", "minLength": 1},
                "why": {"type": "string", "minLength": 1},
                "note": {"type": "string"},
            },
            "required": ["value", "source"],
            "additionalProperties": False,
            "allOf": [
                {"if": {"properties": {"source": {"const": "assumed"}}}, "then": {"required": ["why"]}},
                {"if": {"properties": {"source": {"enum": ["thesis", "paper"]}}}, "then": {"required": ["ref"]}},
            ],
        }

    def control_spec(self):
        """What a page control needs: unit, range (and its words, ``allowed``), label (and ``tex``), doc and step."""
        return {"unit": self.unit, "label": self.label, "tex": self.tex, "doc": self.doc,
                "minimum": self.minimum, "maximum": self.maximum,
                "exclusive_minimum": self.exclusive_minimum, "exclusive_maximum": self.exclusive_maximum,
                "integer": self.integer, "allowed": self.limits_text(),
                "step": 1 if self.integer else self.step}


class Vector(Quantity):
    """A list of physical numbers sharing one unit, range and provenance (one weight per robot, a gain per axis).

    In a file: ``weights: {value: [1, 1, 1], source: paper, ref: "eq. 72, Q = I"}``.  ``length`` is the exact
    number of entries, or (fewest, most); a scenario's cross-checks tie a length to another field (one weight
    per robot of ``team.count``).
    """

    def __init__(self, unit, doc, minimum=None, maximum=None, length=(1, 6), exclusive_minimum=False,
                 exclusive_maximum=False, label=None, step=None, integer=False, tex=None):
        Quantity.__init__(self, unit, doc, minimum, maximum, exclusive_minimum, exclusive_maximum, label, step,
                          integer, tex)
        self.length = (length, length) if isinstance(length, int) else tuple(length)

    def length_text(self):
        low, high = self.length
        return "{} numbers".format(low) if low == high else "{} to {} numbers".format(low, high)

    def check_number(self, value):
        """None when ``value`` is an allowed list, otherwise what is allowed."""
        low, high = self.length
        if not isinstance(value, (list, tuple)) or not low <= len(value) <= high:
            return "must be a list of {}, each {}".format(self.length_text(), self.range_text())
        for k, number in enumerate(value):
            complaint = Quantity.check_number(self, number)
            if complaint:
                return "entry {} ({}) {}".format(k, _show(number), complaint)
        return None

    def validate(self, data, path, out):
        if isinstance(data, (list, tuple)):
            out.problems.append(Problem(path, data, (
                "a bare list; write {value: [...], source: thesis|paper|assumed, ref or why: ...} so the numbers "
                "carry their provenance")))
            return None
        return Quantity.validate(self, data, path, out)

    def cast(self, value):
        return [int(v) if self.integer else float(v) for v in value]

    def json_schema(self):
        schema = Quantity.json_schema(self)
        item = schema["properties"]["value"]
        schema["properties"]["value"] = {"type": "array", "items": item, "minItems": self.length[0],
                                         "maxItems": self.length[1]}
        return schema

    def control_spec(self):
        spec = Quantity.control_spec(self)
        spec.update({"min_length": self.length[0], "max_length": self.length[1]})
        return spec


class Matrix(Quantity):
    """A square matrix of numbers with one unit, range and provenance (a communication graph's adjacency).

    In a file: ``adjacency: {value: [[0, 0, 1], [1, 0, 0], [0, 1, 0]], source: paper, ref: "Fig. 3"}``;
    ``size`` (fewest, most) rows.
    """

    def __init__(self, unit, doc, minimum=None, maximum=None, size=(1, 6), label=None, tex=None):
        Quantity.__init__(self, unit, doc, minimum, maximum, label=label, tex=tex)
        self.size = tuple(size)

    def check_number(self, value):
        low, high = self.size
        shape = "a square list of {} to {} rows, each entry {}".format(low, high, self.range_text())
        if not isinstance(value, (list, tuple)) or not low <= len(value) <= high:
            return "must be " + shape
        for i, row in enumerate(value):
            if not isinstance(row, (list, tuple)) or len(row) != len(value):
                return "row {} must hold {} entries (the matrix is square); it must be {}".format(i, len(value), shape)
            for j, number in enumerate(row):
                complaint = Quantity.check_number(self, number)
                if complaint:
                    return "entry [{}][{}] ({}) {}".format(i, j, _show(number), complaint)
        return None

    def validate(self, data, path, out):
        if isinstance(data, (list, tuple)):
            out.problems.append(Problem(path, data, (
                "a bare list; write {value: [[...], ...], source: thesis|paper|assumed, ref or why: ...} so the "
                "matrix carries its provenance")))
            return None
        return Quantity.validate(self, data, path, out)

    def cast(self, value):
        return [[float(v) for v in row] for row in value]

    def json_schema(self):
        schema = Quantity.json_schema(self)
        item = schema["properties"]["value"]
        schema["properties"]["value"] = {"type": "array", "minItems": self.size[0], "maxItems": self.size[1],
                                         "items": {"type": "array", "items": item, "minItems": self.size[0],
                                                   "maxItems": self.size[1]}}
        return schema

    def control_spec(self):
        spec = Quantity.control_spec(self)
        spec.update({"min_size": self.size[0], "max_size": self.size[1]})
        return spec


def _nonempty_text(value):
    return isinstance(value, str) and value.strip() != ""


def nice_step(span):
    """A slider step for ``span``: about a hundredth of it, rounded to 1, 2 or 5 times a power of ten.

    >>> nice_step(1.6), nice_step(950.0), nice_step(0.04)
    (0.02, 10.0, 0.0005)
    """
    raw = span / 100.0
    exponent = int(math.floor(math.log10(raw)))
    mantissa = raw / 10.0 ** exponent
    # the nearest of 1, 2, 5, 10 on a log scale (geometric midpoints)
    choice = 1 if mantissa < math.sqrt(2.0) else 2 if mantissa < math.sqrt(10.0) else 5 if mantissa < math.sqrt(50.0) else 10
    return float("{}e{}".format(choice, exponent))  # from its decimal text: no binary noise


def _on_grid(number, step):
    """Whether ``number`` is a whole multiple of ``step`` (to a billionth of a step)."""
    ratio = number / step
    return abs(ratio - round(ratio)) < 1e-9 * max(1.0, abs(ratio))


def _num(x):
    if isinstance(x, int) and abs(x) > MAX_INT:  # "{:g}" converts to float, which overflows
        return "(a {} whole number)".format(integer_size(x))
    return "{:g}".format(x)


class Choice(object):
    """One string out of ``options``."""

    def __init__(self, options, doc):
        self.options = tuple(options)
        self.doc = doc

    def validate(self, data, path, out):
        if not isinstance(data, str) or data not in self.options:
            out.problems.append(Problem(path, data, "must be one of: " + ", ".join(self.options)))
            return None
        return data

    def json_schema(self):
        return {"description": self.doc, "enum": list(self.options)}


class Flag(object):
    """true or false."""

    def __init__(self, doc):
        self.doc = doc

    def validate(self, data, path, out):
        if not isinstance(data, bool):
            out.problems.append(Problem(path, data, "must be true or false"))
            return None
        return data

    def json_schema(self):
        return {"description": self.doc, "type": "boolean"}


class Text(object):
    """Free text."""

    def __init__(self, doc):
        self.doc = doc

    def validate(self, data, path, out):
        if not isinstance(data, str):
            out.problems.append(Problem(path, data, "must be text"))
            return None
        return data

    def json_schema(self):
        return {"description": self.doc, "type": "string"}


class Section(object):
    """A mapping of named fields; ``optional`` names may be left out."""

    def __init__(self, fields, doc, optional=()):
        self.fields = fields
        self.doc = doc
        self.optional = frozenset(optional)

    def validate(self, data, path, out):
        if not isinstance(data, dict):
            out.problems.append(Problem(path, data, "expected a section with fields: " + ", ".join(self.fields)))
            return None
        values = {}
        for key in data:
            if key not in self.fields:
                out.problems.append(Problem(_join(path, key), data[key],
                                            "unknown field; allowed here: " + ", ".join(self.fields)))
        for name, field in self.fields.items():
            sub = _join(path, name)
            if name not in data:
                if name not in self.optional:
                    out.problems.append(Problem(sub, None, _describe(field), missing=True))
                continue
            values[name] = field.validate(data[name], sub, out)
        return values

    def json_schema(self):
        return {
            "description": self.doc,
            "type": "object",
            "properties": {name: field.json_schema() for name, field in self.fields.items()},
            "required": [name for name in self.fields if name not in self.optional],
            "additionalProperties": False,
        }

    def find(self, path):
        """The field at dotted ``path`` below this section, or None."""
        node = self
        for part in path.split("."):
            if not isinstance(node, Section) or part not in node.fields:
                return None
            node = node.fields[part]
        return node


def _join(path, key):
    return "{}.{}".format(path, key) if path else str(key)


def _describe(field):
    if isinstance(field, Quantity):
        return "a number " + field.range_text() + " with its provenance"
    if isinstance(field, Choice):
        return "one of: " + ", ".join(field.options)
    if isinstance(field, Flag):
        return "true or false"
    if isinstance(field, Section):
        return "a section with fields: " + ", ".join(field.fields)
    return "text"


def check_tree(data, path=""):
    """The problems of ``data`` against the limits of :mod:`.limits` (nesting, size, names, texts, numbers).

    Walks the tree with an explicit stack (no recursion, whatever its depth) and takes at most
    MAX_VALUES values, so even a structure that shares its parts is checked in bounded time.
    """
    problems = []
    stack = [(data, path, 0)]
    budget = MAX_VALUES - 1  # values that may still be taken, beyond the root
    while stack:
        value, where, depth = stack.pop()
        if isinstance(value, dict):
            items = value.items()
        elif isinstance(value, (list, tuple)):
            items = (("[{}]".format(i), item) for i, item in enumerate(value))
        else:
            complaint = leaf_complaint(value)
            if complaint:
                problems.append(Problem(where, value, complaint))
            continue
        if len(value) > budget:
            problems.append(Problem(path, None, "more than {} values (mappings, lists and leaves); a scenario "
                                                "holds at most that many".format(MAX_VALUES), shown="(too large)"))
            break
        budget -= len(value)
        if value and depth >= MAX_DEPTH:
            problems.append(Problem(where, value, "nested more than {} levels deep; a scenario nests at most {}"
                                    .format(MAX_DEPTH, MAX_DEPTH)))
            continue
        children = []
        for key, item in items:
            if isinstance(value, dict):
                complaint = key_complaint(key)
                if complaint:
                    shown_key = short_name(key) if isinstance(key, str) else _show(key)
                    problems.append(Problem(_join(where, shown_key), key, complaint))
                    continue
                children.append((item, _join(where, key), depth + 1))
            else:
                children.append((item, where + key, depth + 1))
        stack.extend(reversed(children))
    return problems
