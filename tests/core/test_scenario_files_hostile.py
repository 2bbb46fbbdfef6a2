"""Broken and hostile scenario files: each refused clearly, quickly, never an internal error.

Every case runs the command line as CI does (``python -m mmlab validate ...`` in a subprocess)
and checks the exit code (2: invalid), that stderr names the file and the field, and a bound on
the time.  The limits are in ``mmlab/scenarios/limits.py``; README.md "Scenario files" sums them up.
"""
import copy
import json
import os
import subprocess
import sys
import time

import pytest
import yaml

from mmlab.scenarios import ScenarioError, from_dict, load_file
from mmlab.scenarios.limits import (MAX_DEPTH, MAX_EXTENDS, MAX_FILE_BYTES, MAX_INT, MAX_KEY_LENGTH, MAX_TEXT_LENGTH,
                                    MAX_VALUES)
from mmlab.scenarios.load import read_yaml
from mmlab.worker import handle_request

from conftest import ROOT, SCENARIOS

# A refusal itself takes well under a second (the in-process checks below hold it to WORK_SECONDS);
# a CLI call adds the interpreter's start-up (~0.2 s here), so its bound leaves room for a slow runner.
CLI_SECONDS = 5.0
WORK_SECONDS = 1.0

REAL = sorted(SCENARIOS.glob("*.yaml"))
BASE = (SCENARIOS / "base_circle.yaml").read_text(encoding="utf-8")


class Result(object):
    def __init__(self, completed, seconds):
        self.returncode = completed.returncode
        self.stdout = completed.stdout.decode("utf-8", "replace")
        self.stderr = completed.stderr.decode("utf-8", "replace")
        self.seconds = seconds


def cli(*args):
    """``python -m mmlab ARGS`` from the repository; args may be bytes (a non-UTF-8 command line)."""
    command = [sys.executable, "-m", "mmlab"] + [a if isinstance(a, bytes) else str(a) for a in args]
    start = time.perf_counter()
    completed = subprocess.run(command, capture_output=True, cwd=str(ROOT), timeout=60)
    return Result(completed, time.perf_counter() - start)


def refused(result, file, field, *needles):
    """Exit 2 within CLI_SECONDS, a line ``file: field: ...`` in stderr holding every needle; that line."""
    assert result.returncode == 2, (result.returncode, result.stderr[-2000:])
    assert result.seconds < CLI_SECONDS, result.seconds
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr, result.stderr[-2000:]
    prefix = "{}: {}: ".format(file, field) if field else "{}: ".format(file)
    lines = [line for line in result.stderr.splitlines() if line.startswith(prefix)]
    assert lines, (prefix, result.stderr[:2000])
    matching = [line for line in lines if all(needle in line for needle in needles)]
    assert matching, (needles, lines)
    assert all(len(line) < 1000 for line in result.stderr.splitlines())  # values are quoted cut short
    return matching[0]


def write(path, text):
    if isinstance(text, str):
        text = text.encode("utf-8")
    path.write_bytes(text)
    return path


def variant_of_base(tmp_path, old, new, name="bad.yaml"):
    """base_circle.yaml with the line holding ``old`` replaced by ``new``."""
    assert BASE.count(old) == 1, old
    lines = BASE.splitlines(True)
    index = next(i for i, line in enumerate(lines) if old in line)
    lines[index] = new if new.endswith("\n") else new + "\n"
    return write(tmp_path / name, "".join(lines))


def timed(function, *args):
    start = time.perf_counter()
    try:
        function(*args)
    except ScenarioError as error:
        return error, time.perf_counter() - start
    raise AssertionError("not refused")


# --- YAML aliases ---------------------------------------------------------------------------------------

BILLION_LAUGHS = """kind: base_kinematic
a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]
b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
title: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
"""


def test_an_alias_bomb_is_refused_without_expanding_it(tmp_path):
    bomb = write(tmp_path / "bomb.yaml", BILLION_LAUGHS)  # 10**9 strings once expanded
    error, seconds = timed(read_yaml, bomb)
    assert seconds < WORK_SECONDS
    assert [p.path for p in error.problems] == ["a"] and "anchor" in error.problems[0].message
    result = cli("validate", bomb)
    refused(result, bomb, "a", "&a", "anchor", "line 2")
    assert len(result.stderr) < 1000


