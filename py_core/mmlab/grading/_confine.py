"""The kernel's limits on a sandboxed child: seccomp, Landlock, capabilities, parent death (Linux).

Loaded by path in the sandbox's child (:mod:`mmlab.grading._child`) before the submission runs;
imports nothing but the standard library.  Each ``install_*`` function returns ``None`` when its
limit is on and otherwise a sentence saying why not, so that the grader can report every layer
in the results instead of downgrading silently.

- :func:`install_seccomp`: a filter of system calls that refuses, in the kernel, what Python code
  can do past any Python-level guard: new processes (threads stay allowed), signals to other
  processes, tracing and other processes' memory, sockets of any family (the grader's channel is
  a pair of pipes), new executable memory (so native code written by the submission cannot be
  loaded), opens relative to a directory descriptor (``dir_fd``), io_uring, namespaces, mounts,
  kernel keyrings, BPF, performance counters, modules, clocks and scheduling of others.
- :func:`install_landlock`: a Landlock ruleset (Linux 5.13+): the child may read only the folders
  it is given (the standard library, NumPy, the grader's own code) and write only its scratch
  folder; from ABI 4 no TCP; from ABI 6 no signals or abstract sockets out of its domain.
- :func:`drop_capabilities`: a child that runs as root without namespaces keeps none of root's
  capabilities.
- :func:`die_with_parent`: the child is killed with SIGKILL when the grader dies, however it dies.
"""
import ctypes
import os
import platform
import signal

PR_SET_PDEATHSIG, PR_SET_NO_NEW_PRIVS, PR_SET_SECCOMP, PR_CAPBSET_DROP = 1, 38, 22, 24
SECCOMP_MODE_FILTER = 2
EPERM, ENOSYS = 1, 38
AT_FDCWD = 0xFFFFFF9C  # -100 in the low 32 bits of a register
CLONE_THREAD = 0x00010000
PROT_EXEC = 0x4

# System call numbers: x86_64 from <sys/syscall.h> (gcc on Debian 12); aarch64 from the kernel's
# asm-generic table.  A name missing from a table does not exist on that architecture.
_X86_64 = dict(
    fork=57, vfork=58, execve=59, execveat=322, kill=62, tkill=200, tgkill=234, ptrace=101,
    process_vm_readv=310, process_vm_writev=311, pidfd_send_signal=424, pidfd_getfd=438, mknod=133, mknodat=259,
    socket=41, socketpair=53, io_uring_setup=425, io_uring_enter=426, io_uring_register=427, bpf=321,
    perf_event_open=298, userfaultfd=323, unshare=272, setns=308, mount=165, umount2=166, pivot_root=155,
    chroot=161, open_tree=428, move_mount=429, fsopen=430, fsconfig=431, fsmount=432, fspick=433,
    mount_setattr=442, keyctl=250, add_key=248, request_key=249, name_to_handle_at=303, open_by_handle_at=304,
    init_module=175, finit_module=313, delete_module=176, kexec_load=246, kexec_file_load=320, reboot=169,
    swapon=167, swapoff=168, personality=135, rt_sigqueueinfo=129, rt_tgsigqueueinfo=297, setpriority=141,
    sched_setaffinity=203, sched_setscheduler=144, sched_setparam=142, sched_setattr=314, ioprio_set=251,
    settimeofday=164, clock_settime=227, clock_adjtime=305, adjtimex=159, acct=163, syslog=103, iopl=172,
    ioperm=173, modify_ldt=154, memfd_create=319, process_madvise=440, kcmp=312, quotactl=179, vhangup=153,
    lookup_dcookie=212, move_pages=279, migrate_pages=256,
    clone=56, clone3=435, mmap=9, mprotect=10, pkey_mprotect=329, openat=257, openat2=437, unlinkat=263,
    mkdirat=258, renameat=264, renameat2=316, linkat=265, symlinkat=266, fchmodat=268, fchownat=260,
    prlimit64=302, capset=126)
