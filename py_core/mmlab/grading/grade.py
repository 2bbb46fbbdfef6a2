"""Grading submission files in CI: one submission, or a folder of them (CPython on Linux only).

``python -m mmlab grade EXERCISE SUBMISSION.py [--hidden DIR] [--json results.json]`` and
``python -m mmlab grade-all SUBMISSIONS_DIR [--hidden DIR] --json results.json``.  The layout
grade-all reads is one folder per student, one file per exercise, named after it::

    SUBMISSIONS_DIR/
        alice/track_rates.py
        alice/arm_kinematics.py
        bob/track_rates.py

Files whose name is not an exercise are listed as ignored, and so are links (a link could point
at another student's file); a student folder without a file for some exercise is simply not
graded on it.

A results record is complete only at the end; before each check (``grade``) or after each
submission (``grade-all``) the record so far is handed to ``on_update``, which the command line
writes to the results file, so that a grader killed at any moment leaves a valid file that says
how far it got.
"""
from __future__ import annotations

import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor

from . import isolation
from .exercise import list_exercises, load_exercise
from .runner import OUTPUT_FORMAT, CheckResult, results_json, run_checks, summary_line
from .sandbox import GraderStopped, Limits, SandboxedStudent

NOT_RUN = "not graded: {}"


def describe_sandbox(confinement, student):
    """(one line for the feedback, a record of every layer) of the sandbox a submission ran in."""
    layers = dict(student.layers or {})
    record = {"mode": confinement.mode}
    if confinement.namespaces:
        record["namespaces"] = "bubblewrap: user, mount, pid, network, ipc, uts, cgroup"
    else:
        record["namespaces"] = "off (--sandbox filters): the child shares the grader's process list and network"
        record["user"] = "nobody" if student._dropped else "the grader's own user, without capabilities"
    record.update(layers)
    expected = {"landlock": ("ABI ",), "seccomp": ("on",), "capabilities": ("dropped",), "parent_death": ("on",)}
    weak = [name for name, good in sorted(expected.items()) if name in layers and not layers[name].startswith(good)]
    parts = ["sandbox: {}".format(confinement.mode)]
    parts += ["{} {}".format(name, layers[name]) for name in ("landlock", "seccomp") if name in layers]
    line = "; ".join(parts)
    if not confinement.namespaces or weak:
        line = "WARNING: weaker sandbox than the default ({}). {}".format(
            ", ".join((["no namespaces"] if not confinement.namespaces else []) +
                      ["{} {}".format(w, layers[w]) for w in weak]), line)
    return line, record


def _not_run(check, reason):
    return CheckResult(check, False, NOT_RUN.format(reason), 0.0, "not_run")


def grade_file(exercise, submission_path, limits=None, confinement=None, on_update=None):
    """Gradescope results for one submission file of ``exercise`` (an Exercise).

    on_update(record): called with the record so far before each check and once at the end.  A
    stop (a signal to the grader) ends grading: the record says so, and lists the checks not run.
    """
    limits = limits or Limits()
    confinement = confinement or isolation.Confinement()
    started = time.perf_counter()
    checks = exercise.all_checks()
    student = SandboxedStudent(submission_path, limits, confinement)
    results = []

    def record_of(results, complete, note=None):
        pending = checks[len(results):]
        reason = note or "the grader stopped before this check (the results file was written while it ran)"
        shown = list(results) + [_not_run(check, reason) for check in pending]
        output = "{}: {}".format(exercise.title, summary_line(shown))
        if not complete:
            output = "INCOMPLETE: {}\n{}".format(note or "grading was still running when this was written", output)
        refused = student._load_problem()
        if refused is not None:
            output += "\n\n" + str(refused)
        printed = student._output_of(None)
        if printed:
            output += "\n\nYour code printed while it loaded:\n" + printed
        line, sandbox = describe_sandbox(confinement, student)
        output += "\n\n(" + line + ")"
        record = results_json(shown, time.perf_counter() - started, output, student._load_problem())
        record.update({"exercise": exercise.name, "complete": complete, "sandbox": sandbox})
        return record

    def progress(index, total, name, so_far):
        if on_update is not None:
            on_update(record_of(so_far, False))

    try:
        run_checks(checks, student, progress, results)
    except GraderStopped as stop:
        record = record_of(results, False, "the grader was stopped ({}) during check {} of {}".format(
            stop.args[0] if stop.args else "a signal", len(results) + 1, len(checks)))
        if on_update is not None:
            on_update(record)
        return record
    record = record_of(results, True)
    if on_update is not None:
        on_update(record)
    return record


