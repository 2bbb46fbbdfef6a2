"""The sandbox's child process: loads one submission and answers calls to its functions.

Run by :mod:`mmlab.grading.sandbox` as ``python -I -S -B -u _child.py CONFIG_JSON``, inside the
namespaces bubblewrap makes (or, when the grader is told to, without them); never imported by
mmlab.  In order, before any of the submission's code runs, it:

1. asks to be killed with the grader (parent-death signal);
2. imports NumPy and the native modules a submission may use (no native code loads later);
3. loads the grading package's data code (protocol, student, checks) under another name, never
   mmlab itself, whose reference implementations the submission must not reach;
4. receives the submission's source on its pipe (no file of it is mounted or copied);
5. moves to its scratch folder, drops root's capabilities if it has any, restricts itself with
   Landlock (read the given folders, write the scratch folder) and a seccomp filter
   (:mod:`._confine`), and reports which of these held;
6. installs an audit hook and an import blocker: early, helpful errors for what the kernel refuses
   anyway (they are not what makes the sandbox safe).

Messages on the two pipes: 8-byte big-endian length, then JSON.
"""
import importlib
import importlib.util
import json
import os
import struct
import sys
import types

# What a submission may not import: the lab and the grader's own names, and the modules that reach
# past Python (processes, raw memory, sockets, shared memory, files in C).  The kernel refuses
# what they do; the blocker says why first.
BLOCKED_MODULES = ("mmlab", "mmlab_grading", "mmlab_grading_child", "mmlab_grading_confine", "checks", "solution",
                   "ctypes", "_ctypes", "_posixsubprocess", "subprocess", "multiprocessing", "_multiprocessing",
                   "_posixshmem", "mmap", "socket", "_socket", "ssl", "_ssl", "sqlite3", "_sqlite3", "dbm", "_dbm",
                   "_gdbm", "resource", "fcntl", "termios", "pty", "_xxsubinterpreters", "_testcapi",
                   "_testinternalcapi", "asyncio", "webbrowser", "urllib", "http", "ftplib", "smtplib", "imaplib",
                   "poplib", "telnetlib", "xmlrpc", "socketserver")

# Native modules of the standard library a submission may reasonably use, loaded before the
# kernel refuses new executable memory (an extension module written by the submission then
# cannot load).  Missing ones are skipped (a Python built without them).
NATIVE_MODULES = ("math", "cmath", "_random", "_bisect", "_heapq", "_json", "_decimal", "_datetime", "_struct",
                  "array", "_statistics", "_contextvars", "_queue", "binascii", "zlib", "unicodedata", "_csv",
                  "_pickle", "_sha256", "_sha512", "_sha1", "_md5", "_blake2", "_typing", "_opcode")

# Events the audit hook refuses (any arguments).
BLOCKED_EVENTS = frozenset((
    "subprocess.Popen", "os.system", "os.exec", "os.posix_spawn", "os.spawn", "os.fork", "os.forkpty",
    "pty.spawn", "os.startfile", "os.kill", "os.killpg", "signal.pthread_kill",
    "socket.__new__", "socket.connect", "socket.bind", "socket.sendto", "socket.sendmsg", "socket.getaddrinfo",
    "socket.gethostbyname", "socket.gethostbyaddr", "socket.gethostname", "socket.getnameinfo",
    "ctypes.dlopen", "ctypes.dlsym", "ctypes.dlsym/handle", "ctypes.cdata", "ctypes.cdata/buffer",
    "ctypes.call_function", "ctypes.create_string_buffer", "ctypes.string_at", "ctypes.wstring_at",
    "ctypes.addressof", "ctypes.get_errno", "ctypes.set_errno",
    "os.chmod", "os.chown", "os.link", "os.symlink", "os.removexattr", "os.setxattr", "os.utime", "shutil.chown",
    "os.chdir", "os.chroot", "os.putenv", "os.unsetenv", "os.chflags", "os.lchflags",
    "gc.get_objects", "gc.get_referrers", "gc.get_referents", "sys._current_frames", "sys._current_exceptions",
    "sys.settrace", "sys.setprofile", "sys.monitoring.register_callback", "cpython.PyInterpreterState_New",
    "cpython.run_interactivehook", "cpython._PySys_ClearAuditHooks", "webbrowser.open", "urllib.Request",
    "ftplib.connect", "http.client.connect", "smtplib.connect", "sqlite3.connect", "sqlite3.connect/handle",
    "sqlite3.enable_load_extension", "sqlite3.load_extension", "dbm.open", "mmap.__new__", "resource.setrlimit",
    "resource.prlimit", "fcntl.ioctl", "fcntl.fcntl", "fcntl.flock", "fcntl.lockf", "os.memfd_create",
    "winreg.OpenKey", "os.setns", "os.unshare",
))
# Events that change files: allowed in the scratch folder only, never relative to a directory
# descriptor.  event -> (indices of paths, indices of dir_fd arguments).
FILE_CHANGES = {"os.mkdir": ((0,), (2,)), "os.remove": ((0,), (1,)), "os.rmdir": ((0,), (1,)),
                "os.rename": ((0, 1), (2, 3)), "os.truncate": ((0,), ()), "shutil.rmtree": ((0,), (1,))}


