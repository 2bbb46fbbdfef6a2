"""Text that came from a submission, made safe to print and to store in results.json.

Whatever a submission prints or puts in an exception message ends up in feedback that Gradescope
shows and that the command line prints.  :func:`printable` makes any such text valid UTF-8 with no
control characters (no carriage returns, escape sequences or bidirectional overrides that could
redraw or reorder what the reader sees); :func:`quoted` bounds it, with a note of what was cut,
and marks every line of it, so that no line a submission writes can pass for one of
the grader's own (``PASS``, ``FAIL``, a score).
"""
from __future__ import annotations

QUOTE = "  | "
# Characters that change how the following text is drawn: C0 and C1 controls (but newline and
# tab), DEL, and Unicode's bidirectional embeddings, overrides and isolates, line and paragraph
# separators.
_INVISIBLE = set(range(0x00, 0x20)) - {0x09, 0x0A} | {0x7F} | set(range(0x80, 0xA0)) | set(
    range(0x202A, 0x202F)) | set(range(0x2066, 0x206A)) | {0x2028, 0x2029, 0x200E, 0x200F, 0x061C, 0xFEFF}


def printable(text):
    """``text`` as valid Unicode without lone surrogates or drawing controls (each shown as ``\\xNN``/``\\uNNNN``)."""
    if not isinstance(text, str):
        text = str(text)
    text = text.encode("utf-8", "replace").decode("utf-8")  # a lone surrogate becomes '?'
    if not any(ord(c) in _INVISIBLE for c in text):
        return text
    out = []
    for c in text:
        code = ord(c)
        if code in _INVISIBLE:
            out.append("\\x{:02x}".format(code) if code < 0x100 else "\\u{:04x}".format(code))
        else:
            out.append(c)
    return "".join(out)


def quoted(text, limit):
    """Student text for feedback: printable, cut at ``limit`` characters, every line marked with ``  | ``."""
    text = printable(text).rstrip("\n")
    lines = "\n".join(QUOTE + line for line in text[:limit].split("\n"))
    if len(text) > limit:
        lines += "\n[... {} more characters cut by the grader]".format(len(text) - limit)
    return lines
