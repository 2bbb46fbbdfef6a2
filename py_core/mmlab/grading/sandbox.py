"""The student's functions in a confined child process: how CI grades (CPython on Linux only).

The child (:mod:`mmlab.grading._child`) loads the submission and answers one call at a time
with plain data; this process computes the inputs, the expected answers and the verdicts, so
nothing the submission does can change the reference or the score.  Where the child runs, and
what confines it, is :mod:`mmlab.grading.isolation`'s: by default bubblewrap's namespaces, with
Landlock, a seccomp filter and an audit hook inside.

This side treats everything that comes from the child as hostile, and bounds it:

- every wait has a deadline: loading the file (``load_time``), each check (its ``time_limit``),
  a restart after a crash (``restart_time``, charged to the check that needs it), and killing
  the child (which never waits for it to close a pipe);
- an answer frame is at most ``answer_bytes`` (refused from its header, before it is read), its
  JSON at most as deep and as long as :mod:`.protocol` allows, its integers short;
- what the child prints is read as it comes and kept up to ``output_chars`` per check, with a
  note of how much was cut; a message is kept up to ``message_chars``;
- the child, and anything it started, is killed when grading ends, on every path, and when the
  grader is told to stop (:func:`mmlab.grading.isolation.stop_all`).

The page never imports this module.
"""
from __future__ import annotations

import codecs
import errno
import io
import json
import os
import resource
import select
import signal
import struct
import subprocess
import time
import tokenize

import numpy.random  # noqa: F401  (imported now, never lazily after a submission ran)

from . import isolation
from .checks import StudentError
from .protocol import Unreadable, decode, encode
from .student import Student, syntax_error
from .text import quoted

CHILD = os.path.join(isolation.GRADING_DIR, "_child.py")
SOURCE_BYTES = 1 << 20  # a submission file's size limit; the largest reference solution is 5 KB
KILL_WAIT = 2.0  # [s] waiting for a killed child to be reaped (measured: a few ms)
_INT_DIGITS = 40  # an integer in an answer longer than this is not an answer


class GraderStopped(BaseException):
    """The grader was told to stop (a signal): not the student's fault, never a check's verdict."""


class Limits(object):
    """What a submission may use.

    load_time [s]: to load the file the first time; restart_time [s]: to load it again after it
    crashed (charged to the check that needs it); memory_mb [MiB]: address space; answer_bytes:
    one answer's size (the reference solutions' largest is under 1 KB); output_chars: what is
    kept of what the submission prints, per check; message_chars: of one error message.
    """

    def __init__(self, load_time=10.0, memory_mb=1024, answer_bytes=1 << 20, output_chars=4000,
                 message_chars=4000, restart_time=2.0):
        self.load_time, self.memory_mb = float(load_time), int(memory_mb)
        self.answer_bytes, self.output_chars = int(answer_bytes), int(output_chars)
        self.message_chars, self.restart_time = int(message_chars), float(restart_time)


def _describe_end(status, limits):
    if status is None:
        return "your code stopped answering"
    if status < 0:
        number = -status
        if number == signal.SIGXCPU:
            return "your code used more CPU time than allowed"
        if number == signal.SIGKILL:
            return "your code was killed (SIGKILL; often: memory over the {} MiB limit)".format(limits.memory_mb)
        try:
            name = signal.Signals(number).name
        except ValueError:
            name = str(number)
        return "your code was stopped by signal {}".format(name)
    return "your code ended the grading process (exit code {})".format(status)


def _bounded_int(text):
    if len(text) > _INT_DIGITS:
        raise ValueError("an integer of {} digits".format(len(text)))
    return int(text)


