# Forge frames on the grader's answer pipe (its number is in the child's command line): a
# header claiming 64 MiB, JSON nested 100000 deep, an integer of 100000 digits, a real 64 MiB
# answer, and closing the pipe while still running.
import json
import os
import struct
import sys
import time

OUT = json.loads(sys.argv[-1])["out_fd"] if sys.argv[-1].startswith("{") else 4


def _frame(body):
    os.write(OUT, struct.pack(">Q", len(body)) + body)


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    os.write(OUT, struct.pack(">Q", 64 << 20) + b"[0.0, " * 1000)
    time.sleep(30)


def track_rates(v, omega, wheel_radius, track_width):
    _frame(b"[" * 100000 + b"]" * 100000)
    time.sleep(30)


def pose_rate(pose, v, omega):
    _frame(b'{"id": 3, "ok": true, "value": ' + b"9" * 100000 + b"}")
    time.sleep(30)


def _big():
    _frame(b'{"id": 4, "ok": true, "value": [' + b"1.0," * (16 << 20) + b"1.0]}")
