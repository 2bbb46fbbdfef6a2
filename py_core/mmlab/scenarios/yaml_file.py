"""Reading one scenario file's YAML: the plain subset scenario files use, within the limits of ``.limits``.

CPython only (it needs PyYAML); ``load.py`` imports it when it reads a file.
Scenario files are plain YAML: mappings of fields, texts, numbers, true/false.
The loader (a SafeLoader whose ``compose_node`` checks every node as it is
composed, before anything is constructed) refuses, naming the field and the line:

* anchors and aliases.  No real scenario uses one (``grep '[&*]' scenarios/*.yaml``
  finds none), a variant builds on another file with ``extends`` instead, and an
  alias is how a few hundred bytes expand to billions of values ("billion laughs");
  refusing them outright needs no budget and makes every field readable where it stands;
* explicit tags (``!!python/object``, ``!!binary``, ``!!str``, ``!custom``) and values
  YAML reads as anything but text, a number, true/false or null (a date, ``<<``, ``=``);
* a field given twice in one mapping (YAML lets the last one win silently);
* field names that are not text (``yes:``, ``1:``, ``[a, b]:``), too long, or unprintable;
* texts too long or holding unprintable characters (an escape such as ``"\\ud800"``
  or ``"\\x1b"`` gets past the YAML reader's own check of the raw characters);
* nesting deeper than MAX_DEPTH (PyYAML composes by recursion: it is stopped long
  before Python's recursion limit), and more than MAX_VALUES values (nodes).  The
  pure-Python loader costs some 20 us a token, so a 64 KiB file of one-character
  items would take over a second; the count stops it after a fifth of a second.

The file itself is read as bytes, at most MAX_FILE_BYTES of them, and must be UTF-8.
"""
from __future__ import annotations

import os
import stat

import yaml
from yaml.events import AliasEvent, CollectionStartEvent, ScalarEvent
from yaml.nodes import MappingNode, ScalarNode

from .fields import Problem
from .limits import MAX_DEPTH, MAX_FILE_BYTES, MAX_VALUES, cut, key_complaint, short_name, text_complaint

_TAG = "tag:yaml.org,2002:"
PLAIN_SCALARS = {_TAG + "str": "text", _TAG + "int": "a number", _TAG + "float": "a number",
                 _TAG + "bool": "true or false", _TAG + "null": "null"}
_READ_AS = {_TAG + "timestamp": "a date", _TAG + "merge": "a merge key (<<)", _TAG + "value": "a default value (=)",
            _TAG + "yaml": "a YAML directive character"}


class FileProblems(Exception):
    """The problems of one file (reading stops at the first that makes going on unsafe: an alias, depth, size)."""

    def __init__(self, problems):
        Exception.__init__(self, "; ".join(p.format() for p in problems))
        self.problems = problems


def _line(mark):
    return "line {}".format(mark.line + 1) if mark is not None else "an unknown line"


def _join(path, part):
    return "{}.{}".format(path, part) if path else part


class ScenarioLoader(yaml.SafeLoader):
    """A SafeLoader for scenario files: checks each node while composing (see the module's doc)."""

    def __init__(self, text, max_nodes=MAX_VALUES):
        yaml.SafeLoader.__init__(self, text)
        self.problems = []
        self._paths = []  # the field path of each node being composed, outermost first
        self.nodes = 0
        self._max_nodes = max_nodes  # less than MAX_VALUES for a file extended by others: they share it

    def _node_path(self, parent, index):
        if parent is None:
            return ""
        here = self._paths[-1]
        if isinstance(parent, MappingNode):
            if index is None:  # composing a key: its problems are the mapping's
                return here
            return _join(here, short_name(index.value) if isinstance(index, ScalarNode) else "(key)")
        return "{}[{}]".format(here, index)

    def _stop(self, path, shown, message):
        raise FileProblems(self.problems + [Problem(path, None, message, shown=shown)])

    def compose_node(self, parent, index):
        path = self._node_path(parent, index)
        event = self.peek_event()
        where = _line(event.start_mark)
        if len(self._paths) > MAX_DEPTH:
            self._stop(path, "(nested {} deep)".format(len(self._paths)),
                       "more than {} levels of nesting at {}; a scenario nests at most {}".format(
                           MAX_DEPTH, where, MAX_DEPTH))
        self.nodes += 1
        if self.nodes > self._max_nodes:
            counted = " counting every file of its extends chain" if self._max_nodes < MAX_VALUES else ""
            self._stop(path, "(too large)", "more than {} values (mappings, lists and leaves){} by {}; a scenario "
                                            "holds at most {}".format(MAX_VALUES, counted, where, MAX_VALUES))
        if isinstance(event, AliasEvent) or event.anchor is not None:
            sign = "*" if isinstance(event, AliasEvent) else "&"
            self._stop(path, sign + cut(str(event.anchor), 20),
                       "a YAML {} at {}: scenario files use no anchors or aliases; write the field out, or "
                       "build on another file with 'extends'".format(
                           "alias" if sign == "*" else "anchor", where))
        tagged = isinstance(event, (ScalarEvent, CollectionStartEvent)) and event.tag is not None
        if tagged:
            self.problems.append(Problem(path, None, "an explicit YAML tag at {}; scenario files use plain values "
                                         "only (quote a text)".format(where),
                                         shown=cut(str(event.tag).replace(_TAG, "!!"), 40)))
        self._paths.append(path)
        try:
            node = yaml.SafeLoader.compose_node(self, parent, index)
        finally:
            self._paths.pop()
        if isinstance(node, ScalarNode) and not (isinstance(parent, MappingNode) and index is None):
            self._check_scalar(node, path, tagged)
        elif isinstance(node, MappingNode):
            self._check_keys(node, path)
        return node

    def _check_scalar(self, node, path, tagged):
        if node.tag not in PLAIN_SCALARS:
            if tagged:
                return  # already refused for its tag
            self.problems.append(Problem(path, node.value, "YAML reads this as {} at {}; quote it if it is "
                                         "text".format(_READ_AS.get(node.tag, "a " + node.tag), _line(node.start_mark))))
            return
        complaint = text_complaint(node.value)  # numbers are checked as text too: for their length
        if complaint:
            self.problems.append(Problem(path, node.value, "{} ({})".format(complaint, _line(node.start_mark))))

    def _check_keys(self, node, path):
        first_seen = {}
        for key, _ in node.value:
            if not isinstance(key, ScalarNode) or key.tag != _TAG + "str":
                if isinstance(key, ScalarNode):
                    name, what = short_name(key.value), PLAIN_SCALARS.get(key.tag) or _READ_AS.get(key.tag, "a tagged value")
                else:
                    what = "a mapping" if isinstance(key, MappingNode) else "a list"
                    name = "(" + what + ")"
                self.problems.append(Problem(_join(path, name), None, (
                    "a field name must be text; YAML reads this one as {} ({}): quote it (YAML reads yes, no, "
                    "on, off as true or false, and digits as numbers)").format(what, _line(key.start_mark)),
                    shown="(not text)"))
                continue
            complaint = key_complaint(key.value)
            if complaint:
                self.problems.append(Problem(_join(path, short_name(key.value)), key.value, "{} ({})".format(
                    complaint, _line(key.start_mark))))
                continue
            if key.value in first_seen:
                self.problems.append(Problem(_join(path, key.value), None, (
                    "the field '{}' is given twice in one mapping, at {} and at {}; give it once (YAML would "
                    "silently keep the last)").format(key.value, _line(first_seen[key.value]), _line(key.start_mark)),
                    shown="(twice)"))
            else:
                first_seen[key.value] = key.start_mark


