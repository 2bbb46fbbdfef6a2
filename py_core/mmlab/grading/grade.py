"""Grading submission files in CI: one submission, or a folder of them (CPython only).

``python -m mmlab grade EXERCISE SUBMISSION.py [--hidden DIR] [--json results.json]`` and
``python -m mmlab grade-all SUBMISSIONS_DIR [--hidden DIR] --json results.json``.  The layout
grade-all reads is one folder per student, one file per exercise, named after it::

    SUBMISSIONS_DIR/
        alice/track_rates.py
        alice/arm_kinematics.py
        bob/track_rates.py

Files whose name is not an exercise are listed as ignored; a student folder without a file
for some exercise is simply not graded on it.
"""
from __future__ import annotations

import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor

from .exercise import list_exercises, load_exercise
from .runner import results_json, run_checks, summary_line
from .sandbox import Limits, SandboxedStudent, privileges_dropped


def grade_file(exercise, submission_path, limits=None, deny_read=()):
    """Gradescope results for one submission file of ``exercise`` (an Exercise)."""
    limits = limits or Limits()
    started = time.perf_counter()
    student = SandboxedStudent(submission_path, limits, deny_read=list(deny_read) + [exercise.folder])
    results = run_checks(exercise.all_checks(), student)
    output = "{}: {}".format(exercise.title, summary_line(results))
    printed = student.output().strip()
    if printed:
        output += "\n\nYour code printed:\n" + printed
    notes = []
    if not privileges_dropped(limits):
        notes.append("submissions ran as the grader's own user")
    if student.kernel_filter is not None:
        notes.append("the kernel filter on process creation was off ({})".format(student.kernel_filter))
    if notes:
        output += "\n\n(note: {})".format("; ".join(notes))
    record = results_json(results, time.perf_counter() - started, output)
    record["exercise"] = exercise.name
    return record


def grade_folder(submissions_dir, root=None, hidden_dir=None, limits=None, progress=None, jobs=1):
    """Grade every ``STUDENT/EXERCISE.py`` under ``submissions_dir``; the combined record.

    jobs: submissions graded at once (each in its own child process; the verdicts stay here).
    """
    started = time.perf_counter()
    if not os.path.isdir(submissions_dir):
        raise ValueError("{}: not a folder (grade-all reads SUBMISSIONS_DIR/STUDENT/EXERCISE.py)".format(
            submissions_dir))
    if int(jobs) < 1:
        raise ValueError("jobs: at least 1, got {}".format(jobs))
    names = list_exercises(root)
    work, ignored = [], []
    for student in sorted(os.listdir(submissions_dir)):
        folder = os.path.join(submissions_dir, student)
        if not os.path.isdir(folder):
            ignored.append(student)
            continue
        for file_name in sorted(os.listdir(folder)):
            stem, extension = os.path.splitext(file_name)
            if extension != ".py" or stem not in names:
                ignored.append(os.path.join(student, file_name))
                continue
            work.append((student, stem, os.path.join(folder, file_name)))
    exercises = {name: load_exercise(name, root, hidden_dir) for name in sorted(set(w[1] for w in work))}
    limits = limits or Limits()
    privileges_dropped(limits)  # probed once, before any thread starts
    deny = [os.path.abspath(submissions_dir)] + ([os.path.abspath(hidden_dir)] if hidden_dir else [])
    lock = threading.Lock()
    done = [0]

    def grade_one(job):
        student, name, path = job
        record = grade_file(exercises[name], path, limits, deny)
        record.update({"student": student, "file": os.path.relpath(path, submissions_dir)})
        with lock:
            done[0] += 1
            if progress is not None:
                progress(done[0], len(work), record)
        return record

    if int(jobs) == 1:
        submissions = [grade_one(job) for job in work]
    else:
        with ThreadPoolExecutor(max_workers=int(jobs)) as pool:
            submissions = list(pool.map(grade_one, work))  # in the order of `work`, whatever finishes first
    students = {}
    for record in submissions:
        total = students.setdefault(record["student"], {"score": 0.0, "max_score": 0.0, "exercises": 0})
        total["score"] += record["score"]
        total["max_score"] += record["max_score"]
        total["exercises"] += 1
    return {"submissions": submissions, "students": students, "ignored": ignored,
            "execution_time": round(time.perf_counter() - started, 3)}