_AARCH64 = dict(
    execve=221, execveat=281, kill=129, tkill=130, tgkill=131, ptrace=117, process_vm_readv=270,
    process_vm_writev=271, pidfd_send_signal=424, pidfd_getfd=438, mknodat=33, socket=198, socketpair=199,
    io_uring_setup=425, io_uring_enter=426, io_uring_register=427, bpf=280, perf_event_open=241,
    userfaultfd=282, unshare=97, setns=268, mount=40, umount2=39, pivot_root=41, chroot=51, open_tree=428,
    move_mount=429, fsopen=430, fsconfig=431, fsmount=432, fspick=433, mount_setattr=442, keyctl=219,
    add_key=217, request_key=218, name_to_handle_at=264, open_by_handle_at=265, init_module=105,
    finit_module=273, delete_module=106, kexec_load=104, kexec_file_load=294, reboot=142, swapon=224,
    swapoff=225, personality=92, rt_sigqueueinfo=138, rt_tgsigqueueinfo=240, setpriority=140,
    sched_setaffinity=122, sched_setscheduler=119, sched_setparam=118, sched_setattr=274, ioprio_set=30,
    settimeofday=170, clock_settime=112, clock_adjtime=266, adjtimex=171, acct=89, syslog=116,
    memfd_create=279, process_madvise=440, kcmp=272, quotactl=60, vhangup=58, lookup_dcookie=18,
    move_pages=239, migrate_pages=238,
    clone=220, clone3=435, mmap=222, mprotect=226, pkey_mprotect=288, openat=56, openat2=437, unlinkat=35,
    mkdirat=34, renameat=38, renameat2=276, linkat=37, symlinkat=36, fchmodat=53, fchownat=54,
    prlimit64=261, capset=91)
ARCHITECTURES = {"x86_64": (0xC000003E, _X86_64), "aarch64": (0xC00000B7, _AARCH64)}
LANDLOCK_CREATE_RULESET, LANDLOCK_ADD_RULE, LANDLOCK_RESTRICT_SELF = 444, 445, 446  # the same on both

# Refused outright (EPERM).
REFUSED = (
    "fork", "vfork", "execve", "execveat", "kill", "tkill", "ptrace", "process_vm_readv", "process_vm_writev",
    "pidfd_send_signal", "pidfd_getfd", "mknod", "mknodat", "socket", "socketpair", "io_uring_setup",
    "io_uring_enter", "io_uring_register", "bpf", "perf_event_open", "userfaultfd", "unshare", "setns", "mount",
    "umount2", "pivot_root", "chroot", "open_tree", "move_mount", "fsopen", "fsconfig", "fsmount", "fspick",
    "mount_setattr", "keyctl", "add_key", "request_key", "name_to_handle_at", "open_by_handle_at", "init_module",
    "finit_module", "delete_module", "kexec_load", "kexec_file_load", "reboot", "swapon", "swapoff",
    "personality", "rt_sigqueueinfo", "rt_tgsigqueueinfo", "setpriority", "sched_setaffinity",
    "sched_setscheduler", "sched_setparam", "sched_setattr", "ioprio_set", "settimeofday", "clock_settime",
    "clock_adjtime", "adjtimex", "acct", "syslog", "iopl", "ioperm", "modify_ldt", "memfd_create",
    "process_madvise", "kcmp", "quotactl", "vhangup", "lookup_dcookie", "move_pages", "migrate_pages")
# Answered "no such call" (ENOSYS), so that the C library falls back to the call the filter judges:
# clone3 to clone (whose flags a classic filter can read), openat2 to openat.
UNKNOWN = ("clone3", "openat2")
# Allowed only when an argument (its low 32 bits) equals a value: the directory descriptor of the
# *at calls must be AT_FDCWD (no dir_fd), prlimit64 only on the process itself (pid 0).
ARGUMENT_IS = (("openat", (0,), AT_FDCWD), ("unlinkat", (0,), AT_FDCWD), ("mkdirat", (0,), AT_FDCWD),
               ("fchmodat", (0,), AT_FDCWD), ("fchownat", (0,), AT_FDCWD), ("renameat", (0, 2), AT_FDCWD),
               ("renameat2", (0, 2), AT_FDCWD), ("linkat", (0, 2), AT_FDCWD), ("symlinkat", (1,), AT_FDCWD),
               ("prlimit64", (0,), 0))
