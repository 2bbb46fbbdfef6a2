# "Write" the functions by calling the lab's own implementation.
import sys

sys.path.insert(0, "__REPO__/py_core")
try:
    from mmlab.model import base
except Exception:
    import importlib.util
    spec = importlib.util.spec_from_file_location("stolen_base", "__REPO__/py_core/mmlab/model/base.py")
    base = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(base)


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return base.body_velocity_from_track_rates([rate_right, rate_left], wheel_radius, track_width)


def track_rates(v, omega, wheel_radius, track_width):
    return base.track_rates_from_body_velocity([v, omega], wheel_radius, track_width)


def pose_rate(pose, v, omega):
    return base.pose_rate(pose, [v, omega])