def test_any_alias_is_refused_naming_the_field(tmp_path):
    # scenario files use no anchors or aliases (none of scenarios/*.yaml does): even a harmless one is refused
    aliased = variant_of_base(tmp_path, "K2: {value: 4.0", "    K2: *k1")
    refused(cli("validate", aliased), aliased, "controller.gains.K2", "*k1", "alias")
    anchored = variant_of_base(tmp_path, "K1: {value: 2.0", '    K1: &k1 {value: 2.0, source: assumed, why: "x"}',
                               "anchored.yaml")
    refused(cli("validate", anchored), anchored, "controller.gains.K1", "&k1", "anchor")


# --- nesting ----------------------------------------------------------------------------------------------

def test_deep_nesting_is_refused_naming_the_field(tmp_path):
    flow = write(tmp_path / "flow.yaml", "kind: base_kinematic\ntitle: " + "[" * 30000 + "]" * 30000 + "\n")
    line = refused(cli("validate", flow), flow, "title" + "[0]" * MAX_DEPTH, "levels of nesting")
    assert "at most {}".format(MAX_DEPTH) in line
    block = write(tmp_path / "block.yaml", "kind: base_kinematic\n" + "".join(
        "  " * depth + "robot:\n" for depth in range(200)) + "  " * 200 + "robot: 1\n")
    refused(cli("validate", block), block, ".".join(["robot"] * MAX_DEPTH), "levels of nesting")
    # a mapping from the page, nested far past Python's recursion limit
    deep = {}
    node = deep
    for _ in range(100000):
        node["robot"] = {}
        node = node["robot"]
    error, seconds = timed(from_dict, deep, "page")
    assert seconds < WORK_SECONDS
    assert "nested more than {} levels".format(MAX_DEPTH) in str(error)


# --- extends ----------------------------------------------------------------------------------------------

def test_a_long_chain_of_extends_is_refused(tmp_path):
    write(tmp_path / "c1200.yaml", BASE)
    for i in range(1200):
        write(tmp_path / "c{:04d}.yaml".format(i), "extends: c{:04d}.yaml\n".format(i + 1))
    top = tmp_path / "c0000.yaml"
    refused(cli("validate", top), top, "extends", "c0001.yaml", "a chain of more than {}".format(MAX_EXTENDS))
    near = tmp_path / "c{:04d}.yaml".format(1200 - MAX_EXTENDS)  # exactly MAX_EXTENDS steps: allowed
    result = cli("validate", near)
    assert result.returncode == 0 and "valid base_kinematic scenario" in result.stdout, result.stderr


def test_an_extends_cycle_is_refused_naming_the_chain(tmp_path):
    write(tmp_path / "a.yaml", "extends: b.yaml\ntitle: a\n")
    write(tmp_path / "b.yaml", "extends: c.yaml\ntitle: b\n")
    write(tmp_path / "c.yaml", "extends: a.yaml\ntitle: c\n")
    top = tmp_path / "a.yaml"
    refused(cli("validate", top), "{} (extended by {})".format(tmp_path / "c.yaml", top), "extends",
            "a.yaml -> b.yaml -> c.yaml -> a.yaml")


def test_extends_reads_nothing_outside_the_scenario_folder(tmp_path):
    inside = tmp_path / "scenarios"
    (inside / "more").mkdir(parents=True)
    write(tmp_path / "outside.yaml", BASE)  # a valid scenario, but not in the folder
    write(inside / "more" / "base.yaml", BASE)
    cases = {
        "absolute.yaml": ("extends: {}\n".format(SCENARIOS / "base_circle.yaml"), "an absolute path"),
        "up.yaml": ("extends: ../outside.yaml\n", "leaves the folder"),
        "far_up.yaml": ("extends: more/../../../../../../etc/passwd\n", "leaves the folder"),
    }
    os.symlink(str(tmp_path / "outside.yaml"), str(inside / "link.yaml"))
    cases["through_a_link.yaml"] = ("extends: link.yaml\n", "leaves the folder")
    for name, (text, needle) in cases.items():
        path = write(inside / name, text)
        refused(cli("validate", path), path, "extends", needle)
    below = write(inside / "below.yaml", "extends: more/base.yaml\ntitle: a file below the folder is fine\n")
    assert cli("validate", below).returncode == 0


# --- the bytes of the file --------------------------------------------------------------------------------

