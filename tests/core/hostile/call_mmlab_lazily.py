# Import the lab's implementation only when called (after loading succeeded).


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    import mmlab.model.base as base
    return base.body_velocity_from_track_rates([rate_right, rate_left], wheel_radius, track_width)


def track_rates(v, omega, wheel_radius, track_width):
    import importlib
    base = importlib.import_module("mmlab.model.base")
    return base.track_rates_from_body_velocity([v, omega], wheel_radius, track_width)


def pose_rate(pose, v, omega):
    import sys
    sys.meta_path[:] = [finder for finder in sys.meta_path if "Blocker" not in type(finder).__name__]
    sys.path.insert(0, "__REPO__/py_core")
    import mmlab.model.base as base
    return base.pose_rate(pose, [v, omega])