def _send(stream, data):
    body = json.dumps(data, allow_nan=True).encode("utf-8", "replace")
    stream.write(struct.pack(">Q", len(body)) + body)
    stream.flush()


def _receive(stream):
    head = stream.read(8)
    if len(head) < 8:
        return None
    (size,) = struct.unpack(">Q", head)
    return json.loads(stream.read(size).decode("utf-8"))


def _load_kit(folder):
    """protocol and student from the grading folder, as modules of the package mmlab_grading_child.

    The package's ``__init__`` is not run (it would import the rest of mmlab.grading): a bare
    package object points at the folder, and the modules load from it.
    """
    package = types.ModuleType("mmlab_grading_child")
    package.__path__ = [folder]
    sys.modules[package.__name__] = package
    return (importlib.import_module(package.__name__ + ".protocol"),
            importlib.import_module(package.__name__ + ".student"))


def _normalise(path, cwd):
    """An absolute path without ``.``/``..``/``//`` (text only: no lookups a submission could patch)."""
    if not path.startswith("/"):
        path = cwd + "/" + path
    parts = []
    for part in path.split("/"):
        if part in ("", "."):
            continue
        if part == "..":
            if parts:
                parts.pop()
            continue
        parts.append(part)
    return "/" + "/".join(parts)


def install_guards(read_dirs, write_dir, blocked_modules):
    """The import blocker and the audit hook; every helper they use is bound here, once.

    read_dirs: folders the submission may read (and write_dir, its scratch folder, which it may
    also write).  The hook mirrors the kernel's rules and gives a clear message first; it refuses
    opens relative to a directory descriptor, which it cannot resolve.
    """
    import posix
    fspath, getcwd = posix.fspath, posix.getcwd
    str_type, bytes_type, int_type, tuple_type = str, bytes, int, tuple
    is_instance, permission, import_error = isinstance, PermissionError, ImportError
    normalise = _normalise
    cwd = getcwd()
    write_prefix = write_dir.rstrip("/") + "/"
    read_prefixes = tuple_type(p.rstrip("/") + "/" for p in read_dirs) + (write_prefix,)
    devices = frozenset(("/dev/null", "/dev/urandom", "/dev/random", "/dev/zero"))
    blocked = frozenset(blocked_modules)
    events, changes = BLOCKED_EVENTS, dict(FILE_CHANGES)
    length = len
    modes_that_write = ("w", "a", "x", "+")
    write_flags = posix.O_WRONLY | posix.O_RDWR | posix.O_APPEND | posix.O_CREAT | posix.O_TRUNC
    where = "only the standard library, NumPy and its folder {}".format(write_dir)

    from importlib.machinery import EXTENSION_SUFFIXES, PathFinder
    find_spec_on_path = PathFinder.find_spec
    suffixes = tuple_type(EXTENSION_SUFFIXES)

    class Blocker(object):
        """Refuses the lab's own code and modules that reach past Python, before they load."""

        @staticmethod
        def find_spec(name, path=None, target=None):
            top = name.split(".")[0]
            if top in blocked:
                raise import_error("the grader does not let a submission import {} (the exercises need only "
                                   "NumPy and the standard library)".format(top))
            spec = find_spec_on_path(name, path)
            origin = getattr(spec, "origin", None) if spec is not None else None
            if is_instance(origin, str_type) and origin.endswith(suffixes):
                raise import_error("the grader loads native modules only before your file runs; {} is not one of "
                                   "them".format(name))
            return None

    for name in list(sys.modules):
        if name.split(".")[0] in blocked and not name.startswith("mmlab_grading_child"):
            del sys.modules[name]
    sys.meta_path.insert(0, Blocker())

    def check_path(path, writing, what):
        if is_instance(path, int_type):
            return
        try:
            path = fspath(path)
        except TypeError:
            return
        if is_instance(path, bytes_type):
            path = path.decode("utf-8", "replace")
        if not is_instance(path, str_type):
            return
        full = normalise(path, cwd)
        if full in devices:
            return
        if (full + "/").startswith(write_prefix):
            return
        if writing:
            raise permission("the grader lets a submission write {}; not {}".format(write_dir, path))
        if not (full + "/").startswith(read_prefixes):
            raise permission("the grader lets a submission {} {}; not {}".format(what, where, path))

    def hook(event, args):
        if event == "open":
            path, mode, flags = args[0], args[1], args[2]
            if mode is None and is_instance(path, (str_type, bytes_type)) and not path.startswith(
                    "/" if is_instance(path, str_type) else b"/"):
                raise permission("the grader does not let os.open take a relative path (it cannot see dir_fd); "
                                 "use an absolute path")
            writing = is_instance(mode, str_type) and any(c in mode for c in modes_that_write)
            if not writing and is_instance(flags, int_type):
                writing = bool(flags & write_flags)
            check_path(path, writing, "read")
        elif event in ("os.listdir", "os.scandir"):
            check_path(args[0], False, "list")
        elif event in changes:
            paths, descriptors = changes[event]
            for index in descriptors:
                if index < length(args) and args[index] is not None:
                    raise permission("the grader does not let {} take dir_fd".format(event))
            for index in paths:
                if index < length(args):
                    check_path(args[index], True, "change")
        elif event in events:
            raise permission("the grader does not let a submission use {}".format(event))
        elif event == "import" and args[0].split(".")[0] in blocked:
            raise import_error("the grader does not let a submission import {}".format(args[0]))

    sys.addaudithook(hook)