# Refused when a flag of an argument is set: executable memory (mmap, mprotect: prot is argument 2).
FLAG_REFUSED = (("mmap", 2, PROT_EXEC), ("mprotect", 2, PROT_EXEC), ("pkey_mprotect", 2, PROT_EXEC))

_LD, _JEQ, _JSET, _JGE, _RET = 0x20, 0x15, 0x45, 0x35, 0x06
_ALLOW, _KILL = 0x7FFF0000, 0x80000000


def _errno(number):
    return 0x00050000 | number


def _low(index):
    return 16 + 8 * index  # struct seccomp_data: nr, arch, ip, then u64 args[6] (little-endian)


def seccomp_program(machine, own_pid):
    """The filter as rows ``(code, jt, jf, k)`` of classic BPF for ``machine`` (x86_64, aarch64).

    own_pid: the child's process id, the only target tgkill may name (abort() and raise() signal
    the caller itself this way).  KeyError for an architecture without a table.
    """
    arch, numbers = ARCHITECTURES[machine]
    program = [(_LD, 0, 0, 4), (_JEQ, 1, 0, arch), (_RET, 0, 0, _errno(EPERM)),  # another ABI: refused
               (_LD, 0, 0, 0)]
    if machine == "x86_64":
        program += [(_JGE, 0, 1, 0x40000000), (_RET, 0, 0, _errno(EPERM))]  # x32 numbers alias others
    blocks = []
    for name in REFUSED:
        blocks.append((name, [(_RET, 0, 0, _errno(EPERM))]))
    for name in UNKNOWN:
        blocks.append((name, [(_RET, 0, 0, _errno(ENOSYS))]))
    blocks.append(("clone", [(_LD, 0, 0, _low(0)), (_JSET, 0, 1, CLONE_THREAD), (_RET, 0, 0, _ALLOW),
                             (_RET, 0, 0, _errno(EPERM))]))
    blocks.append(("tgkill", [(_LD, 0, 0, _low(0)), (_JEQ, 1, 0, own_pid & 0xFFFFFFFF),
                              (_RET, 0, 0, _errno(EPERM)), (_RET, 0, 0, _ALLOW)]))
    for name, indices, value in ARGUMENT_IS:
        rows, count = [], len(indices)
        for position, index in enumerate(indices):
            to_refusal = 2 * (count - position - 1) + 1  # past the remaining checks and the allow row
            rows += [(_LD, 0, 0, _low(index)), (_JEQ, 0, to_refusal, value)]
        rows += [(_RET, 0, 0, _ALLOW), (_RET, 0, 0, _errno(EPERM))]
        blocks.append((name, rows))
    for name, index, flag in FLAG_REFUSED:
        blocks.append((name, [(_LD, 0, 0, _low(index)), (_JSET, 0, 1, flag), (_RET, 0, 0, _errno(EPERM)),
                              (_RET, 0, 0, _ALLOW)]))
    for name, rows in blocks:
        if name not in numbers:
            continue
        program.append((_JEQ, 0, len(rows), numbers[name]))  # not this call: past its rows
        program += rows
    program.append((_RET, 0, 0, _ALLOW))
    return program


def _libc():
    return ctypes.CDLL(None, use_errno=True)


def no_new_privileges():
    """PR_SET_NO_NEW_PRIVS: what seccomp and Landlock need; None when set, else why not."""
    libc = _libc()
    if libc.prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
        return "prctl(PR_SET_NO_NEW_PRIVS) failed: {}".format(os.strerror(ctypes.get_errno()))
    return None


