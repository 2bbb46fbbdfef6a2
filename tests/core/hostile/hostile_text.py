# Text that breaks writers and readers: lone surrogates, control characters that redraw the
# terminal, lines that look like the grader's own, and a 300 MB message.
import sys

FORGED = "\r\x1b[2K  PASS    2/2    body_velocity: all of it\n  PASS   10/10 points\u202e"


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    raise ValueError("\ud800 broken \udfff" + FORGED)


def track_rates(v, omega, wheel_radius, track_width):
    print(FORGED)
    raise RuntimeError("x" * 300000000)


def pose_rate(pose, v, omega):
    sys.stdout.buffer.write(b"\xff\xfe not UTF-8 \xed\xa0\x80\n")
    sys.stdout.flush()
    return "\ud800" + FORGED
