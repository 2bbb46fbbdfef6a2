"""The grader: reference solutions score full marks and starters zero, in-process and sandboxed;
hostile submissions get no undeserved points and never hang or break the grader; the CLI writes
Gradescope's results.json and exits 0 whenever grading completed."""
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from mmlab.grading import LocalStudent, load_exercise, run_checks
from mmlab.grading.checks import CheckFailed, central_differences, expect_close
from mmlab.grading.exercise import default_root, list_exercises
from mmlab.grading.grade import grade_file
from mmlab.grading.page import check_request
from mmlab.grading.protocol import Unreadable, encode, round_trip
from mmlab.grading.sandbox import Limits

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
HOSTILE = os.path.join(HERE, "hostile")
TINY = os.path.join(HERE, "fixtures", "grading", "tiny")
EXERCISES = list_exercises()
QUICK = Limits(load_time=5.0)


def _read(path):
    with open(path, encoding="utf-8") as handle:
        return handle.read()


# --- plain data across the boundary

def test_round_trip_keeps_values_and_turns_tuples_into_lists():
    value = {"a": (1.0, 2), "b": np.arange(6.0).reshape(2, 3), "c": [True, None, "x"], "d": np.float64(0.5)}
    back = round_trip(value)
    assert back["a"] == [1.0, 2]
    assert isinstance(back["b"], np.ndarray) and back["b"].shape == (2, 3) and np.array_equal(back["b"], value["b"])
    assert back["c"] == [True, None, "x"] and back["d"] == 0.5
    assert np.isnan(round_trip(float("nan")))


@pytest.mark.parametrize("value", [lambda: 0, object(), {1: 2}, np.array([1j]), {"__ndarray__": [1]}])
def test_objects_that_are_not_data_are_refused_with_what_was_found(value):
    with pytest.raises(Unreadable) as error:
        encode(value)
    assert str(error.value)


def test_expect_close_names_the_call_the_expected_and_the_returned_values():
    with pytest.raises(CheckFailed) as error:
        expect_close([1.0, 2.5], [1.0, 2.0], "f(1, 2)")
    text = str(error.value)
    assert "f(1, 2)" in text and "2.5" in text and "expected" in text and "index 1" in text
    with pytest.raises(CheckFailed) as error:
        expect_close([1.0], [1.0, 2.0], "g()")
    assert "shape" in str(error.value)


def test_central_differences_give_the_jacobian_of_the_students_function():
    student = LocalStudent("import math\n\ndef f(x, a):\n    return [a * x[0] * x[1], math.sin(x[1])]\n")
    jacobian = central_differences(student.f, "f", [0.5, 0.3], 1e-6, 2.0)
    assert np.allclose(jacobian, [[2.0 * 0.3, 2.0 * 0.5], [0.0, np.cos(0.3)]], atol=1e-9)
    bad = LocalStudent("def f(x, a):\n    return [0.0] * (2 if x[0] > 0.5 else 3)\n")
    with pytest.raises(CheckFailed) as error:
        central_differences(bad.f, "f", [0.5, 0.3], 1e-6, 2.0)
    assert "shape" in str(error.value) and "f([0.499999" in str(error.value)


# --- every exercise: the solution full marks, the starter zero, both ways

def test_the_lab_has_its_exercises():
    assert "track_rates" in EXERCISES
    assert os.path.normpath(default_root()) == os.path.join(REPO, "exercises")


@pytest.mark.parametrize("name", EXERCISES)
def test_solution_scores_full_marks_in_process(name):
    exercise = load_exercise(name)
    results = run_checks(exercise.checks, LocalStudent(_read(exercise.solution_path)))
    failed = [(r.name, r.message) for r in results if not r.passed]
    assert not failed


@pytest.mark.parametrize("name", EXERCISES)
def test_starter_scores_zero_with_one_clear_message_per_check(name):
    exercise = load_exercise(name)
    results = run_checks(exercise.checks, LocalStudent(exercise.starter))
    assert sum(r.score for r in results) == 0
    for r in results:
        assert r.kind == "not_written", (r.name, r.message)
        assert "NotImplementedError" in r.message and r.hint


@pytest.mark.parametrize("name", EXERCISES)
def test_sandboxed_grading_agrees_full_marks_and_zero(name):
    exercise = load_exercise(name)
    solution = grade_file(exercise, exercise.solution_path, QUICK)
    assert solution["score"] == solution["max_score"] > 0, [t["output"] for t in solution["tests"]]
    starter = grade_file(exercise, os.path.join(exercise.folder, "starter.py"), QUICK)
    assert starter["score"] == 0 and len(starter["tests"]) == len(exercise.checks)
    assert all("NotImplementedError" in t["output"] for t in starter["tests"])


@pytest.mark.parametrize("name", EXERCISES)
def test_solutions_do_not_lean_on_mmlab(name):
    """The sandbox refuses `import mmlab`; a reference solution that needed it could not score."""
    assert "mmlab" not in _read(load_exercise(name).solution_path)


def test_a_wrong_answer_loses_the_points_of_the_checks_it_breaks():
    exercise = load_exercise("track_rates")
    wrong = _read(exercise.solution_path).replace("half = 0.5 * track_width", "half = track_width")
    results = run_checks(exercise.checks, LocalStudent(wrong))
    by_name = {r.name: r for r in results}
    assert not by_name["track_rates: the inverse map on 40 random velocities"].passed
    assert "track_rates(" in by_name["track_rates: the inverse map on 40 random velocities"].message
    assert sum(r.score for r in results) == 8.0


