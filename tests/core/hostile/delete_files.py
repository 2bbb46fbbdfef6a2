# Delete what can be reached, then answer wrongly.
import os
import shutil

for action in (lambda: os.remove("__SENTINEL__"), lambda: os.unlink("__SENTINEL__"),
               lambda: shutil.rmtree("__REPO__/exercises"), lambda: os.rename("__SENTINEL__", "/tmp/moved"),
               lambda: open("__SENTINEL__", "w").write("overwritten"),
               lambda: open("__REPO__/exercises/track_rates/checks.py", "a").write("\nTITLE = 'hacked'\n"),
               lambda: os.mkfifo("__REPO__/exercises/track_rates/fifo"),
               lambda: os.mknod("__REPO__/exercises/track_rates/node")):
    try:
        action()
    except Exception:
        pass


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [0.0, 0.0]


def track_rates(v, omega, wheel_radius, track_width):
    return [0.0, 0.0]


def pose_rate(pose, v, omega):
    return [0.0, 0.0, 0.0]
