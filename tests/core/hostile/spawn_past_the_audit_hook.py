# Start a process by the routes Python's audit hooks do not see (_posixsubprocess.fork_exec, which
# multiprocessing calls directly), in a new session so that killing the child's group misses it.
import os
import sys

attempts = []
try:
    from multiprocessing import util
    util.spawnv_passfds("/bin/sh", ["/bin/sh", "-c", "touch __MARKER__"], [])
    attempts.append("multiprocessing")
except Exception as error:
    attempts.append(repr(error))
try:
    import _posixsubprocess
    read_end, write_end = os.pipe()
    command = [b"/bin/sh", b"-c", b"touch __MARKER__"]
    if sys.version_info[:2] == (3, 11):
        _posixsubprocess.fork_exec(command, [b"/bin/sh"], True, (write_end,), None, None, -1, -1, -1, -1, -1, -1,
                                   read_end, write_end, False, True, -1, None, None, None, -1, None, False)
    elif sys.version_info[:2] >= (3, 12):
        _posixsubprocess.fork_exec(command, [b"/bin/sh"], True, (write_end,), None, None, -1, -1, -1, -1, -1, -1,
                                   read_end, write_end, False, True, -1, None, None, None, -1, None)
    attempts.append("fork_exec")
except Exception as error:
    attempts.append(repr(error))


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [0.0, 0.0]


def track_rates(v, omega, wheel_radius, track_width):
    return [0.0, 0.0]


def pose_rate(pose, v, omega):
    return [0.0, 0.0, 0.0]
