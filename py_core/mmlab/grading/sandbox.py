"""The student's functions in a child process with limits: how CI grades (CPython only).

The child (:mod:`mmlab.grading._child`) loads the submission and answers one call at a time
with plain data; this process computes the inputs, the expected answers and the verdicts, so
nothing the submission does can change the reference or the score.  The child runs:

- in its own session, so a time-out kills it and anything it started;
- with a wall-time limit per check (the check's ``time_limit``) and one for loading the file;
- under ``RLIMIT_AS`` (memory), ``RLIMIT_CPU``, ``RLIMIT_FSIZE`` (what it prints goes to a file,
  so a flood of output ends the child instead of filling the disk) and no core dumps;
- as the unprivileged user ``nobody`` when the grader runs as root (it then cannot delete or
  change the lab's files, whatever the audit hook misses);
- with an import blocker and an audit hook against reading the lab's sources, the solutions and
  other submissions, writing outside its scratch folder, and starting processes;
- under a seccomp filter (Linux x86_64 and aarch64) that refuses, in the kernel, what Python code can
  do past the audit hook: creating processes (fork, exec, clone without CLONE_THREAD), tracing,
  other processes' memory and signals to them.

A child that crashes, exits or times out fails the current check and is restarted for the next.
Process creation and these limits are CPython/Linux facts: the page never imports this module.
"""
from __future__ import annotations

import atexit
import errno
import json
import os
import resource
import select
import shutil
import signal
import struct
import subprocess
import sys
import sysconfig
import tempfile
import time

import numpy as np

from .checks import StudentError
from .protocol import Unreadable, decode, encode
from .student import Student

GRADING_DIR = os.path.dirname(os.path.abspath(__file__))
CHILD = os.path.join(GRADING_DIR, "_child.py")
LAB_ROOT = os.path.normpath(os.path.join(GRADING_DIR, "..", "..", ".."))  # the repository (py_core's parent)
MMLAB_DIR = os.path.normpath(os.path.join(GRADING_DIR, ".."))
NOBODY = 65534


class Limits(object):
    """What a submission may use: load time [s], memory [MiB], output [bytes], answer size [bytes]."""

    def __init__(self, load_time=10.0, memory_mb=1024, output_bytes=1 << 20, answer_bytes=64 << 20,
                 drop_privileges=True):
        self.load_time, self.memory_mb = float(load_time), int(memory_mb)
        self.output_bytes, self.answer_bytes = int(output_bytes), int(answer_bytes)
        self.drop_privileges = bool(drop_privileges)


def _can_drop_privileges():
    if os.geteuid() != 0:
        return False
    try:
        probe = subprocess.run([sys.executable, "-I", "-c", "import numpy"], preexec_fn=_become_nobody,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)
    except (OSError, subprocess.SubprocessError):  # e.g. the interpreter lives in a folder nobody cannot enter
        return False
    return probe.returncode == 0


def _become_nobody():
    os.setgroups([])
    os.setgid(NOBODY)
    os.setuid(NOBODY)


_PRIVILEGE_PROBE = {}
_GRADER_ROOT = []


def _grader_root():
    """This process's folder for the submissions it grades (removed at exit)."""
    if not _GRADER_ROOT:
        root = tempfile.mkdtemp(prefix="mmlab-grader-")
        os.chmod(root, 0o755)  # the child may run as nobody and must reach its scratch folder
        _GRADER_ROOT.append(root)
        atexit.register(shutil.rmtree, root, True)
    return _GRADER_ROOT[0]


def privileges_dropped(limits):
    """Whether children run as nobody (root only, and only if Python and NumPy are readable to nobody)."""
    if not limits.drop_privileges:
        return False
    if "ok" not in _PRIVILEGE_PROBE:
        _PRIVILEGE_PROBE["ok"] = _can_drop_privileges()
    return _PRIVILEGE_PROBE["ok"]


def _allowed_reads():
    paths = {sysconfig.get_paths()[key] for key in ("stdlib", "platstdlib")}
    numpy_dir = os.path.dirname(os.path.abspath(np.__file__))
    paths.add(numpy_dir)
    libs = numpy_dir + ".libs"
    if os.path.isdir(libs):
        paths.add(libs)
    return sorted(paths)