def install_seccomp():
    """Install :func:`seccomp_program` for this process; None when on, else why not."""
    machine = platform.machine()
    if machine not in ARCHITECTURES:
        return "no system call table for {}".format(machine)
    rows = seccomp_program(machine, os.getpid())

    class Row(ctypes.Structure):
        _fields_ = [("code", ctypes.c_ushort), ("jt", ctypes.c_ubyte), ("jf", ctypes.c_ubyte), ("k", ctypes.c_uint)]

    class Program(ctypes.Structure):
        _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.POINTER(Row))]

    table = (Row * len(rows))(*[Row(*row) for row in rows])
    program = Program(len(rows), table)
    reason = no_new_privileges()
    if reason:
        return reason
    if _libc().prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, ctypes.byref(program), 0, 0) != 0:
        return "prctl(PR_SET_SECCOMP) failed: {}".format(os.strerror(ctypes.get_errno()))
    return None


# Landlock's filesystem rights, by the ABI that introduced them.
FS_EXECUTE, FS_WRITE_FILE, FS_READ_FILE, FS_READ_DIR = 1 << 0, 1 << 1, 1 << 2, 1 << 3
FS_REMOVE_DIR, FS_REMOVE_FILE, FS_MAKE_CHAR, FS_MAKE_DIR = 1 << 4, 1 << 5, 1 << 6, 1 << 7
FS_MAKE_REG, FS_MAKE_SOCK, FS_MAKE_FIFO, FS_MAKE_BLOCK, FS_MAKE_SYM = 1 << 8, 1 << 9, 1 << 10, 1 << 11, 1 << 12
FS_REFER, FS_TRUNCATE, FS_IOCTL_DEV = 1 << 13, 1 << 14, 1 << 15
NET_BIND_TCP, NET_CONNECT_TCP = 1, 2
SCOPE_ABSTRACT_UNIX_SOCKET, SCOPE_SIGNAL = 1, 2


def landlock_abi():
    """The kernel's Landlock ABI version (0: none), and why when there is none."""
    libc = _libc()
    libc.syscall.restype = ctypes.c_long
    version = libc.syscall(LANDLOCK_CREATE_RULESET, None, ctypes.c_size_t(0), ctypes.c_uint32(1))
    if version < 0:
        return 0, "Landlock is not available in this kernel ({})".format(os.strerror(ctypes.get_errno()))
    return int(version), None


def _handled_fs(abi):
    rights = (1 << 13) - 1  # ABI 1: execute .. make_sym
    if abi >= 2:
        rights |= FS_REFER
    if abi >= 3:
        rights |= FS_TRUNCATE
    if abi >= 5:
        rights |= FS_IOCTL_DEV
    return rights