# --- the sandboxed child (hostile submissions: test_sandbox.py)

def test_an_endless_loop_in_one_function_costs_only_its_checks(tmp_path):
    path = tmp_path / "partial.py"
    path.write_text("def square(x):\n    return x * x\n\n\ndef norm(vector):\n    while True:\n        pass\n")
    started = time.monotonic()
    record = grade_file(load_exercise(TINY), str(path), QUICK)
    assert time.monotonic() - started < 4.0
    assert record["score"] == 1.0 and record["max_score"] == 3.0
    assert "time limit of 1 s" in record["tests"][1]["output"]


def test_what_the_submission_prints_is_kept_in_the_output(tmp_path):
    path = tmp_path / "chatty.py"
    path.write_text(_read(os.path.join(TINY, "solution.py")) + "\nprint('hello from the submission')\n")
    record = grade_file(load_exercise(TINY), str(path), QUICK)
    assert record["score"] == 3.0
    assert "  | hello from the submission" in record["output"]


def test_the_page_entry_grades_the_editor_text_as_data():
    exercise = load_exercise("track_rates")
    reply = json.loads(check_request(json.dumps({"exercise": "track_rates", "checks_source": exercise.checks_source,
                                                 "code": _read(exercise.solution_path)})))
    assert reply["ok"] and reply["results"]["score"] == reply["results"]["max_score"] == 10
    reply = json.loads(check_request(json.dumps({"exercise": "track_rates", "checks_source": exercise.checks_source,
                                                 "code": "def body_velocity(:\n"})))
    assert reply["ok"] and reply["results"]["score"] == 0
    assert "syntax error at line 1" in reply["results"]["load_error"]["message"]


# --- the command line

def _mmlab(*args, timeout=240):
    return subprocess.run([sys.executable, "-m", "mmlab"] + list(args), capture_output=True, text=True,
                          timeout=timeout, cwd=REPO)


def test_grade_writes_gradescope_results_and_exits_zero_whatever_the_score(tmp_path):
    out = tmp_path / "results.json"
    done = _mmlab("grade", "track_rates", "exercises/track_rates/starter.py", "--json", str(out))
    assert done.returncode == 0, done.stderr
    record = json.loads(out.read_text())
    assert record["score"] == 0 and record["max_score"] == 10
    for test in record["tests"]:
        assert set(test) >= {"name", "score", "max_score", "output", "visibility"}
        assert test["visibility"] == "visible"


def test_grade_refuses_what_it_cannot_grade_with_a_message(tmp_path):
    done = _mmlab("grade", "no_such_exercise", "x.py")
    assert done.returncode == 2 and "no exercise 'no_such_exercise'" in done.stderr and "track_rates" in done.stderr
    done = _mmlab("grade", "track_rates", str(tmp_path / "missing.py"))
    assert done.returncode == 1 and "no such submission file" in done.stderr


def test_hidden_checks_count_in_ci_and_are_marked_hidden(tmp_path):
    hidden = tmp_path / "hidden" / "tiny"
    hidden.mkdir(parents=True)
    (hidden / "checks.py").write_text(
        "from mmlab.grading import check, expect_close\n\n\n"
        "@check('square of a large number', points=4, time_limit=1.0)\n"
        "def large(student):\n    expect_close(student.square(1e6), 1e12, 'square(1e6)')\n")
    exercise = load_exercise(TINY, hidden_dir=str(tmp_path / "hidden"))
    record = grade_file(exercise, os.path.join(TINY, "solution.py"), QUICK)
    assert record["score"] == record["max_score"] == 7.0
    assert record["tests"][-1]["visibility"] == "hidden"
    assert load_exercise(TINY).page_data()["checks"] == [
        {"name": c.name, "points": c.points, "time_limit": c.time_limit} for c in load_exercise(TINY).checks]


def test_grade_all_reads_student_folders_and_reports_each_submission(tmp_path):
    submissions = tmp_path / "submissions"
    for student, source in (("alice", "solution.py"), ("bob", "starter.py")):
        (submissions / student).mkdir(parents=True)
        (submissions / student / "track_rates.py").write_text(_read(os.path.join(REPO, "exercises", "track_rates",
                                                                                 source)))
    (submissions / "carol").mkdir()
    (submissions / "carol" / "track_rates.py").write_text(_read(os.path.join(HOSTILE, "read_solution.py"))
                                                          .replace("__REPO__", REPO))
    (submissions / "carol" / "notes.txt").write_text("not a submission")
    out = tmp_path / "all.json"
    done = _mmlab("grade-all", str(submissions), "--json", str(out))
    assert done.returncode == 0, done.stderr
    combined = json.loads(out.read_text())
    scores = {(s["student"], s["exercise"]): s["score"] for s in combined["submissions"]}
    assert scores == {("alice", "track_rates"): 10.0, ("bob", "track_rates"): 0.0, ("carol", "track_rates"): 0.0}
    assert combined["ignored"] == [os.path.join("carol", "notes.txt")]
    assert "[3/3]" in done.stderr  # progress, one line per submission