def _describe_end(status, limits):
    if status is None:
        return "your code stopped answering"
    if status < 0:
        number = -status
        if number == signal.SIGXFSZ:
            return "your code printed more than the {} KiB of output allowed".format(limits.output_bytes // 1024)
        if number == signal.SIGXCPU:
            return "your code used more CPU time than allowed"
        if number == signal.SIGKILL:
            return "your code was killed (SIGKILL; often: memory over the {} MiB limit)".format(limits.memory_mb)
        return "your code was stopped by signal {}".format(signal.Signals(number).name)
    return "your code ended the grading process (exit code {})".format(status)


class SandboxedStudent(Student):
    """A submission file run in a child process; see the module docstring.

    deny_read: more folders the submission may not read (the submissions folder, the hidden checks).
    """

    def __init__(self, submission_path, limits=None, deny_read=()):
        self._limits = limits or Limits()
        self._submission_path = os.path.abspath(submission_path)
        self._deny_read = [LAB_ROOT, MMLAB_DIR] + [os.path.abspath(p) for p in deny_read]
        self._work = tempfile.mkdtemp(prefix="submission-", dir=_grader_root())
        self._scratch = os.path.join(self._work, "scratch")
        os.mkdir(self._scratch)
        # the grader's folder holds every submission being graded (grade-all --jobs), their copies and
        # outputs: the child may read and write only its own scratch folder inside it
        self._deny_read.append(_grader_root())
        self._process = None
        self._load_error = None
        self._deadline = None
        self._check_limit = None
        self._next_id = 1
        self._dropped = privileges_dropped(self._limits)
        self.starts = 0
        self.kernel_filter = None  # None: on (or not started yet); else why the kernel filter is off
        self._outputs = []
        self._printed = None

    # --- the child process
    def _preexec(self, cpu_seconds):
        limits = self._limits
        memory = limits.memory_mb << 20
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 1))
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.output_bytes, limits.output_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if self._dropped:
            _become_nobody()
            resource.setrlimit(resource.RLIMIT_NPROC, (0, 0))

    def _start(self):
        """Start a child and load the submission; StudentError(load) when the file does not load."""
        self._stop()
        self.starts += 1
        copy = os.path.join(self._work, "submission.py")
        shutil.copyfile(self._submission_path, copy)
        os.chmod(copy, 0o644)
        if self._dropped:
            os.chmod(self._work, 0o755)
            os.chown(self._scratch, NOBODY, NOBODY)
        output_path = os.path.join(self._work, "output-{}.txt".format(self.starts))
        self._output_path = output_path
        self._outputs.append(output_path)
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        config = {"in_fd": to_child_r, "out_fd": from_child_w, "grading_dir": GRADING_DIR, "submission": copy,
                  "write_dir": self._scratch, "deny_read": self._deny_read, "allow_read": _allowed_reads(),
                  "blocked_modules": ["mmlab", "mmlab_grading", "checks", "solution"]}
        env = {"PATH": "/usr/bin:/bin", "HOME": self._scratch, "LANG": "C.UTF-8", "PYTHONHASHSEED": "0",
               "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
        cpu = int(max(self._limits.load_time, 1.0) + 600)
        with open(output_path, "wb") as output:
            self._process = subprocess.Popen(
                [sys.executable, "-I", "-B", "-u", CHILD, json.dumps(config)], stdin=subprocess.DEVNULL, stdout=output,
                stderr=subprocess.STDOUT, pass_fds=(to_child_r, from_child_w), env=env, cwd=self._scratch,
                start_new_session=True, preexec_fn=lambda: self._preexec(cpu))
        os.close(to_child_r)
        os.close(from_child_w)
        self._to_child, self._from_child = to_child_w, from_child_r
        os.set_blocking(self._to_child, False)
        os.set_blocking(self._from_child, False)
        started = time.monotonic()
        try:
            answer = self._receive(started + self._limits.load_time, "loading your file")
        except StudentError as error:
            self._load_error = StudentError("load", str(error))
            raise self._load_error
        self.kernel_filter = answer.get("kernel_filter", "not reported")
        if not answer.get("loaded"):
            self._stop()
            self._load_error = StudentError("load", str(answer.get("message", "your file could not be loaded")))
            raise self._load_error

    def _stop(self):
        process, self._process = self._process, None
        if process is None:
            return
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
        if process.poll() is None:
            try:
                os.killpg(process.pid, signal.SIGKILL)
            except OSError:
                pass
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass

    def _output_tail(self, limit=800):
        try:
            with open(self._output_path, "rb") as handle:
                handle.seek(0, os.SEEK_END)
                size = handle.tell()
                handle.seek(max(0, size - limit))
                text = handle.read().decode("utf-8", "replace").strip()
        except OSError:
            return ""
        return text

    def _ended(self, what):
        """StudentError for a child that is gone (crashed, exited, killed by a limit)."""
        process = self._process
        status = None
        if process is not None:
            try:
                status = process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                status = None
        message = "{} while {}".format(_describe_end(status, self._limits), what)
        tail = self._output_tail()
        if tail and status != -signal.SIGXFSZ:
            message += "\nlast output:\n" + tail
        self._stop()
        return StudentError("crashed", message)

    # --- framing, with deadlines
    def _read_exact(self, size, deadline, what):
        chunks, remaining = [], size
        while remaining > 0:
            left = deadline - time.monotonic()
            if left <= 0:
                raise self._timeout(what)
            ready, _, _ = select.select([self._from_child], [], [], left)
            if not ready:
                raise self._timeout(what)
            try:
                chunk = os.read(self._from_child, min(remaining, 1 << 20))
            except OSError as error:
                if error.errno == errno.EAGAIN:
                    continue
                raise self._ended(what)
            if not chunk:
                raise self._ended(what)
            chunks.append(chunk)
            remaining -= len(chunk)
        return b"".join(chunks)

    def _receive(self, deadline, what):
        (size,) = struct.unpack(">Q", self._read_exact(8, deadline, what))
        if size > self._limits.answer_bytes:
            self._stop()
            raise StudentError("unreadable", "your code's answer while {} was over {} MiB".format(
                what, self._limits.answer_bytes >> 20))
        body = self._read_exact(size, deadline, what)
        try:
            return json.loads(body.decode("utf-8"))
        except ValueError:
            self._stop()
            raise StudentError("unreadable", "the grader received something that is not an answer while {}"
                               .format(what))

    def _send(self, data, deadline, what):
        body = json.dumps(data, allow_nan=True).encode("utf-8")
        message = memoryview(struct.pack(">Q", len(body)) + body)
        while message:
            left = deadline - time.monotonic()
            if left <= 0:
                raise self._timeout(what)
            _, ready, _ = select.select([], [self._to_child], [], left)
            if not ready:
                raise self._timeout(what)
            try:
                written = os.write(self._to_child, message)
            except BlockingIOError:
                continue
            except OSError:
                raise self._ended(what)
            message = message[written:]

    def _timeout(self, what):
        self._stop()
        if what == "loading your file":
            return StudentError("timeout", "loading your file took longer than {:g} s (an endless loop at import?)"
                                .format(self._limits.load_time))
        return StudentError("timeout", "{} did not finish within the check's time limit of {:g} s "
                                       "(an endless loop?)".format(what, self._check_limit))

    # --- the Student interface
    def _begin_check(self, check):
        self._check_limit = check.time_limit
        self._deadline = None  # set after the child is up: loading has its own limit

    def _call(self, name, args, kwargs):
        if self._load_error is not None:
            raise self._load_error
        if self._process is None:
            self._start()
        if self._deadline is None:
            self._deadline = time.monotonic() + self._check_limit
        what = "{}(...)".format(name)
        try:
            request = {"id": self._next_id, "function": name, "args": encode(list(args)), "kwargs": encode(dict(kwargs))}
        except Unreadable as error:
            raise ValueError("the check passes {} to {}, which cannot cross to the student".format(error, name))
        self._next_id += 1
        self._send(request, self._deadline, what)
        answer = self._receive(self._deadline, what)
        if not isinstance(answer, dict) or answer.get("id") != request["id"]:
            self._stop()
            raise StudentError("unreadable", "the grader received an answer out of turn from {}".format(what))
        if not answer.get("ok"):
            raise StudentError(str(answer.get("kind", "raised")), str(answer.get("message", "")))
        try:
            return decode(answer.get("value"))
        except Unreadable as error:
            raise StudentError("unreadable", "{} returned {}".format(name, error))

    def _close(self):
        self._stop()
        self._printed = self._read_outputs()
        shutil.rmtree(self._work, ignore_errors=True)

    def _read_outputs(self, limit=2000):
        texts = []
        for path in self._outputs:
            try:
                with open(path, "rb") as handle:
                    texts.append(handle.read(limit + 1).decode("utf-8", "replace"))
            except OSError:
                pass
        text = "".join(texts)
        return text if len(text) <= limit else text[:limit] + "\n[... output cut]"

    def output(self):
        """What the submission printed (the first 2000 characters), also after :meth:`_close`."""
        return self._printed if self._printed is not None else self._read_outputs()