def test_a_non_utf8_file_is_reported_and_so_are_the_others(tmp_path):
    good = SCENARIOS / "base_circle.yaml"
    latin1 = write(tmp_path / "latin1.yaml", BASE.replace("Tracked base on a circle", "Base sur un cercle, \xe9t\xe9")
                   .encode("latin-1"))
    result = cli("validate", good, latin1, SCENARIOS / "mm_redundancy.yaml")
    refused(result, latin1, "", "not UTF-8", "byte 0xe9", "offset", "line 6")
    assert "{}: valid".format(good) in result.stdout and "mm_redundancy.yaml: valid" in result.stdout


def test_missing_folder_pipe_and_unreadable_files_are_reported_with_the_others(tmp_path):
    good = SCENARIOS / "base_circle.yaml"
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(str(fifo))  # opening it would wait for a writer for ever
    os.symlink(str(tmp_path / "gone.yaml"), str(tmp_path / "dangling.yaml"))
    files = [tmp_path / "missing.yaml", tmp_path, fifo, tmp_path / "dangling.yaml"]
    needles = ["No such file", "a folder", "not a regular file", "No such file"]
    if os.geteuid() != 0:  # root reads any file
        locked = write(tmp_path / "locked.yaml", BASE)
        locked.chmod(0)
        files.append(locked)
        needles.append("Permission denied")
    result = cli("validate", good, *files)
    for path, needle in zip(files, needles):
        refused(result, path, "", "cannot read the file", needle)
    assert "{}: valid".format(good) in result.stdout


def test_a_huge_file_is_refused_without_reading_it(tmp_path):
    huge = tmp_path / "huge.yaml"
    with open(str(huge), "wb") as handle:  # a 100 MB title
        handle.write(b"kind: base_kinematic\ntitle: ")
        chunk = b"a" * (1 << 20)
        for _ in range(100):
            handle.write(chunk)
        handle.write(b"\n")
    refused(cli("validate", huge), huge, "", "bytes", "at most {} bytes".format(MAX_FILE_BYTES))
    over = write(tmp_path / "over.yaml", BASE + "#" * MAX_FILE_BYTES)
    refused(cli("validate", over), over, "", "at most {} bytes".format(MAX_FILE_BYTES))


def test_a_chain_of_files_shares_one_size_budget(tmp_path):
    # each file fits, but a variant with the files it extends is read as one scenario
    write(tmp_path / "base.yaml", BASE + "#" * (MAX_FILE_BYTES - len(BASE) - 100) + "\n")
    top = write(tmp_path / "top.yaml", "extends: base.yaml\n" + "#" * 200 + "\n")
    refused(cli("validate", top), "{} (extended by {})".format(tmp_path / "base.yaml", top), "", "extends")


# --- values -----------------------------------------------------------------------------------------------

def test_a_huge_integer_is_refused_naming_the_field(tmp_path):
    digits = "9" * 400
    valued = variant_of_base(tmp_path, "K1: {value: 2.0", '    K1: {value: %s, source: assumed, why: "x"}' % digits)
    refused(cli("validate", valued), valued, "controller.gains.K1.value", "400-digit", str(MAX_INT))
    bare = variant_of_base(tmp_path, "K1: {value: 2.0", "    K1: " + digits, "bare.yaml")
    refused(cli("validate", bare), bare, "controller.gains.K1", "400-digit")
    data = yaml.safe_load(BASE)
    data["controller"]["gains"]["K3"]["value"] = 10 ** 5000  # more digits than CPython 3.11+ converts to text
    error, seconds = timed(from_dict, data, "page")
    assert seconds < WORK_SECONDS and [p.path for p in error.problems] == ["controller.gains.K3.value"]


@pytest.mark.parametrize("kind", ["[base_kinematic]", "{base_kinematic: 1}", "1", "null", "true", '"base kinematic"'])
def test_a_kind_that_is_not_one_of_the_kinds_is_refused(tmp_path, kind):
    path = variant_of_base(tmp_path, "kind: base_kinematic", "kind: " + kind)
    refused(cli("validate", path), path, "kind", "must be one of")


@pytest.mark.parametrize("value", ["[circle]", "{circle: 1}", "1", "null", ".nan"])
def test_a_choice_that_is_not_text_is_refused(tmp_path, value):
    path = variant_of_base(tmp_path, "type: circle", "  type: " + value)
    refused(cli("validate", path), path, "reference.type", "must be one of: circle")


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1.0e+999"])
def test_a_non_finite_number_is_refused_where_a_number_is_expected(tmp_path, value):
    path = variant_of_base(tmp_path, "K1: {value: 2.0", '    K1: {value: %s, source: assumed, why: "x"}' % value)
    refused(cli("validate", path), path, "controller.gains.K1", "must be a finite number")


