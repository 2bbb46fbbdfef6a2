"""The page's Python is the grader's: syntax newer than Python 3.8 is refused in both, in the same words.

The page's offline runtime is Pyodide 0.17.1, whose Python is 3.8; CI grades under the lab's own
CPython (3.11 in the lab's environment).  A ``match`` statement that 3.11 runs would score full
marks with ``mmlab grade`` and zero in the page, so :func:`syntax_problem` holds every submission to
the page's floor, whichever interpreter grades it:

- under Python 3.8 the parser itself refuses newer syntax; the refused statement is recognised from
  its tokens (:func:`newer_statement`), so the message names the construct, not "invalid syntax";
- under a newer Python the file parses, and the tree is searched for what 3.8 cannot parse
  (:func:`newer_constructs`).

Both give the same line, column and construct, and :func:`syntax_message` turns them into the one
text the page and the command line show.  The search uses the standard library only (``ast`` and
``tokenize``): it runs in the page's worker, where vermin (the lab's own floor check in its tests)
is not installed, and in a grader installed without the test extras.  ``ast.parse(...,
feature_version=(3, 8))`` is not used: under 3.11 it misses a bare walrus in a subscript, a
starred subscript and PEP 614 decorators, and it refuses ``with (a, b):``, which 3.8 parses.  It covers syntax only: a
3.9 library call (``str.removeprefix``) or a dict union ``a | b`` parses under 3.8 and fails when
it runs, as a raise in the check that calls it.

>>> syntax_problem("def f(x):\\n    match x:\\n        case 1:\\n            return 2\\n").message
'your file has a syntax error at line 2, column 5: a match statement needs Python 3.10; the page runs Python 3.8, and the grader accepts what the page runs'
"""
from __future__ import annotations

import ast
import io
import keyword
import tokenize

FLOOR = (3, 8)
FLOOR_TEXT = "{}.{}".format(*FLOOR)

MATCH = ("a match statement", "3.10")
EXCEPT_STAR = ("except* (an exception group handler)", "3.11")
WITH_PARENTHESES = ("context managers in parentheses after with", "3.9")
WALRUS_BARE = ("an assignment expression (:=) without parentheses in a subscript or a set", "3.10")
DECORATOR = ("a decorator that is not a dotted name or a call of one", "3.9")
STAR_SUBSCRIPT = ("a starred expression in a subscript", "3.11")
TYPE_PARAMETERS = ("type parameters in brackets", "3.12")
TYPE_ALIAS = ("a type statement", "3.12")


_KEYWORDS = frozenset(keyword.kwlist)


class SyntaxProblem(object):
    """Where and why a file does not parse under the floor: line and column count from 1."""

    __slots__ = ("line", "column", "construct", "since", "detail")

    def __init__(self, line, column, construct=None, since=None, detail=""):
        self.line, self.column = int(line or 1), max(1, int(column or 1))
        self.construct, self.since, self.detail = construct, since, detail

    @property
    def message(self):
        return syntax_message(self.line, self.column, self.construct, self.since, self.detail)

    def as_dict(self):
        return {"line": self.line, "column": self.column, "construct": self.construct, "since": self.since,
                "message": self.message}


def syntax_message(line, column, construct=None, since=None, detail=""):
    """The one message for a syntax error, from its line and column (from 1) and the construct, if newer.

    >>> syntax_message(3, 1, "except* (an exception group handler)", "3.11")
    'your file has a syntax error at line 3, column 1: except* (an exception group handler) needs Python 3.11; the page runs Python 3.8, and the grader accepts what the page runs'
    >>> syntax_message(1, 18, detail="invalid syntax")
    'your file has a syntax error at line 1, column 18: invalid syntax'
    """
    where = "your file has a syntax error at line {}, column {}".format(line, column)
    if construct:
        return "{}: {} needs Python {}; the page runs Python {}, and the grader accepts what the page runs".format(
            where, construct, since, FLOOR_TEXT)
    return "{}: {}".format(where, detail or "invalid syntax")


def _logical_lines(source):
    """The file's logical lines as lists of significant tokens; tokenizing stops at the first error."""
    lines, current = [], []
    skip = (tokenize.COMMENT, tokenize.NL, tokenize.INDENT, tokenize.DEDENT, tokenize.ENCODING)
    try:
        for token in tokenize.generate_tokens(io.StringIO(source).readline):
            if token.type in skip:
                continue
            if token.type in (tokenize.NEWLINE, tokenize.ENDMARKER):
                if current:
                    lines.append(current)
                current = []
            else:
                current.append(token)
    except (tokenize.TokenError, IndentationError, SyntaxError):
        pass
    if current:
        lines.append(current)
    return lines