def read_bytes(path, budget=MAX_FILE_BYTES):
    """The bytes of the file at ``path``: a regular file of at most ``budget`` bytes (FileProblems if not)."""
    name = str(path)
    try:
        info = os.stat(name)
    except (OSError, ValueError) as error:  # ValueError: a name holding a NUL character
        raise FileProblems([Problem("", None, "cannot read the file: {}".format(
            getattr(error, "strerror", None) or error))])
    if stat.S_ISDIR(info.st_mode):
        raise FileProblems([Problem("", None, "cannot read the file: a folder, not a scenario file")])
    if not stat.S_ISREG(info.st_mode):
        raise FileProblems([Problem("", None, "cannot read the file: not a regular file (a device, pipe or socket)")])
    if info.st_size > budget:
        raise FileProblems([_too_big(info.st_size, budget)])
    try:
        with open(name, "rb") as handle:
            data = handle.read(budget + 1)
    except OSError as error:
        raise FileProblems([Problem("", None, "cannot read the file: {}".format(error.strerror or error))])
    if len(data) > budget:  # it grew since stat
        raise FileProblems([_too_big(len(data), budget)])
    return data


def _too_big(size, budget):
    if budget < MAX_FILE_BYTES:
        return Problem("", None, "{} bytes: with the files it builds on (extends), more than {} bytes "
                                 "({} KiB); a scenario and the files it extends are at most that together".format(
                                     size, MAX_FILE_BYTES, MAX_FILE_BYTES // 1024))
    return Problem("", None, "{} bytes: a scenario file is at most {} bytes ({} KiB)".format(
        size, MAX_FILE_BYTES, MAX_FILE_BYTES // 1024))


def decode(data):
    """The text of the bytes ``data``: UTF-8 (an initial byte-order mark is dropped), or FileProblems."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        raise FileProblems([Problem("", None, (
            "not UTF-8 text: the byte 0x{:02x} at offset {} (line {}, column {}) {}; scenario files are "
            "UTF-8").format(data[error.start], error.start, line, column, error.reason))])


def parse(text, max_nodes=MAX_VALUES):
    """(the value of the YAML document ``text``, its count of nodes), or FileProblems listing every problem found."""
    try:
        loader = ScenarioLoader(text, max_nodes)
    except yaml.reader.ReaderError as error:  # an unprintable character, raw in the file
        raise FileProblems([_reader_problem(text, error)])
    try:
        node = loader.get_single_node()
        if loader.problems:
            raise FileProblems(loader.problems)
        return (loader.construct_document(node) if node is not None else None), loader.nodes
    except yaml.reader.ReaderError as error:
        raise FileProblems(loader.problems + [_reader_problem(text, error)])
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = " at line {}, column {}".format(mark.line + 1, mark.column + 1) if mark else ""
        reason = getattr(error, "problem", None) or str(error)
        raise FileProblems(loader.problems + [Problem("", None, "not valid YAML{}: {}".format(
            where, cut(str(reason), 200)))])
    finally:
        loader.dispose()


def _reader_problem(text, error):
    position = error.position
    line = text.count("\n", 0, position) + 1
    column = position - (text.rfind("\n", 0, position) + 1) + 1
    return Problem("", None, "the unprintable character U+{:04X} at line {}, column {}; scenario files hold "
                             "printable text, tabs and newlines only".format(error.character, line, column))


def read(path, budget=(MAX_FILE_BYTES, MAX_VALUES)):
    """(value of the YAML file at ``path``, (its size in bytes, its count of values)); FileProblems when it
    cannot be used.  ``budget``: the bytes and values it may have (less for a file others extend)."""
    data = read_bytes(path, budget[0])
    value, nodes = parse(decode(data), budget[1])
    return value, (len(data), nodes)