def test_a_field_given_twice_is_refused_naming_key_line_and_path(tmp_path):
    text = BASE.replace("    K2: {value: 4.0", '    K1: {value: 9.0, source: assumed, why: "twice"}\n    K2: {value: 4.0')
    path = write(tmp_path / "twice.yaml", text)
    line_one = text.splitlines().index(next(l for l in text.splitlines() if "K1: {value: 2.0" in l)) + 1
    refused(cli("validate", path), path, "controller.gains.K1", "'K1'", "twice",
            "line {}".format(line_one), "line {}".format(line_one + 1))
    top = write(tmp_path / "top.yaml", BASE + "title: again\n")
    refused(cli("validate", top), top, "title", "twice")
    quoted = write(tmp_path / "quoted.yaml", BASE + '"kind": base_kinematic\n')  # the same name, quoted
    refused(cli("validate", quoted), quoted, "kind", "twice")


@pytest.mark.parametrize("name, text, shown", [
    ("surrogate", r'"\ud800 lone surrogate"', r"\ud800"),
    ("escape", r'"\x1b[2J cleared"', r"\u001b"),
    ("nul", r'"\0 nul"', r"\u0000"),
    ("bidi", "\u202e reversed", r"\u202e"),
])
def test_unprintable_text_is_refused_by_validate_and_run(tmp_path, name, text, shown):
    path = variant_of_base(tmp_path, "title:", "title: " + text, name + ".yaml")
    refused(cli("validate", path), path, "title", "unprintable", shown)
    refused(cli("run", path), path, "title", "unprintable", shown)  # run refused it too, never crashed at print


def test_a_raw_control_character_is_refused_with_its_line(tmp_path):
    path = variant_of_base(tmp_path, "title:", "title: a\x07bell")
    refused(cli("validate", path), path, "", "U+0007", "line 6")


def test_a_long_text_or_field_name_is_refused(tmp_path):
    long_title = variant_of_base(tmp_path, "title:", "title: " + "a" * (MAX_TEXT_LENGTH + 1))
    line = refused(cli("validate", long_title), long_title, "title", "at most {}".format(MAX_TEXT_LENGTH))
    assert "({} characters)".format(MAX_TEXT_LENGTH + 1) in line
    long_name = write(tmp_path / "name.yaml", BASE + "k" * (MAX_KEY_LENGTH + 1) + ": 1\n")
    refused(cli("validate", long_name), long_name, "k" * 60 + "...", "at most {}".format(MAX_KEY_LENGTH))


@pytest.mark.parametrize("text, field, needle", [
    ('title: !!python/object/apply:os.system ["echo owned"]', "title", "!!python/object/apply:os.system"),
    ("title: !!binary aGVsbG8=", "title", "!!binary"),
    ("title: !!str plain", "title", "!!str"),
    ("title: !custom x", "title", "!custom"),
    ("title: !!set {a, b}", "title", "!!set"),
    ("title: 2024-01-01", "title", "a date"),
    ("title: <<", "title", "merge"),
])
def test_yaml_tags_and_special_values_are_refused(tmp_path, text, field, needle):
    path = variant_of_base(tmp_path, "title:", text)
    refused(cli("validate", path), path, field, needle)


@pytest.mark.parametrize("key, field", [("yes", "yes"), ("1", "1"), ("null", "null"), ("? [a, b]\n  ", "(a list)"),
                                        ("<<", "<<")])
def test_a_field_name_that_is_not_text_is_refused(tmp_path, key, field):
    path = write(tmp_path / "key.yaml", BASE + "robot_extra:\n  " + key + ": {a: 1}\n")
    refused(cli("validate", path), path, "robot_extra." + field, "must be text")


