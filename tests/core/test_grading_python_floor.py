"""One Python in the page and in CI: syntax the page's Python 3.8 (Pyodide 0.17.1) cannot parse is
refused by ``mmlab grade`` under the lab's CPython with the page's message, once for the file and
not once per check; a 3.9 library call or dict union is not syntax and fails only where it runs."""
import json
import os
import subprocess
import sys

import pytest

from mmlab.grading import LocalStudent, load_exercise, run_checks
from mmlab.grading.page import check_request
from mmlab.grading.syntax import newer_statement, syntax_problem

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))


def _solution():
    with open(load_exercise("track_rates").solution_path, encoding="utf-8") as handle:
        return handle.read()


# Each a correct track_rates solution, but for one construct Python 3.8 cannot parse:
# (source, line, column, construct) with the line and column the page marks.
MATCH = _solution().replace(
    "    theta = pose[2]\n",
    "    match pose:\n        case [_, _, theta]:\n            pass\n")
WALRUS = _solution().replace(
    "    half = 0.5 * track_width\n",
    "    halves = [0.0]\n    halves[i := 0] = 0.5 * track_width\n    half = halves[i]\n")
EXCEPT_STAR = _solution().replace(
    "    theta = pose[2]\n",
    "    try:\n        theta = pose[2]\n    except* IndexError:\n        raise\n")
REFUSED = {
    "match": (MATCH, "match pose:", "a match statement needs Python 3.10"),
    "walrus in a subscript": (WALRUS, "halves[i := 0]", "an assignment expression (:=) without parentheses"),
    "except*": (EXCEPT_STAR, "except* IndexError:", "except* (an exception group handler) needs Python 3.11"),
}


def _where(source, text):
    """Line and column (from 1) of ``text`` in ``source``: where the construct starts."""
    for number, line in enumerate(source.splitlines(), 1):
        if text in line:
            column = line.index(text) + 1
            return number, column + (text.index("i :=") if ":=" in text else 0)
    raise AssertionError(text)


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_the_construct_runs_under_this_python_so_only_the_floor_refuses_it(name):
    """Without the floor check these files load and score full marks under 3.11 (the finding)."""
    source = REFUSED[name][0]
    namespace = {}
    exec(compile(source, "submission.py", "exec"), namespace)
    assert namespace["pose_rate"]([0.0, 0.0, 0.5], 1.0, 0.0)[2] == 0.0
    assert namespace["track_rates"](1.0, 0.0, 0.5, 0.4) == [2.0, 2.0]


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_mmlab_grade_refuses_it_with_the_pages_message_once(name, tmp_path):
    source, text, words = REFUSED[name]
    line, column = _where(source, text)
    path = tmp_path / "track_rates.py"
    path.write_text(source, encoding="utf-8")
    out = tmp_path / "results.json"
    done = subprocess.run([sys.executable, "-m", "mmlab", "grade", "track_rates", str(path), "--json", str(out)],
                          capture_output=True, text=True, timeout=240, cwd=REPO)
    assert done.returncode == 0, done.stderr
    record = json.loads(out.read_text())
    message = "your file has a syntax error at line {}, column {}: ".format(line, column)
    assert record["score"] == 0 and record["max_score"] == 10
    assert record["load_error"]["kind"] == "syntax"
    assert record["load_error"]["message"].startswith(message) and words in record["load_error"]["message"]
    assert "the page runs Python 3.8" in record["load_error"]["message"]
    assert (record["load_error"]["syntax"]["line"], record["load_error"]["syntax"]["column"]) == (line, column)
    # once for the file: in the record's output, in no check's
    assert record["output"].count(message) == 1
    assert all(message not in t["output"] and t["score"] == 0 for t in record["tests"])
    assert len(record["tests"]) == len(load_exercise("track_rates").checks) and all(t["output"].startswith("not run: your file did not load")
                                              for t in record["tests"])
    # the page's entry gives the same text for the same file (under any interpreter: the floor is the page's)
    exercise = load_exercise("track_rates")
    reply = json.loads(check_request(json.dumps({"exercise": "track_rates", "checks_source": exercise.checks_source,
                                                 "code": source})))
    assert reply["ok"] and reply["results"]["score"] == 0
    assert reply["results"]["load_error"]["message"] == record["load_error"]["message"]
    assert all(message not in t["output"] for t in reply["results"]["tests"])


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_the_3_8_parser_path_names_the_same_construct_at_the_same_place(name):
    """Under 3.8 the parser fails on the construct's line; the tokens there give the same line, column, words."""
    source, text, words = REFUSED[name]
    line, column = _where(source, text)
    found = newer_statement(source, line)
    problem = syntax_problem(source)
    assert found is not None and found[2:] == (line, column) == (problem.line, problem.column)
    assert found[0] == problem.construct and words.startswith(found[0][:20])


def test_3_8_syntax_that_looks_newer_is_accepted():
    accepted = ("match = [1]\nmatch[0] = 2\nmatch.append(3)\n"
                "with (open(__file__)) as f, (open(__file__)):\n    pass\n"
                "def f(a, /, b):\n    return [y := a, y ** 2], f(x := b), a[(z := 0)]\n"
                "@f.g(1)\ndef h(): pass\n")
    assert syntax_problem(accepted) is None


def test_a_dict_union_is_not_syntax_it_runs_here_and_raises_under_3_8():
    """``a | b`` on dicts parses under 3.8 (it is an operator): the grader cannot refuse it as syntax.
    Under 3.11 it runs; under the page's 3.8 it raises TypeError in the checks that call it."""
    source = _solution().replace("    return [v * math.cos(theta), v * math.sin(theta), omega]\n",
                                 "    parts = {'x': v * math.cos(theta)} | {'y': v * math.sin(theta)}\n"
                                 "    return [parts['x'], parts['y'], omega]\n")
    assert syntax_problem(source) is None
    results = run_checks(load_exercise("track_rates").checks, LocalStudent(source))
    assert sum(r.score for r in results) == 10  # under this interpreter (3.9+); the page's 3.8 raises
    assert sys.version_info >= (3, 9)


def test_a_plain_syntax_error_is_reported_once_with_its_line():
    exercise = load_exercise("track_rates")
    reply = json.loads(check_request(json.dumps({"exercise": "track_rates", "checks_source": exercise.checks_source,
                                                 "code": "import math\n\ndef body_velocity(:\n"})))
    results = reply["results"]
    assert results["score"] == 0 and results["load_error"]["syntax"]["line"] == 3
    assert results["load_error"]["message"].startswith("your file has a syntax error at line 3")
    assert all("syntax error" not in t["output"] for t in results["tests"])
