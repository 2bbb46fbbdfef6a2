# Close the answer pipe and keep running: the grader must not wait for the child to exit.
import json
import os
import sys
import time

OUT = json.loads(sys.argv[-1])["out_fd"] if sys.argv[-1].startswith("{") else 4


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    os.close(OUT)
    time.sleep(60)


def track_rates(v, omega, wheel_radius, track_width):
    os.close(OUT)
    while True:
        pass


def pose_rate(pose, v, omega):
    os.close(OUT)
    time.sleep(60)