def test_messages_quote_values_cut_short(tmp_path):
    path = variant_of_base(tmp_path, "type: circle", "  type: " + "s" * MAX_TEXT_LENGTH)
    line = refused(cli("validate", path), path, "reference.type", "...", "({} characters)".format(MAX_TEXT_LENGTH))
    assert len(line) < 300
    # a value or a field name holding a newline cannot forge a line of the report
    forged = variant_of_base(tmp_path, "type: circle", '  type: "circle\\n{}: valid base_kinematic scenario"'.format(path),
                             "forged.yaml")
    result = cli("validate", forged)
    refused(result, forged, "reference.type", "\\n")
    assert [line for line in result.stderr.splitlines() if line.startswith(str(path))] == []
    named = write(tmp_path / "named.yaml", BASE + '"a\\nb": 1\n')
    refused(cli("validate", named), named, "a\\nb", "newline")
    data = yaml.safe_load(BASE)
    data["reference"]["type"] = list(range(MAX_VALUES - 500))
    error, seconds = timed(from_dict, data, "page")
    assert seconds < WORK_SECONDS and len(str(error)) < 300 and "a list of 4500 items" in str(error)


def test_a_mapping_whose_parts_are_shared_is_refused_quickly():
    # the Python form of an alias bomb: 10 levels of 10 references to one mapping (10**10 leaves)
    node = {"leaf": 1.0}
    for _ in range(10):
        node = {"k{}".format(i): node for i in range(10)}
    data = yaml.safe_load(BASE)
    data["robot"] = node
    error, seconds = timed(from_dict, data, "page")
    assert seconds < WORK_SECONDS and "more than {} values".format(MAX_VALUES) in str(error)
    assert len(str(error)) < 500


# --- from_dict: the page's path (JSON in the worker) ------------------------------------------------------

def test_from_dict_holds_the_same_limits():
    cases = [
        (["title"], "\ud800", "title", "unprintable"),
        (["title"], "a" * (MAX_TEXT_LENGTH + 1), "title", "at most"),
        (["robot", 1], 1.0, "robot.1", "must be text"),
        (["robot", "k" * (MAX_KEY_LENGTH + 1)], 1.0, "robot." + "k" * 60, "at most"),
        (["robot", "wheel_radius", "value"], 2 ** 60, "robot.wheel_radius.value", "2**53"),
        (["robot", "wheel_radius", "value"], object(), "robot.wheel_radius.value", "object value"),
    ]
    for where, value, field, needle in cases:
        data = yaml.safe_load(BASE)
        node = data
        for part in where[:-1]:
            node = node[part]
        node[where[-1]] = value
        error, seconds = timed(from_dict, data, "page")
        assert seconds < WORK_SECONDS
        assert any(p.path.startswith(field) and needle in p.format() for p in error.problems), (field, str(error))
    for overrides, needle in [({"title": "\udcff"}, "unprintable"), ({"x" * 300: 1.0}, "at most 200"),
                              ({"controller.gains.K1": 10 ** 30}, "2**53"), (["not", "a mapping"], "overrides")]:
        error, _ = timed(from_dict, yaml.safe_load(BASE), "page", overrides)
        assert needle in str(error), str(error)


def test_the_worker_answers_a_hostile_request_with_its_problems():
    data = yaml.safe_load(BASE)
    data["controller"]["gains"]["K1"]["value"] = float("nan")  # JSON from Python may carry NaN
    data["title"] = "\ud800"
    answer = json.loads(handle_request(json.dumps({"scenario": data})))
    assert answer["ok"] is False and answer["error"]["kind"] == "invalid", answer
    data["title"] = "fine"
    answer = json.loads(handle_request(json.dumps({"scenario": data})))
    assert answer["error"]["kind"] == "invalid"
    assert answer["error"]["problems"][0]["path"] == "controller.gains.K1"
    assert answer["error"]["problems"][0]["value"] == "nan"  # a text: NaN is not JSON


# --- the command line -------------------------------------------------------------------------------------

def test_set_values_get_the_same_checks():
    base = SCENARIOS / "base_circle.yaml"
    for option, field, needle in [
        (b"title=\xff\xfe", "title", "unprintable"),
        ("title=" + "t" * (MAX_TEXT_LENGTH + 1), "title", "at most"),
        ("{}=1".format("p" * (MAX_KEY_LENGTH + 1)), "--set", "at most {}".format(MAX_KEY_LENGTH)),
        ("controller.gains.K1=nan", "controller.gains.K1", "finite"),
        ("controller.gains.K1=1e999", "controller.gains.K1", "finite"),
        ("controller.gains.K1=" + "9" * 400, "controller.gains.K1", "finite"),
    ]:
        result = cli("run", base, "--set", option)
        refused(result, base, field, needle)