def _classify(tokens):
    """(construct, since, token) for a logical line that only a newer Python parses as a statement, else None."""
    first = tokens[0]
    text = [t.string for t in tokens]
    if first.type == tokenize.NAME and first.string == "match" and len(text) > 2 and text[-1] == ":" \
            and text[1] not in ("=", ":", ".", ",", ")") and not text[1].endswith("="):
        return MATCH + (first,)
    if first.string == "except" and len(text) > 1 and text[1] == "*":
        return EXCEPT_STAR + (first,)
    if first.string == "@" and len(tokens) > 1:
        names = [t for t in tokens[1:] if t.string not in (".",)]
        dotted = all(t.type == tokenize.NAME for t in tokens[1:] if t.string != ".") or \
            text[-1] == ")" and "(" in text and all(t.type == tokenize.NAME or t.string == "."
                                                    for t in tokens[1:text.index("(")])
        if names and not dotted:
            return DECORATOR + (tokens[1],)
    opened = []  # the open brackets, each with whether it is a subscript
    for index, t in enumerate(tokens):
        before = tokens[index - 1] if index else None
        if t.string in ("(", "[", "{"):
            subscript = t.string == "[" and before is not None and (
                before.type in (tokenize.NAME, tokenize.STRING) and before.string not in _KEYWORDS
                or before.string in (")", "]", "}"))
            opened.append((t.string, subscript))
        elif t.string in (")", "]", "}"):
            if opened:
                opened.pop()
        elif t.string == ":=" and opened and (opened[-1][1] or opened[-1][0] == "{") and before is not None \
                and before.string not in ("(",):
            return WALRUS_BARE + (before,)
        elif t.string == "*" and opened and opened[-1][1] and before is not None and before.string in ("[", ","):
            return STAR_SUBSCRIPT + (t,)
    start = 2 if first.string == "async" else 1
    if text[start - 1:start] == ["with"] and text[start:start + 1] == ["("]:
        depth = 0
        for t in tokens[start:]:
            if t.string in ("(", "[", "{"):
                depth += 1
            elif t.string in (")", "]", "}"):
                depth -= 1
            elif depth == 1 and t.string == "as":
                return WITH_PARENTHESES + (first,)
            if depth == 0:
                break
    return None


def newer_statement(source, line):
    """(construct, since, line, column) of the newer statement around ``line``, or None: for a SyntaxError under 3.8."""
    for tokens in _logical_lines(source):
        if tokens[0].start[0] <= line <= tokens[-1].end[0]:
            found = _classify(tokens)
            if found:
                construct, since, token = found
                return construct, since, token.start[0], token.start[1] + 1
            return None
    return None


def _column(lines, line, byte_offset):
    """The column (from 1, in characters) of a node's ``col_offset`` (in UTF-8 bytes) on ``line`` (from 1)."""
    text = lines[line - 1] if 0 < line <= len(lines) else ""
    return len(text.encode("utf-8")[:byte_offset].decode("utf-8", "replace")) + 1


def _opened_by_parenthesis(lines, node):
    """Whether the character before ``node`` in the source (skipping spaces and line ends) is ``(``."""
    row, column = node.lineno, _column(lines, node.lineno, node.col_offset) - 1
    while row >= 1:
        before = lines[row - 1][:column].rstrip() if column is not None else lines[row - 1].rstrip()
        if before:
            return before.endswith("(")
        row, column = row - 1, None
    return False


def newer_constructs(tree, source):
    """[(line, column, construct, since)] in ``tree`` that Python 3.8 cannot parse; line and column from 1."""
    lines = source.splitlines() or [""]
    statements = None  # logical lines by where they start, tokenized when a with statement needs them
    found = []

    def add(node, what):
        found.append((node.lineno, _column(lines, node.lineno, node.col_offset)) + what)

    for node in ast.walk(tree):
        kind = type(node).__name__
        if kind == "Match":
            add(node, MATCH)
        elif kind == "TryStar":
            add(node.handlers[0] if node.handlers else node, EXCEPT_STAR)
        elif kind == "TypeAlias":
            add(node, TYPE_ALIAS)
        elif kind in ("FunctionDef", "AsyncFunctionDef", "ClassDef"):
            if getattr(node, "type_params", None):
                add(node, TYPE_PARAMETERS)
            for decorator in node.decorator_list:
                target = decorator.func if isinstance(decorator, ast.Call) else decorator
                while isinstance(target, ast.Attribute):
                    target = target.value
                if not isinstance(target, ast.Name):
                    add(decorator, DECORATOR)
        elif kind in ("With", "AsyncWith"):
            if statements is None:
                statements = {(t[0].start[0], t[0].start[1] + 1): t for t in _logical_lines(source)}
            tokens = statements.get((node.lineno, _column(lines, node.lineno, node.col_offset)))
            if tokens and _classify(tokens):
                add(node, WITH_PARENTHESES)
        elif kind == "Subscript":
            inner = node.slice
            if type(inner).__name__ == "Index":  # Python 3.8's tree
                inner = inner.value
            parts = inner.elts if isinstance(inner, ast.Tuple) else [inner]
            for part in parts:
                if isinstance(part, ast.NamedExpr) and not _opened_by_parenthesis(lines, part):
                    add(part, WALRUS_BARE)
                if isinstance(part, ast.Starred):
                    add(part, STAR_SUBSCRIPT)
        elif kind == "Set":
            for part in node.elts:
                if isinstance(part, ast.NamedExpr) and not _opened_by_parenthesis(lines, part):
                    add(part, WALRUS_BARE)
    return sorted(found)


def syntax_problem(source, file_name="submission.py"):
    """A :class:`SyntaxProblem` when ``source`` would not compile under Python 3.8 (the page's), else None."""
    try:
        tree = ast.parse(source, file_name)
    except SyntaxError as error:
        newer = newer_statement(source, error.lineno or 1)
        if newer:
            construct, since, line, column = newer
            return SyntaxProblem(line, column, construct, since)
        return SyntaxProblem(error.lineno, error.offset, detail=error.msg)
    except (ValueError, RecursionError, MemoryError) as error:  # a null byte (3.8-3.11), nesting past the parser's
        return SyntaxProblem(1, 1, detail="the file cannot be parsed ({})".format(error))
    found = newer_constructs(tree, source)
    if found:
        line, column, construct, since = found[0]
        return SyntaxProblem(line, column, construct, since)
    try:
        compile(tree, file_name, "exec")  # what the parser lets through and the compiler refuses
    except SyntaxError as error:
        return SyntaxProblem(error.lineno, error.offset, detail=error.msg)
    except (ValueError, RecursionError, MemoryError) as error:
        return SyntaxProblem(1, 1, detail="the file cannot be compiled ({})".format(error))
    return None