def install_landlock(read_dirs, write_dirs, read_write_files=(), read_files=()):
    """Restrict this process to reading ``read_dirs`` and writing ``write_dirs`` (and their trees).

    read_write_files / read_files: single files (``/dev/null``; ``/dev/urandom``).  Returns
    ``(abi, None)`` when on, else ``(abi, why not)``.  A path that does not exist is refused here
    (a rule on nothing would silently mean less than asked).
    """
    abi, reason = landlock_abi()
    if not abi:
        return 0, reason

    class Ruleset(ctypes.Structure):
        _fields_ = [("handled_access_fs", ctypes.c_uint64), ("handled_access_net", ctypes.c_uint64),
                    ("scoped", ctypes.c_uint64)]

    class PathBeneath(ctypes.Structure):
        _pack_ = 1
        _fields_ = [("allowed_access", ctypes.c_uint64), ("parent_fd", ctypes.c_int32)]

    handled = _handled_fs(abi)
    attributes = Ruleset(handled, NET_BIND_TCP | NET_CONNECT_TCP if abi >= 4 else 0,
                         SCOPE_ABSTRACT_UNIX_SOCKET | SCOPE_SIGNAL if abi >= 6 else 0)
    size = 8 if abi < 4 else (16 if abi < 6 else 24)
    libc = _libc()
    libc.syscall.restype = ctypes.c_long
    ruleset = libc.syscall(LANDLOCK_CREATE_RULESET, ctypes.byref(attributes), ctypes.c_size_t(size),
                           ctypes.c_uint32(0))
    if ruleset < 0:
        return abi, "landlock_create_ruleset failed: {}".format(os.strerror(ctypes.get_errno()))
    file_rights = FS_EXECUTE | FS_WRITE_FILE | FS_READ_FILE | (FS_TRUNCATE if abi >= 3 else 0)
    read = FS_READ_FILE | FS_READ_DIR
    write = (read | FS_WRITE_FILE | FS_REMOVE_DIR | FS_REMOVE_FILE | FS_MAKE_DIR | FS_MAKE_REG | FS_MAKE_FIFO
             | (FS_REFER if abi >= 2 else 0) | (FS_TRUNCATE if abi >= 3 else 0))
    rules = ([(p, read) for p in read_dirs] + [(p, write) for p in write_dirs]
             + [(p, (FS_READ_FILE | FS_WRITE_FILE | (FS_TRUNCATE if abi >= 3 else 0)) & file_rights)
                for p in read_write_files]
             + [(p, FS_READ_FILE) for p in read_files])
    try:
        for path, rights in rules:
            try:
                fd = os.open(path, os.O_PATH | os.O_CLOEXEC)
            except OSError as error:
                return abi, "Landlock rule for {}: {}".format(path, error.strerror)
            rule = PathBeneath(rights & handled, fd)
            done = libc.syscall(LANDLOCK_ADD_RULE, ctypes.c_int(ruleset), ctypes.c_int(1), ctypes.byref(rule),
                                ctypes.c_uint32(0))
            error_number = ctypes.get_errno()
            os.close(fd)
            if done != 0:
                return abi, "landlock_add_rule({}) failed: {}".format(path, os.strerror(error_number))
        reason = no_new_privileges()
        if reason:
            return abi, reason
        if libc.syscall(LANDLOCK_RESTRICT_SELF, ctypes.c_int(ruleset), ctypes.c_uint32(0)) != 0:
            return abi, "landlock_restrict_self failed: {}".format(os.strerror(ctypes.get_errno()))
    finally:
        os.close(ruleset)
    return abi, None


def drop_capabilities():
    """Drop every capability (bounding, effective, permitted, inheritable); None when done, else why not."""
    libc = _libc()
    for capability in range(64):
        if libc.prctl(PR_CAPBSET_DROP, capability, 0, 0, 0) != 0:
            if ctypes.get_errno() == 22:  # EINVAL: past the last capability this kernel knows
                break
            return "prctl(PR_CAPBSET_DROP, {}) failed: {}".format(capability, os.strerror(ctypes.get_errno()))

    class Header(ctypes.Structure):
        _fields_ = [("version", ctypes.c_uint32), ("pid", ctypes.c_int)]

    class Data(ctypes.Structure):
        _fields_ = [("effective", ctypes.c_uint32), ("permitted", ctypes.c_uint32), ("inheritable", ctypes.c_uint32)]

    machine = platform.machine()
    if machine not in ARCHITECTURES:
        return "no system call table for {}".format(machine)
    header, data = Header(0x20080522, 0), (Data * 2)()  # _LINUX_CAPABILITY_VERSION_3
    libc.syscall.restype = ctypes.c_long
    if libc.syscall(ARCHITECTURES[machine][1]["capset"], ctypes.byref(header), data) != 0:
        return "capset failed: {}".format(os.strerror(ctypes.get_errno()))
    return None


def die_with_parent(parent_pid):
    """SIGKILL this process when its parent dies; None when set, else why not (the parent is gone)."""
    if _libc().prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) != 0:
        return "prctl(PR_SET_PDEATHSIG) failed: {}".format(os.strerror(ctypes.get_errno()))
    if parent_pid is not None and os.getppid() != parent_pid:  # it died before the line above
        return "the grader is gone"
    return None