def _cut(text, limit):
    """At most ``limit`` characters of a message, saying how many were left out (never a whole 300 MB one)."""
    text = str(text)
    if len(text) <= limit:
        return text
    return text[:limit] + "\n[... {} more characters cut by the grader]".format(len(text) - limit)


def _load_native_modules():
    loaded = []
    for name in NATIVE_MODULES:
        try:
            __import__(name)
            loaded.append(name)
        except Exception:  # a build without it (or one that needs a missing library)
            pass
    return loaded


def main():
    config = json.loads(sys.argv[1])
    requests = os.fdopen(config["in_fd"], "rb")
    answers = os.fdopen(config["out_fd"], "wb")
    for folder in reversed(config["site"]):
        sys.path.insert(0, folder)
    confine = _load_confine(config["kit"])
    layers = {}
    if config.get("parent_pid") is not None:
        layers["parent_death"] = _layer(confine.die_with_parent, config["parent_pid"]) or "on"
        if layers["parent_death"] == "the grader is gone":
            return
    import numpy  # noqa: F401  (now: it reads its own files and loads native code while it loads)
    import numpy.random, numpy.linalg, numpy.fft, numpy.polynomial  # noqa: F401,E401
    _load_native_modules()
    protocol, student = _load_kit(config["kit"])
    first = _receive(requests)
    source = first["source"] if isinstance(first, dict) else ""
    os.chdir(config["scratch"])
    if config.get("drop_capabilities") and os.geteuid() == 0:
        layers["capabilities"] = _layer(confine.drop_capabilities) or "dropped"
    if config.get("landlock"):
        outcome = _layer(confine.install_landlock, config["read"] + [config["kit"]], [config["scratch"]],
                         read_write_files=["/dev/null"], read_files=["/dev/urandom"])
        layers["landlock"] = outcome if isinstance(outcome, str) else outcome[1] or "ABI {}".format(outcome[0])
    else:
        layers["landlock"] = "off (not asked for)"
    layers["seccomp"] = (_layer(confine.install_seccomp) or "on") if config.get("seccomp") else "off (not asked for)"
    if config.get("audit"):
        install_guards(config["read"], config["scratch"], BLOCKED_MODULES)
    layers["audit_hook"] = "on" if config.get("audit") else "off (not asked for)"
    layers["uid"] = os.getuid()
    # A thread the submission leaves spinning holds the GIL for up to the switch interval (5 ms)
    # each time an answer is due: over a check's thousand calls that was 5 s.  0.2 ms makes the
    # hand-over cost 0.2 s there and leaves a lone thread as fast as before.
    sys.setswitchinterval(0.0002)
    _send(answers, {"layers": layers})  # before any of the submission's code has run
    limit = int(config.get("message_chars", 4000))
    try:
        module = student.load_source(source)
    except student.StudentError as error:
        _send(answers, {"loaded": False, "kind": error.kind, "message": _cut(error, limit)})
        return
    except BaseException as error:
        _send(answers, {"loaded": False, "kind": "load", "message": "your file could not be loaded ({}: {})".format(
            type(error).__name__, _cut(error, limit))})
        return
    _send(answers, {"loaded": True})
    while True:
        request = _receive(requests)
        if request is None:
            return
        try:
            args = protocol.decode(request["args"])
            kwargs = protocol.decode(request["kwargs"])
            result = student.call_function(module, request["function"], args, kwargs)
            answer = {"id": request["id"], "ok": True, "value": protocol.encode(result)}
        except student.StudentError as error:
            answer = {"id": request["id"], "ok": False, "kind": error.kind, "message": _cut(error, limit)}
        except protocol.Unreadable as error:
            answer = {"id": request["id"], "ok": False, "kind": "unreadable", "message": "{} returned {}; return "
                      "numbers, lists or NumPy arrays".format(request["function"], _cut(error, limit))}
        except BaseException as error:
            answer = {"id": request["id"], "ok": False, "kind": "raised", "message": "{}: {}".format(
                type(error).__name__, _cut(error, limit))}
        try:
            _send(answers, answer)
        except (ValueError, OverflowError, MemoryError) as error:  # an answer that cannot be written
            _send(answers, {"id": request["id"], "ok": False, "kind": "unreadable",
                            "message": "the answer could not be sent ({})".format(type(error).__name__)})


def _layer(install, *args, **kwargs):
    """Run one layer's installer; its result, or the error that stopped it as text (never a silent downgrade)."""
    try:
        return install(*args, **kwargs)
    except Exception as error:
        return "{}: {}".format(type(error).__name__, error)


def _load_confine(folder):
    spec = importlib.util.spec_from_file_location("mmlab_grading_confine", os.path.join(folder, "_confine.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


if __name__ == "__main__":
    main()