def find_submissions(submissions_dir, names):
    """(work, ignored): ``(student, exercise, path)`` for every STUDENT/EXERCISE.py, and what was left out."""
    work, ignored = [], []
    for student in sorted(os.listdir(submissions_dir)):
        folder = os.path.join(submissions_dir, student)
        if os.path.islink(folder):
            ignored.append(student + " (a link)")
            continue
        if not os.path.isdir(folder):
            ignored.append(student)
            continue
        for file_name in sorted(os.listdir(folder)):
            stem, extension = os.path.splitext(file_name)
            path = os.path.join(folder, file_name)
            if extension != ".py" or stem not in names:
                ignored.append(os.path.join(student, file_name))
            elif os.path.islink(path):
                ignored.append(os.path.join(student, file_name) + " (a link)")
            else:
                work.append((student, stem, path))
    return work, ignored


def grade_folder(submissions_dir, root=None, hidden_dir=None, limits=None, progress=None, jobs=1, confinement=None,
                 on_update=None):
    """Grade every ``STUDENT/EXERCISE.py`` under ``submissions_dir``; the combined record.

    jobs: submissions graded at once (each in its own child process; the verdicts stay here);
    progress(done, total, record) after each submission; on_update(combined so far) too.
    """
    started = time.perf_counter()
    if not os.path.isdir(submissions_dir):
        raise ValueError("{}: not a folder (grade-all reads SUBMISSIONS_DIR/STUDENT/EXERCISE.py)".format(
            submissions_dir))
    if int(jobs) < 1:
        raise ValueError("jobs: at least 1, got {}".format(jobs))
    names = list_exercises(root)
    work, ignored = find_submissions(submissions_dir, names)
    exercises = {name: load_exercise(name, root, hidden_dir) for name in sorted(set(w[1] for w in work))}
    limits = limits or Limits()
    confinement = confinement or isolation.Confinement()
    if confinement.namespaces:  # probed once, before any thread starts; SandboxUnavailable if it fails
        reason = isolation.namespace_support()
        if reason:
            raise isolation.SandboxUnavailable(reason)
    else:
        isolation.can_become_nobody()
    lock = threading.Lock()
    done = {}

    def combined(complete):
        submissions = [done[i] for i in sorted(done)]
        students = {}
        for record in submissions:
            total = students.setdefault(record["student"], {"score": 0.0, "max_score": 0.0, "exercises": 0})
            total["score"] += record["score"]
            total["max_score"] += record["max_score"]
            total["exercises"] += 1
        not_graded = [os.path.relpath(work[i][2], submissions_dir) for i in range(len(work)) if i not in done]
        return {"submissions": submissions, "students": students, "ignored": ignored, "not_graded": not_graded,
                "complete": complete and not not_graded, "output_format": OUTPUT_FORMAT,
                "execution_time": round(time.perf_counter() - started, 3)}

    def grade_one(index):
        if isolation.STOP.is_set():
            return
        student, name, path = work[index]
        record = grade_file(exercises[name], path, limits, confinement)
        record.update({"student": student, "file": os.path.relpath(path, submissions_dir)})
        with lock:
            done[index] = record
            if progress is not None:
                progress(len(done), len(work), record)
            if on_update is not None:
                on_update(combined(False))

    if on_update is not None:
        on_update(combined(False))
    if int(jobs) == 1:
        for index in range(len(work)):
            grade_one(index)
    else:
        with ThreadPoolExecutor(max_workers=int(jobs)) as pool:
            list(pool.map(grade_one, range(len(work))))
    result = combined(not isolation.STOP.is_set())
    if on_update is not None:
        on_update(result)
    return result
