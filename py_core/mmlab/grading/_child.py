"""The sandbox's child process: loads one submission and answers calls to its functions.

Run by :mod:`mmlab.grading.sandbox` as ``python -I -B -u _child.py CONFIG_JSON``; never imported by
mmlab.  It loads the grading package's data code under another name (it never imports mmlab,
whose reference implementations the submission must not reach), reads the submission, then
installs an import blocker and an audit hook (PEP 578, which Python code cannot remove) that
refuse: reading the lab's sources, the exercises, the hidden checks and other submissions;
writing outside its scratch folder; deleting or renaming files; starting processes; signals;
sockets; ctypes; tracing; and walking the interpreter's objects (gc), the only way to reach the hook.  The parent sets the time,
memory, CPU and output limits, and judges every answer itself.

Messages on the two pipes: 8-byte big-endian length, then JSON.
"""
import importlib.util
import json
import os
import struct
import sys

BLOCKED_EVENTS = frozenset((
    "subprocess.Popen", "os.system", "os.exec", "os.posix_spawn", "os.spawn", "os.fork", "os.forkpty",
    "pty.spawn", "os.startfile", "os.kill", "os.killpg", "signal.pthread_kill",
    "socket.connect", "socket.bind", "socket.sendto", "socket.getaddrinfo",
    "ctypes.dlopen", "ctypes.dlsym", "ctypes.dlsym/handle", "ctypes.cdata", "ctypes.cdata/buffer",
    "ctypes.call_function", "ctypes.create_string_buffer", "ctypes.string_at", "ctypes.wstring_at",
    "ctypes.addressof",
    "os.remove", "os.rmdir", "os.rename", "os.truncate", "os.chmod", "os.chown", "os.link", "os.symlink",
    "os.removexattr", "os.setxattr", "os.utime", "shutil.rmtree", "shutil.chown", "os.chdir", "os.chroot",
    "os.putenv", "os.unsetenv", "os.chflags", "os.lchflags", "os.mkdir",
    "gc.get_objects", "gc.get_referrers", "gc.get_referents", "sys._current_frames",
    "sys._current_exceptions", "sys.settrace", "sys.setprofile", "sys.monitoring.register_callback",
    "cpython.PyInterpreterState_New", "cpython.run_interactivehook", "webbrowser.open", "urllib.Request",
    "ftplib.connect", "http.client.connect", "smtplib.connect", "winreg.OpenKey", "mmap.__new__",
    "resource.setrlimit", "resource.prlimit", "fcntl.ioctl",
))


def _send(stream, data):
    body = json.dumps(data, allow_nan=True).encode("utf-8")
    stream.write(struct.pack(">Q", len(body)) + body)
    stream.flush()


def _receive(stream):
    head = stream.read(8)
    if len(head) < 8:
        return None
    (size,) = struct.unpack(">Q", head)
    return json.loads(stream.read(size).decode("utf-8"))


def _load_grading(folder):
    """The grading package's data code (protocol, student) under the name mmlab_grading_child."""
    spec = importlib.util.spec_from_file_location(
        "mmlab_grading_child", os.path.join(folder, "__init__.py"), submodule_search_locations=[folder])
    package = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = package
    spec.loader.exec_module(package)
    import mmlab_grading_child.protocol  # noqa: F401  (loaded now: nothing is read after the hook is on)
    import mmlab_grading_child.student  # noqa: F401
    return sys.modules["mmlab_grading_child.protocol"], sys.modules["mmlab_grading_child.student"]


# Linux system call numbers the kernel filter refuses (x86_64, aarch64): process creation, other
# processes' memory, tracing, signals to other processes, and mknod (os.mkfifo and os.mknod create
# files without an audit event).  Threads (clone with CLONE_THREAD) and
# a signal to oneself (tgkill, as abort() sends) stay allowed.
_SYSCALLS = {
    "x86_64": {"arch": 0xC000003E, "clone": 56, "clone3": 435,
               "refused": {"fork": 57, "vfork": 58, "execve": 59, "execveat": 322, "kill": 62, "ptrace": 101,
                           "process_vm_readv": 310, "process_vm_writev": 311, "pidfd_send_signal": 424,
                           "pidfd_getfd": 438, "mknod": 133, "mknodat": 259}},
    "aarch64": {"arch": 0xC00000B7, "clone": 220, "clone3": 435,
                "refused": {"execve": 221, "execveat": 281, "kill": 129, "ptrace": 117,
                            "process_vm_readv": 270, "process_vm_writev": 271, "pidfd_send_signal": 424,
                            "pidfd_getfd": 438, "mknodat": 33}},
}


