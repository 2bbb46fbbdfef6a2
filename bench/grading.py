"""Wall time of grading in CPython: one submission of each exercise, and grade-all over 100.

    .venv/bin/python bench/grading.py [--repeat 3] [--submissions 100] [--modes namespaces,filters]

Per exercise: the median time to grade its reference solution in each sandbox mode (the child's
start inside bubblewrap's namespaces or with the kernel filters only, NumPy's import, every
check) and in-process (LocalStudent, what the page's worker does, but under CPython).  Then
``python -m mmlab grade-all`` over a folder of N submissions, the reference solutions and
starters of the exercises in turn, one file per student, with one job and with one per CPU.
"""
import argparse
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from statistics import median

from mmlab.grading import LocalStudent, load_exercise, run_checks
from mmlab.grading.exercise import list_exercises
from mmlab.grading.grade import grade_file
from mmlab.grading.isolation import Confinement
from timing import samples


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--submissions", type=int, default=100)
    parser.add_argument("--modes", default="namespaces,filters", help="sandbox modes to time, comma-separated")
    args = parser.parse_args()
    modes = [m for m in args.modes.split(",") if m]
    print("CPython {} on {} ({} cores)".format(platform.python_version(), platform.machine(), os.cpu_count()))
    names = list_exercises()
    for name in names:
        exercise = load_exercise(name)
        with open(exercise.solution_path, encoding="utf-8") as handle:
            source = handle.read()
        times = ["{} {:6.3f} s".format(mode, median(samples(
            lambda: grade_file(exercise, exercise.solution_path, confinement=Confinement(mode)), args.repeat)))
            for mode in modes]
        local = samples(lambda: run_checks(exercise.checks, LocalStudent(source)), args.repeat)
        print("  {:<22} {}   in-process {:6.3f} s   ({} checks, median of {})".format(
            name, "   ".join(times), median(local), len(exercise.checks), args.repeat))
    folder = tempfile.mkdtemp(prefix="mmlab-bench-grade-")
    try:
        for index in range(args.submissions):
            exercise = load_exercise(names[index % len(names)])
            student = os.path.join(folder, "student{:03d}".format(index))
            os.mkdir(student)
            source = exercise.solution_path if index % 2 == 0 else os.path.join(exercise.folder, "starter.py")
            shutil.copyfile(source, os.path.join(student, exercise.name + ".py"))
        for mode in modes:
            for jobs in (1, os.cpu_count() or 1):
                started = time.perf_counter()
                done = subprocess.run([sys.executable, "-m", "mmlab", "grade-all", folder, "--jobs", str(jobs),
                                       "--sandbox", mode, "--json", os.path.join(folder, "results.json")],
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
                elapsed = time.perf_counter() - started
                if done.returncode != 0:
                    sys.exit("grade-all failed: " + done.stderr)
                print("grade-all --sandbox {} --jobs {} over {} submissions (solutions and starters of {} exercises): "
                      "{:.1f} s, {:.2f} s each".format(mode, jobs, args.submissions, len(names), elapsed,
                                                       elapsed / args.submissions))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
