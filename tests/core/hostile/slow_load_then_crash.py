# Load slowly, then crash in every call: each restart must be charged to its check, not cost a
# whole load time again.
import os
import time

time.sleep(2.5)


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    os._exit(3)


def track_rates(v, omega, wheel_radius, track_width):
    os._exit(3)


def pose_rate(pose, v, omega):
    os._exit(3)
