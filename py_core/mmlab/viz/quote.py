"""Scenario values quoted in a chapter's prose (lab issue 15): ``{{ base_circle.reference.radius }}`` in a page
becomes ``1 m``, the value the scenario file holds now, with its unit, so the text follows the file.

The first name is a scenario file of ``scenarios/`` (without ``.yaml``; a variant's ``extends:`` resolved), the
rest the dotted path of a field.  Numbers are printed with up to six significant digits (``{:g}``), lists as
``[50, 30]``, choices and texts as they are; a unit-less value has no unit.  The site builder collects every quote
of every page and asks for them in one process (``mmlab quote``).

    >>> quote_text(12.5, "m/s")
    '12.5 m/s'
    >>> quote_text([50.0, -30.0], "N s/m")
    '[50, -30] N s/m'
"""
from __future__ import annotations

import os
import re

from ..scenarios.fields import Quantity
from ..scenarios.load import load_file

NAME = re.compile(r"^[A-Za-z0-9_]+$")


class QuoteError(ValueError):
    """A quote that names no scenario file or no field of it: the message says which and what there is."""


def _number(value):
    return "{:g}".format(float(value))


def quote_text(value, unit):
    """The printed form of a field's ``value`` with its ``unit`` ("" for none)."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, (int, float)):
        text = _number(value)
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(quote_text(v, "") if isinstance(v, (list, tuple)) else _number(v) for v in value) + "]"
    else:
        text = str(value)
    return "{} {}".format(text, unit) if unit else text


def quote(folder, reference):
    """The text of the quote ``reference`` ("file.dotted.path") from the scenario files in ``folder``."""
    name, _, path = reference.partition(".")
    if not NAME.match(name) or not path:
        raise QuoteError("{{{{ {} }}}}: a quote is a scenario file's name and a field's dotted path, e.g. "
                         "{{{{ base_circle.reference.radius }}}}".format(reference))
    file = os.path.join(folder, name + ".yaml")
    if not os.path.isfile(file):
        raise QuoteError("{{{{ {} }}}}: there is no scenarios/{}.yaml".format(reference, name))
    scenario = load_file(file)
    node, walked = scenario.values, []
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            where = ".".join(walked) or "the file's top level"
            fields = ", ".join(sorted(node)) if isinstance(node, dict) else "none (it is a value)"
            raise QuoteError("{{{{ {} }}}}: scenarios/{}.yaml has no field {!r} under {} (fields there: {})".format(
                reference, name, part, where, fields))
        node = node[part]
        walked.append(part)
    if isinstance(node, dict):
        raise QuoteError("{{{{ {} }}}}: {} is a section of scenarios/{}.yaml, not a value (its fields: {})".format(
            reference, path, name, ", ".join(sorted(node))))
    field = scenario.schema_field(path)
    unit = field.unit if isinstance(field, Quantity) else ""
    return quote_text(node, unit)
