"""What a scenario may hold at most, and the checks of plain values both readers share.

A scenario reaches the core as a YAML file (``load_file``, CPython) or as a
parsed mapping (``from_dict``: the page sends JSON to the worker).  Either way
it is untrusted text, so its size, nesting, texts and numbers are bounded
before the schema looks at them: whatever is thrown at the core, the answer
is a refusal naming the file and the field, quickly, never an internal error.

The figures in the comments were measured on the 18 scenarios in
``scenarios/`` (the largest file, the deepest nesting, the longest text);
each limit leaves several times that room.
"""
from __future__ import annotations

import re

# A scenario file, and a scenario with every file it extends together, is at most this many bytes.
# The largest real file, mm_case1_smooth.yaml, is 7,729 bytes (8 times room).  The pure-Python
# YAML loader reads real files at about 300 KB/s: a file refused at its last byte took 0.2 s.
MAX_FILE_BYTES = 64 * 1024

# A value sits inside at most this many mappings (or lists).  Real scenarios nest 5 deep
# (controller.cmac.input_range.speed.value); PyYAML composes, and copy.deepcopy copies, by
# recursion, so a bound far below Python's recursion limit (1000 frames) keeps both safe.
MAX_DEPTH = 16

# A scenario holds at most this many values (mappings, lists and leaves, counted one each; in a
# file, with the files it extends).  The largest real one, mm_case1_smooth.yaml, holds 263.  It
# bounds the work where the size does not: PyYAML costs ~20 us a token, so 64 KiB of one-character
# items ("[1,1,1,...]") took 1.3 s before this count stopped it after 5000 (0.2 s); and a mapping
# from the page, or one whose parts are shared, is checked in bounded time.
MAX_VALUES = 5000

# A text is at most this many characters.  The longest real one (a description) has 254.
# It also stays below CPython's limit on converting text to an int (4,300 digits since 3.11),
# so no scalar that reaches the YAML constructor can trip that limit.
MAX_TEXT_LENGTH = 4000

# A field name, a dotted path in ``changes`` or ``--set``, is at most this many characters.
# The longest real field name has 27; the longest path (controller.cmac.input_range.yaw_acceleration)
# has 44.
MAX_KEY_LENGTH = 200

# A whole number is at most this large in size: 2**53, the largest range in which a float64
# (what the core computes with, and what JavaScript numbers are) holds every integer exactly.
# The largest real bound is a seed's 2**31 - 1; the largest real integer is 50,000.
MAX_INT = 2 ** 53

# A variant's chain of ``extends`` has at most this many steps.  The longest real one has 2
# (base_smc_cmac_laps -> base_smc_cmac_circle_offset -> base_smc_cmac_circle).
MAX_EXTENDS = 8

# A refusal lists at most this many problems (then says how many more): enough to fix a file in
# one go (a leaf of a real scenario mutated gives at most 2), short enough to read.
MAX_PROBLEMS = 100

# A message quotes at most this many characters of a value (then "..." and its size).
MAX_SHOWN = 60

# Characters no scenario text may hold: control characters other than tab and newline (C0, DEL,
# C1), the bidirectional embedding/override/isolate controls (they make a printed line read
# differently from what it holds), lone surrogates (they cannot be printed or encoded as UTF-8:
# a title holding one crashed ``mmlab run`` at print) and the two non-characters U+FFFE/U+FFFF.
UNPRINTABLE = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069\ud800-\udfff\ufffe\uffff]")


def escape(text):
    """``text`` with every unprintable character written as an escape (safe to print anywhere)."""
    return UNPRINTABLE.sub(lambda match: "\\u{:04x}".format(ord(match.group())), text)


def one_line(text):
    """``text`` escaped, with tabs and newlines written as escapes too: a problem stays on its one line."""
    return escape(text).replace("\n", "\\n").replace("\t", "\\t")


def cut(text, limit=MAX_SHOWN):
    """``text`` cut to ``limit`` characters (with ``...`` and its length), then escaped."""
    if len(text) > limit:
        return escape(text[:limit]) + "... ({} characters)".format(len(text))
    return escape(text)


def short_name(key):
    """A field name for a field path in a message: cut to MAX_SHOWN characters (with "..."), escaped."""
    return escape(key[:MAX_SHOWN]) + ("..." if len(key) > MAX_SHOWN else "")


def integer_size(number):
    """``400-digit`` for a (large) int, without converting it to text (CPython refuses ints of 4,300+ digits)."""
    digits = int(abs(number).bit_length() * 0.30103) + 1  # log10(2): exact or one too many
    if digits > 1 and abs(number) < 10 ** (digits - 1):
        digits -= 1
    return "{}-digit".format(digits)


def text_complaint(text, limit=MAX_TEXT_LENGTH):
    """None when ``text`` is an allowed text, otherwise what is allowed."""
    if len(text) > limit:
        return "a text of {} characters; at most {} are allowed".format(len(text), limit)
    bad = UNPRINTABLE.search(text)
    if bad:
        return ("holds the unprintable character U+{:04X} at character {}; texts hold printable characters, "
                "tabs and newlines only").format(ord(bad.group()), bad.start() + 1)
    return None


def key_complaint(key):
    """None when ``key`` is an allowed field name, otherwise what is allowed."""
    if not isinstance(key, str):
        return ("a field name must be text, got {} (YAML reads yes, no, on, off as true or false "
                "and digits as numbers: quote the name)").format(_type_name(key))
    if len(key) > MAX_KEY_LENGTH:
        return "a field name of {} characters; at most {} are allowed".format(len(key), MAX_KEY_LENGTH)
    if "\n" in key or "\t" in key:
        return "a field name holds a newline or a tab; field names are one word or a dotted path"
    return text_complaint(key)


def leaf_complaint(value):
    """None when ``value`` may appear in a scenario as a leaf (text, number, true/false, null)."""
    if isinstance(value, str):
        return text_complaint(value)
    if isinstance(value, bool) or value is None or isinstance(value, float):
        return None  # a non-finite float is refused by the field that expects a number
    if isinstance(value, int):
        if abs(value) > MAX_INT:
            return "a whole number must be at most 2**53 = {} in size".format(MAX_INT)
        return None
    return ("a {} value; a scenario holds text, numbers, true or false, mappings and lists only"
            .format(_type_name(value)))


def _type_name(value):
    return {bool: "true or false", type(None): "null", int: "a number", float: "a number", str: "text",
            dict: "a mapping", list: "a list", tuple: "a list"}.get(type(value), type(value).__name__)