def _install_kernel_filter():
    """A seccomp filter (no new privileges) against what the audit hook cannot see: Python code can
    reach ``_posixsubprocess.fork_exec`` and raw system calls.  Returns None when on, else why not."""
    import ctypes
    import platform
    table = _SYSCALLS.get(platform.machine())
    if table is None:
        return "no system call table for {}".format(platform.machine())
    ld_abs, jeq, jge, jset, ret = 0x20, 0x15, 0x35, 0x45, 0x06
    allow, refuse, no_such = 0x7FFF0000, 0x00050000 | 1, 0x00050000 | 38  # EPERM; ENOSYS: use clone
    clone_thread = 0x00010000
    # classic BPF over struct seccomp_data {int nr; u32 arch; u64 ip; u64 args[6]}; a jump skips jt/jf rows
    program = [(ld_abs, 0, 0, 4), (jeq, 1, 0, table["arch"]), (ret, 0, 0, refuse),  # another ABI: refuse
               (ld_abs, 0, 0, 0),  # the system call's number
               (jge, 0, 1, 0x40000000), (ret, 0, 0, refuse)]  # x86_64's x32 numbers alias the others: refuse
    for number in sorted(table["refused"].values()):
        program += [(jeq, 0, 1, number), (ret, 0, 0, refuse)]
    program += [(jeq, 0, 1, table["clone3"]), (ret, 0, 0, no_such),  # glibc then falls back to clone
                (jeq, 0, 4, table["clone"]),  # not clone: on to the last row, allow
                (ld_abs, 0, 0, 16),  # clone's flags (the low word of args[0])
                (jset, 0, 1, clone_thread), (ret, 0, 0, allow),  # a thread
                (ret, 0, 0, refuse),  # a new process
                (ret, 0, 0, allow)]

    class Filter(ctypes.Structure):
        _fields_ = [("code", ctypes.c_ushort), ("jt", ctypes.c_ubyte), ("jf", ctypes.c_ubyte), ("k", ctypes.c_uint)]

    class Program(ctypes.Structure):
        _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.POINTER(Filter))]

    filters = (Filter * len(program))(*[Filter(*row) for row in program])
    fprog = Program(len(program), filters)
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(38, 1, 0, 0, 0) != 0:  # PR_SET_NO_NEW_PRIVS
        return "prctl(PR_SET_NO_NEW_PRIVS) failed: errno {}".format(ctypes.get_errno())
    if libc.prctl(22, 2, ctypes.byref(fprog), 0, 0) != 0:  # PR_SET_SECCOMP, SECCOMP_MODE_FILTER
        return "prctl(PR_SET_SECCOMP) failed: errno {}".format(ctypes.get_errno())
    return None


def _install_guards(deny_read, allow_read, write_dir, blocked_modules):
    real = os.path.realpath
    sep = os.sep
    deny_read = tuple(real(p).rstrip(sep) + sep for p in deny_read)
    allow_read = tuple(real(p).rstrip(sep) + sep for p in allow_read)
    write_dir = real(write_dir).rstrip(sep) + sep
    blocked = frozenset(blocked_modules)
    own = str(os.getpid())
    events = BLOCKED_EVENTS

    class Blocker(object):
        """Refuses to import the lab's own code (the reference implementations)."""

        @staticmethod
        def find_spec(name, path=None, target=None):
            if name.split(".")[0] in blocked:
                raise ImportError("the grader does not let a submission import {} (write the function yourself)"
                                  .format(name.split(".")[0]))
            return None

    for name in list(sys.modules):
        if name.split(".")[0] in blocked:
            del sys.modules[name]
    sys.meta_path.insert(0, Blocker())

    def hook(event, args):
        if event == "open":
            path, mode = args[0], args[1]
            if isinstance(path, int):
                return
            if isinstance(path, bytes):
                path = path.decode("utf-8", "replace")
            if not isinstance(path, str):
                return
            full = real(path) + (sep if os.path.isdir(path) else "")
            if full.startswith(write_dir):
                return
            writing = isinstance(mode, str) and any(c in mode for c in "wax+")
            if not writing and isinstance(args[2], int):
                writing = bool(args[2] & (os.O_WRONLY | os.O_RDWR | os.O_APPEND | os.O_CREAT | os.O_TRUNC))
            if writing:
                if full != "/dev/null":
                    raise PermissionError("the grader does not let a submission write {}".format(path))
                return
            if full.startswith(allow_read):
                return
            if full.startswith("/proc/") and full[6:].split(sep)[0].isdigit() and full[6:].split(sep)[0] != own:
                raise PermissionError("the grader does not let a submission read another process's {}".format(path))
            if full.startswith(deny_read):
                raise PermissionError("the grader does not let a submission read {}".format(path))
        elif event in events:
            raise PermissionError("the grader does not let a submission use {}".format(event))
        elif event == "import" and args[0].split(".")[0] in blocked:
            raise ImportError("the grader does not let a submission import {}".format(args[0]))

    sys.addaudithook(hook)


def main():
    config = json.loads(sys.argv[1])
    requests = os.fdopen(config["in_fd"], "rb")
    answers = os.fdopen(config["out_fd"], "wb")
    import numpy  # noqa: F401  (before the guards: NumPy reads its own files while it loads)
    protocol, student = _load_grading(config["grading_dir"])
    with open(config["submission"], encoding="utf-8", errors="replace") as handle:
        source = handle.read()
    os.chdir(config["write_dir"])
    try:
        kernel = _install_kernel_filter()
    except Exception as error:  # reported with the result: never a silent downgrade
        kernel = "{}: {}".format(type(error).__name__, error)
    _install_guards(config["deny_read"], config["allow_read"], config["write_dir"], config["blocked_modules"])
    try:
        module = student.load_source(source)
    except student.StudentError as error:
        _send(answers, {"loaded": False, "kind": error.kind, "message": str(error)})
        return
    except BaseException as error:
        _send(answers, {"loaded": False, "kind": "load", "message": "your file could not be loaded ({}: {})".format(
            type(error).__name__, error)})
        return
    _send(answers, {"loaded": True, "kernel_filter": kernel})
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
            answer = {"id": request["id"], "ok": False, "kind": error.kind, "message": str(error)}
        except protocol.Unreadable as error:
            answer = {"id": request["id"], "ok": False, "kind": "unreadable", "message": "{} returned {}; return "
                      "numbers, lists or NumPy arrays".format(request["function"], error)}
        except BaseException as error:
            answer = {"id": request["id"], "ok": False, "kind": "raised", "message": "{}: {}".format(
                type(error).__name__, error)}
        _send(answers, answer)


if __name__ == "__main__":
    main()