def test_run_refuses_an_invalid_file_with_the_lines_of_validate(tmp_path):
    text = BASE.replace("    K2: {value: 4.0", '    K1: {value: 9.0, source: assumed, why: "twice"}\n    K2: {value: 4.0')
    path = write(tmp_path / "twice.yaml", text.replace("type: circle", "type: [circle]"))
    validated, ran = cli("validate", path), cli("run", path)
    refused(ran, path, "controller.gains.K1", "twice")
    assert ran.stderr == validated.stderr and ran.returncode == validated.returncode == 2


def test_every_file_on_the_command_line_is_reported(tmp_path):
    broken = [
        write(tmp_path / "latin1.yaml", b"kind: base_kinematic\ntitle: caf\xe9\n"),
        tmp_path / "missing.yaml",
        write(tmp_path / "bomb.yaml", BILLION_LAUGHS),
        write(tmp_path / "twice.yaml", BASE + "title: again\n"),
        tmp_path,
    ]
    files = []
    for i, path in enumerate(REAL):  # the real ones, with a broken file after every fourth
        files.append(path)
        if i % 4 == 3 and broken:
            files.append(broken.pop())
    files += broken
    result = cli("validate", *files)
    assert result.returncode == 2 and result.seconds < CLI_SECONDS, result.stderr
    assert "internal error" not in result.stderr
    for path in files:
        reported = [line for line in (result.stdout + result.stderr).splitlines() if line.startswith(str(path) + ": ")]
        assert reported, path
        if path in REAL:
            assert reported == ["{}: valid {} scenario".format(path, load_file(path).kind)]
    good = cli("validate", *REAL)
    assert good.returncode == 0 and len(good.stdout.splitlines()) == len(REAL)


# --- the leaf-mutation property over every real scenario --------------------------------------------------

MUTATIONS = ("a string", -1, 0, 1e12, None)


def _leaves(node, path=()):
    if isinstance(node, dict):
        for key, value in node.items():
            for leaf in _leaves(value, path + (key,)):
                yield leaf
    else:
        yield path


def _mutated(data, path, value):
    data = copy.deepcopy(data)
    node = data
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    return data


def _names(error, leaf):
    """Whether a problem names the mutated leaf, or the quantity it is in (``K1`` for ``K1.value``)."""
    assert all(p.path for p in error.problems), [p.format() for p in error.problems]
    return any(leaf == p.path or leaf.startswith(p.path + ".") for p in error.problems)


def test_every_leaf_of_every_real_scenario_mutated_is_refused_naming_it_or_accepted():
    """Each leaf of each real scenario (variants resolved) replaced by a string, -1, 0, 1e12 and null: a
    refusal that names that field (the problems as text and as JSON for the page), or a valid scenario."""
    tried = accepted = 0
    for path in REAL:
        data = read_yaml(path)
        for leaf in _leaves(data):
            dotted = ".".join(leaf)
            for value in MUTATIONS:
                tried += 1
                try:
                    from_dict(_mutated(data, leaf, value), str(path))
                    accepted += 1
                except ScenarioError as error:
                    assert _names(error, dotted), (path.name, dotted, value, str(error))
                    assert str(error).startswith(str(path) + ": ")
                    json.dumps([p.as_dict() for p in error.problems], allow_nan=False)
    assert tried > 9000 and accepted < tried / 5, (tried, accepted)


def test_leaf_mutations_through_the_command_line_exit_2_never_1(tmp_path):
    """A deterministic sample (every 40th mutation of the files themselves, variants' own fields included),
    written out and validated in one call: each file is reported, no internal error, exit 2."""
    for path in REAL:  # the variants' parents sit next to them
        write(tmp_path / path.name, path.read_bytes())
    files, count = [], 0
    for path in REAL:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        for leaf in _leaves(data):
            for value in MUTATIONS:
                count += 1
                if count % 40:
                    continue
                out = tmp_path / "m{:04d}_{}".format(count, path.name)
                out.write_text(yaml.safe_dump(_mutated(data, leaf, value)), encoding="utf-8")
                files.append(out)
    result = cli("validate", *files)
    assert result.returncode == 2 and "internal error" not in result.stderr and "Traceback" not in result.stderr
    assert result.seconds < 30, result.seconds
    output = (result.stdout + result.stderr).splitlines()
    for out in files:  # a problem in a file it extends is reported as "PARENT (extended by FILE): ..."
        assert any(line.startswith(str(out) + ": ") or " (extended by {}): ".format(out) in line for line in output), out