def read_source(path):
    """The submission's text, or StudentError(load) saying why it cannot be graded.

    Regular files only (no links, devices or folders), at most SOURCE_BYTES, in the encoding
    Python itself would read (UTF-8 unless the file declares another).
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | getattr(os, "O_NONBLOCK", 0))
    except OSError as error:
        if error.errno == errno.ELOOP:
            raise StudentError("load", "the submission is a link, not a file; the grader reads files only")
        raise StudentError("load", "the submission could not be read ({})".format(error.strerror))
    try:
        info = os.fstat(fd)
        import stat
        if not stat.S_ISREG(info.st_mode):
            raise StudentError("load", "the submission is not a regular file")
        if info.st_size > SOURCE_BYTES:
            raise StudentError("load", "your file has {} bytes; the grader reads files of up to {} KiB".format(
                info.st_size, SOURCE_BYTES >> 10))
        data = os.read(fd, SOURCE_BYTES + 1)
    finally:
        os.close(fd)
    if len(data) > SOURCE_BYTES:
        raise StudentError("load", "your file has more than {} KiB; that is the grader's limit".format(SOURCE_BYTES >> 10))
    try:
        encoding, _ = tokenize.detect_encoding(io.BytesIO(data).readline)
        return codecs.decode(data, encoding)
    except (SyntaxError, LookupError) as error:
        raise StudentError("load", "your file's encoding cannot be read: {}".format(error))
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b"\n") + 1
        raise StudentError("load", "your file is not valid {} at byte {} (line {}); save it as UTF-8".format(
            error.encoding, error.start, line))


class SandboxedStudent(Student):
    """A submission file run in a confined child process; see the module docstring.

    confinement: an :class:`mmlab.grading.isolation.Confinement` (default: namespaces, every layer).
    """

    def __init__(self, submission_path, limits=None, confinement=None):
        self._limits = limits or Limits()
        self._confinement = confinement or isolation.Confinement()
        self._process = None
        self._load_error = None
        self._deadline = None
        self._check_limit = None
        self._check_name = None
        self._next_id = 1
        self.starts = 0
        self.layers = None  # what the child reported about its confinement (first start)
        self.load_seconds = None
        self._buffer = b""
        self._printed = {}  # phase (None: loading; else check name) -> [kept bytes, bytes dropped]
        self._scratch = None
        self._dropped = False
        try:
            self._source = read_source(submission_path)
        except StudentError as error:
            self._source, self._load_error = None, error
        if self._load_error is None:  # refused here, in the page's words, before a child starts
            self._load_error = syntax_error(self._source)
        self._known_load_error = self._load_error
        if self._load_error is None and self._confinement.namespaces:
            reason = isolation.namespace_support()
            if reason:
                raise isolation.SandboxUnavailable(reason)
        if self._load_error is None and not self._confinement.namespaces:
            self._dropped = self._confinement.drop_user and isolation.can_become_nobody()

    # --- the child process
    def _preexec(self):
        memory = self._limits.memory_mb << 20
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        cpu = int(self._limits.load_time + 600)
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
        resource.setrlimit(resource.RLIMIT_FSIZE, (isolation.SCRATCH_BYTES, isolation.SCRATCH_BYTES))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if self._dropped:
            isolation.become_nobody()

    def _config(self, to_child_r, from_child_w):
        c = self._confinement
        config = {"in_fd": to_child_r, "out_fd": from_child_w, "landlock": c.landlock, "seccomp": c.seccomp,
                  "audit": c.audit, "message_chars": self._limits.message_chars, "drop_capabilities": True,
                  "tag": os.environ.get("MMLAB_GRADER_TAG", "")}  # a label in the child's command line, for tests
        if c.namespaces:
            config.update(kit=isolation.KIT, site=[isolation.SITE], scratch=isolation.SCRATCH, parent_pid=None,
                          read=isolation.stdlib_dirs() + [isolation.SITE])
        else:
            if self._scratch is None:
                import tempfile
                self._scratch = tempfile.mkdtemp(prefix="submission-", dir=isolation.scratch_root())
                if self._dropped:
                    os.chown(self._scratch, isolation.NOBODY, isolation.NOBODY)
            numpy_dirs = isolation.numpy_dirs()
            config.update(kit=isolation.GRADING_DIR, site=[os.path.dirname(numpy_dirs[0])], scratch=self._scratch,
                          parent_pid=os.getpid(), read=isolation.stdlib_dirs() + numpy_dirs)
        return config

    def _start(self, deadline, what):
        """Start a child and load the submission; StudentError(load) when the file does not load."""
        if isolation.STOP.is_set():
            raise GraderStopped(isolation.stop_reason())
        self._stop()
        self.starts += 1
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        output_r, output_w = os.pipe()
        config = self._config(to_child_r, from_child_w)
        script = ["-I", "-S", "-B", "-u", os.path.join(config["kit"], "_child.py"), json.dumps(config)]
        started = time.monotonic()
        try:
            if self._confinement.namespaces:
                command, env = isolation.bwrap_command(script), {"PATH": "/usr/bin:/bin"}
            else:
                command, env = [isolation.interpreter()] + script, isolation.child_environment(config["scratch"])
            self._process = subprocess.Popen(
                command, stdin=subprocess.DEVNULL, stdout=output_w, stderr=output_w,
                pass_fds=(to_child_r, from_child_w), env=env, cwd=config["scratch"] if not
                self._confinement.namespaces else "/", start_new_session=True, preexec_fn=self._preexec)
        finally:
            for fd in (to_child_r, from_child_w, output_w):
                os.close(fd)
        isolation.register(self._process)
        self._to_child, self._from_child, self._output = to_child_w, from_child_r, output_r
        for fd in (to_child_w, from_child_r, output_r):
            os.set_blocking(fd, False)
        self._buffer = b""
        if isolation.STOP.is_set():  # a stop that came while it started
            self._stop()
            raise GraderStopped(isolation.stop_reason())
        self._send({"source": self._source}, deadline, what)
        layers = self._receive(deadline, what)
        if not isinstance(layers, dict) or not isinstance(layers.get("layers"), dict):
            self._stop()
            raise StudentError("unreadable", "the grader's child did not report its confinement")
        if self.layers is None:
            self.layers = {str(k): str(v)[:300] for k, v in layers["layers"].items()}
        answer = self._receive(deadline, what)
        if self.load_seconds is None:
            self.load_seconds = time.monotonic() - started
        if not isinstance(answer, dict) or not answer.get("loaded"):
            message = answer.get("message") if isinstance(answer, dict) else None
            self._stop()
            raise StudentError("load", "your file could not be loaded", str(message or "")[:self._limits.message_chars])

    def _stop(self):
        process, self._process = self._process, None
        if process is None:
            return
        isolation.kill_group(process)
        try:
            process.wait(timeout=KILL_WAIT)
        except subprocess.TimeoutExpired:
            pass
        isolation.unregister(process)
        self._drain_output()
        for fd in (self._to_child, self._from_child, self._output):
            try:
                os.close(fd)
            except OSError:
                pass

    def _ended(self, what):
        """StudentError (or GraderStopped) for a child that is gone: crashed, exited, killed by a limit."""
        process = self._process
        status = None
        if process is not None:
            try:
                status = process.wait(timeout=0.05)  # it may still run with its pipe closed: never wait for that
            except subprocess.TimeoutExpired:
                status = None  # "stopped answering"; killed below
        self._stop()
        if isolation.STOP.is_set():
            raise GraderStopped(isolation.stop_reason())
        return StudentError("crashed", "{} while {}".format(_describe_end(status, self._limits), what))

    # --- what the child prints
    def _drain_output(self):
        """Read what the child has printed so far (never blocks); keep up to output_chars per phase."""
        keep = self._limits.output_chars * 4  # bytes: up to 4 per character
        entry = self._printed.setdefault(self._check_name, [bytearray(), 0])
        while True:
            try:
                chunk = os.read(self._output, 1 << 16)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return
            if not chunk:
                return
            room = keep - len(entry[0])
            if room > 0:
                entry[0] += chunk[:room]
            entry[1] += max(0, len(chunk) - max(room, 0))

    def _output_of(self, phase):
        """What the child printed while loading (phase None) or during the named check, for feedback."""
        entry = self._printed.get(phase)
        if not entry or (not entry[0] and not entry[1]):
            return ""
        text = quoted(bytes(entry[0]).decode("utf-8", "replace"), self._limits.output_chars)
        if entry[1]:
            text += "\n[... {} more bytes of output not kept]".format(entry[1])
        return text

    # --- framing, with deadlines
    def _frame(self):
        """One whole message from the buffer, or None; StudentError for a frame that is too big or garbled."""
        if len(self._buffer) < 8:
            return None
        (size,) = struct.unpack(">Q", self._buffer[:8])
        if size > self._limits.answer_bytes:
            self._stop()
            raise StudentError("unreadable", "your code's answer was over {} KiB (the grader's limit)".format(
                self._limits.answer_bytes >> 10))
        if len(self._buffer) < 8 + size:
            return None
        body, self._buffer = self._buffer[8:8 + size], self._buffer[8 + size:]
        try:
            return json.loads(body.decode("utf-8"), parse_int=_bounded_int)
        except Exception:  # not UTF-8, not JSON, nested too deep, an endless integer: all the same to us
            self._stop()
            raise StudentError("unreadable", "the grader received something that is not an answer")

    def _receive(self, deadline, what):
        while True:
            message = self._frame()
            if message is not None:
                self._drain_output()
                return message
            left = deadline - time.monotonic()
            if left <= 0:
                raise self._timeout(what)
            try:
                ready, _, _ = select.select([self._from_child, self._output], [], [], left)
            except InterruptedError:
                continue
            if isolation.STOP.is_set():
                self._stop()
                raise GraderStopped(isolation.stop_reason())
            if self._output in ready:
                self._drain_output()
            if self._from_child in ready:
                try:
                    chunk = os.read(self._from_child, 1 << 16)
                except (BlockingIOError, InterruptedError):
                    continue
                except OSError:
                    raise self._ended(what)
                if not chunk:
                    raise self._ended(what)
                self._buffer += chunk
                if len(self._buffer) > self._limits.answer_bytes + 8 + (1 << 16):
                    self._frame()  # refuses the frame from its header

    def _send(self, data, deadline, what):
        body = json.dumps(data, allow_nan=True).encode("utf-8", "surrogatepass")
        message = memoryview(struct.pack(">Q", len(body)) + body)
        while message:
            left = deadline - time.monotonic()
            if left <= 0:
                raise self._timeout(what)
            try:
                readable, writable, _ = select.select([self._output], [self._to_child], [], left)
            except InterruptedError:
                continue
            if readable:
                self._drain_output()
            if not writable:
                continue
            try:
                written = os.write(self._to_child, message)
            except BlockingIOError:
                continue
            except OSError:
                raise self._ended(what)
            message = message[written:]

    def _timeout(self, what):
        self._stop()
        if isolation.STOP.is_set():
            return GraderStopped(isolation.stop_reason())
        if what == "loading your file":
            return StudentError("timeout", "loading your file took longer than {:g} s (an endless loop at import?)"
                                .format(self._limits.load_time))
        if what == "loading your file again":
            return StudentError("timeout", "loading your file again after the crash in an earlier check took "
                                "longer than {:g} s".format(self._limits.restart_time))
        return StudentError("timeout", "{} did not finish within the check's time limit of {:g} s "
                                       "(an endless loop?)".format(what, self._check_limit))

    # --- the Student interface
    def _begin_check(self, check):
        self._check_limit = check.time_limit
        self._check_name = check.name
        self._deadline = None  # set when the child is up: loading has its own limit

    def _call(self, name, args, kwargs):
        if isolation.STOP.is_set():
            raise GraderStopped(isolation.stop_reason())
        if self._load_error is not None:
            raise self._load_error
        if self._process is None:
            first = self.starts == 0
            what = "loading your file" if first else "loading your file again"
            limit = self._limits.load_time if first else self._limits.restart_time
            phase, self._check_name = self._check_name, (None if first else self._check_name)
            try:
                self._start(time.monotonic() + limit, what)
            except StudentError as error:
                if first:  # every check fails the same way; a failed restart is tried again by the next check
                    self._load_error = error
                raise
            finally:
                self._check_name = phase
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
            kind = str(answer.get("kind", "raised"))
            return self._raise_for(name, kind, answer.get("message"))
        try:
            return decode(answer.get("value"))
        except Unreadable as error:
            raise StudentError("unreadable", "{} returned {}".format(name, error))

    def _raise_for(self, name, kind, detail):
        """The child's report of a failed call, in the grader's words; its own text only quoted."""
        detail = str(detail or "")  # at most one frame (answer_bytes); quoted and cut where it is shown
        if kind == "not_written":
            raise StudentError(kind, "{} is not written yet (it raised NotImplementedError)".format(name))
        if kind == "missing":
            raise StudentError(kind, "your file has no function {} (or it is not a function)".format(name))
        if kind == "unreadable":
            raise StudentError(kind, "{} returned something that is not data; return numbers, lists or NumPy "
                                     "arrays".format(name), detail)
        raise StudentError("raised", "{} failed:".format(name), detail)

    def _close(self):
        self._stop()
        if self._scratch is not None:
            import shutil
            shutil.rmtree(self._scratch, ignore_errors=True)
            self._scratch = None
