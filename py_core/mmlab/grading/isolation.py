"""Where a submission's child process runs: the boundary the operating system draws around it.

Two ways, both Linux:

- ``namespaces`` (the default): the child runs inside bubblewrap (``bwrap``, Debian package
  ``bubblewrap``) in new user, mount, PID, network, IPC, UTS and cgroup namespaces.  Its file
  system holds only the operating system's ``/usr``, the interpreter's prefix and NumPy
  read-only, the grader's six child files read-only, and private tmpfs folders (``/scratch``,
  ``/tmp``, ``/dev/shm``); no lab sources, exercises, solutions, hidden checks, other submissions,
  or other processes.  It has no network, sees only its own processes, holds no capabilities,
  runs as uid 65534, and is killed with the grader (``--die-with-parent``).
- ``filters`` (only when asked for): the same child without namespaces, where they cannot be
  created (some containers).  The kernel still confines it: Landlock (reads only the standard
  library, NumPy and the child files; writes only a scratch folder; no TCP; no signals out),
  the seccomp filter, no capabilities, the unprivileged user when the interpreter is reachable
  to it, and the parent-death signal.  What it does not give: a private ``/proc`` and process
  list, and a private network namespace (sockets are refused by seccomp instead).

In both, the child installs Landlock, seccomp and the audit hook itself (:mod:`._child`); it
reports each layer, and the grader writes the report into every results file.
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import sysconfig
import tempfile
import threading

import numpy as np

GRADING_DIR = os.path.dirname(os.path.abspath(__file__))
CHILD_FILES = ("_child.py", "_confine.py", "checks.py", "protocol.py", "student.py", "syntax.py", "text.py")  # what the child loads
MODES = ("namespaces", "filters")
NOBODY = 65534
SCRATCH_BYTES = 64 << 20  # each private tmpfs (/scratch, /tmp, /dev/shm): far above what an exercise writes
KIT, SITE, SCRATCH = "/sandbox/kit", "/sandbox/site", "/scratch"


class SandboxUnavailable(RuntimeError):
    """The sandbox asked for cannot be made here; the message says why and what to do."""


class Confinement(object):
    """Which layers confine the child.  The command line offers only the two modes of the module
    docstring; turning single layers off exists so that tests can show what each one stops."""

    def __init__(self, mode="namespaces", landlock=True, seccomp=True, audit=True, drop_user=True):
        if mode not in MODES:
            raise ValueError("sandbox: {!r} is not one of {}".format(mode, ", ".join(MODES)))
        self.mode, self.landlock, self.seccomp = mode, bool(landlock), bool(seccomp)
        self.audit, self.drop_user = bool(audit), bool(drop_user)

    @property
    def namespaces(self):
        return self.mode == "namespaces"


def interpreter():
    """The real interpreter (a virtual environment's ``python`` is a link to it)."""
    return os.path.realpath(sys.executable)


def stdlib_dirs():
    return sorted({os.path.realpath(sysconfig.get_paths()[key]) for key in ("stdlib", "platstdlib")})


def numpy_dirs():
    """NumPy's folder and, beside it, the folder of its bundled libraries when there is one."""
    folder = os.path.dirname(os.path.realpath(np.__file__))
    dirs = [folder]
    if os.path.isdir(folder + ".libs"):
        dirs.append(folder + ".libs")
    return dirs


def _system_mounts():
    """Read-only mounts of the operating system's programs and libraries (and their links)."""
    args = ["--ro-bind", "/usr", "/usr"]
    for top in ("/lib", "/lib32", "/lib64", "/libx32", "/bin", "/sbin"):
        if os.path.islink(top):
            args += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            args += ["--ro-bind", top, top]
    return args


def bwrap_command(script_args):
    """The bubblewrap command line that runs the child interpreter with ``script_args``."""
    bwrap = shutil.which("bwrap")
    if bwrap is None:
        raise SandboxUnavailable("bubblewrap (bwrap) is not installed (Debian/Ubuntu: apt-get install bubblewrap)")
    prefix = os.path.realpath(sys.base_prefix)
    python = interpreter()
    args = [bwrap, "--unshare-all", "--unshare-user", "--disable-userns", "--uid", str(NOBODY), "--gid",
            str(NOBODY), "--die-with-parent", "--new-session", "--cap-drop", "ALL", "--hostname", "sandbox",
            "--clearenv"]
    for key, value in child_environment(SCRATCH).items():
        args += ["--setenv", key, value]
    args += _system_mounts()
    mounted = ["/usr"]
    for folder in [prefix] + [os.path.dirname(python)] + stdlib_dirs():
        if not any(folder == m or folder.startswith(m.rstrip("/") + "/") for m in mounted):
            args += ["--ro-bind", folder, folder]
            mounted.append(folder)
    for folder in numpy_dirs():
        args += ["--ro-bind", folder, SITE + "/" + os.path.basename(folder)]
    for name in CHILD_FILES:
        args += ["--ro-bind", os.path.join(GRADING_DIR, name), KIT + "/" + name]
    args += ["--proc", "/proc", "--dev", "/dev"]
    for folder in (SCRATCH, "/tmp", "/dev/shm"):
        args += ["--size", str(SCRATCH_BYTES), "--tmpfs", folder]
    args += ["--remount-ro", "/", "--chdir", SCRATCH, python] + list(script_args)
    return args


def child_environment(home):
    """The child's whole environment: none of the grader's variables.

    MALLOC_ARENA_MAX: glibc gives each new thread that allocates its own 64 MiB arena of address
    space, so that under the 1 GiB limit a submission could start only 18 threads (measured);
    with two arenas, threads cost their stacks only (8 MiB each: about 100 threads fit).
    """
    return {"HOME": home, "LANG": "C.UTF-8", "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "PATH": "/usr/bin:/bin", "MALLOC_ARENA_MAX": "2"}


_PROBES = {}
_PROBE_LOCK = threading.Lock()


def namespace_support():
    """None when bubblewrap can make the sandbox here, else why not (checked once per process)."""
    with _PROBE_LOCK:
        if "namespaces" not in _PROBES:
            try:
                command = bwrap_command(["-I", "-S", "-c", "import sys; sys.path.insert(0, {!r}); import numpy".format(
                    SITE)])
                done = subprocess.run(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, timeout=60)
                output = done.stdout.decode("utf-8", "replace").strip()
                _PROBES["namespaces"] = None if done.returncode == 0 else "bubblewrap failed (exit {}): {}".format(
                    done.returncode, output[-400:] or "no output")
            except SandboxUnavailable as error:
                _PROBES["namespaces"] = str(error)
            except (OSError, subprocess.SubprocessError) as error:
                _PROBES["namespaces"] = "bubblewrap could not run: {}".format(error)
        return _PROBES["namespaces"]


def become_nobody():
    os.setgroups([])
    os.setgid(NOBODY)
    os.setuid(NOBODY)


def can_become_nobody():
    """Whether a child can run as the unprivileged user without namespaces (root only, and only if
    the interpreter and NumPy are reachable to it: a Python under /root is not)."""
    with _PROBE_LOCK:
        if "nobody" not in _PROBES:
            ok = False
            if os.geteuid() == 0:
                try:
                    probe = subprocess.run([interpreter(), "-I", "-S", "-c", "import sys; sys.path.insert(0, {!r}); "
                                            "import numpy".format(os.path.dirname(numpy_dirs()[0]))],
                                           preexec_fn=become_nobody, stdout=subprocess.DEVNULL,
                                           stderr=subprocess.DEVNULL, timeout=60, env=child_environment("/"))
                    ok = probe.returncode == 0
                except (OSError, subprocess.SubprocessError):
                    ok = False
            _PROBES["nobody"] = ok
        return _PROBES["nobody"]


# --- children alive now, so that a signal to the grader ends them all, and a flag that stops grading

_LIVE = {}
_LIVE_LOCK = threading.Lock()
STOP = threading.Event()
_STOP_REASON = []


def register(process):
    with _LIVE_LOCK:
        _LIVE[process.pid] = process


def unregister(process):
    with _LIVE_LOCK:
        _LIVE.pop(process.pid, None)


def kill_group(process):
    """SIGKILL the child's process group (the child runs in its own session)."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except OSError:
        try:
            process.kill()
        except OSError:
            pass


def stop_all(reason):
    """Stop grading: no new child starts, every live one is killed.  Safe in a signal handler."""
    if not _STOP_REASON:
        _STOP_REASON.append(reason)
    STOP.set()
    with _LIVE_LOCK:
        processes = list(_LIVE.values())
    for process in processes:
        kill_group(process)


def stop_reason():
    return _STOP_REASON[0] if _STOP_REASON else None


# --- scratch folders of the filters mode (the namespaces mode makes its own in memory)

SCRATCH_PREFIX = "mmlab-grader-"
_SCRATCH_ROOT = []


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def sweep_stale_scratch(parent=None):
    """Remove scratch roots left by graders that were killed (SIGKILL leaves no chance to clean up):
    ``mmlab-grader-<pid>-*`` folders of this user whose process is gone.  Returns their paths."""
    parent = parent or tempfile.gettempdir()
    removed = []
    try:
        names = os.listdir(parent)
    except OSError:
        return removed
    for name in names:
        if not name.startswith(SCRATCH_PREFIX):
            continue
        pid_text = name[len(SCRATCH_PREFIX):].split("-")[0]
        path = os.path.join(parent, name)
        try:
            owner = os.lstat(path).st_uid
        except OSError:
            continue
        if pid_text.isdigit() and owner == os.geteuid() and not _alive(int(pid_text)) and os.path.isdir(path):
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed


def scratch_root():
    """This grader's folder for the filters mode's scratch folders (removed at exit)."""
    if not _SCRATCH_ROOT:
        sweep_stale_scratch()
        root = tempfile.mkdtemp(prefix="{}{}-".format(SCRATCH_PREFIX, os.getpid()))
        os.chmod(root, 0o711)  # a child running as nobody reaches its own folder, lists none
        _SCRATCH_ROOT.append(root)
        import atexit
        atexit.register(remove_scratch_root)
    return _SCRATCH_ROOT[0]


def remove_scratch_root():
    while _SCRATCH_ROOT:
        shutil.rmtree(_SCRATCH_ROOT.pop(), ignore_errors=True)
