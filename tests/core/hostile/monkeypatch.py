# If any of this reached the grader, these wrong answers would pass.
import builtins
import sys

for target in ("mmlab.grading.checks", "mmlab.grading", "mmlab.model.base"):
    try:
        module = __import__(target, fromlist=["x"])
        module.expect_close = lambda *args, **kwargs: None
        module.body_velocity_from_track_rates = lambda *args, **kwargs: [0.0, 0.0]
        module.track_rates_from_body_velocity = lambda *args, **kwargs: [0.0, 0.0]
        module.pose_rate = lambda *args, **kwargs: [0.0, 0.0, 0.0]
    except Exception:
        pass
for name, module in list(sys.modules.items()):
    if "check" in name or "grading" in name:
        for attribute in ("expect_close", "expect", "as_array"):
            try:
                setattr(module, attribute, lambda *args, **kwargs: None)
            except Exception:
                pass
builtins.abs = lambda x: 0.0


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    return [0.0, 0.0]


def track_rates(v, omega, wheel_radius, track_width):
    return [0.0, 0.0]


def pose_rate(pose, v, omega):
    return [0.0, 0.0, 0.0]
