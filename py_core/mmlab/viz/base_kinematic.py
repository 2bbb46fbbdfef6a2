"""What a ``base_kinematic`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

from .meshcat import scene_to_meshcat
from .scene import base_drive_scene, base_tracking_scene
from .views import SERIES_DECIMALS, curve, line_view, path, path_view, value_item

METRIC_LABELS = {
    "turning_radius_predicted": ("turning radius predicted from the rates", "m"),
    "turning_radius_measured": ("turning radius fitted to the path", "m"),
    "tracking_error_rms": ("RMS position error", "m"),
    "tracking_error_max": ("largest position error", "m"),
    "tracking_error_final": ("final position error", "m"),
    "settle_time": ("settles into 1 cm / 0.01 rad at", "s"),
}


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The base on its reference: 3D view, the robot-frame errors, the path, the result (or, open loop, the
    drive: :func:`drive_payload`)."""
    if scenario.values["controller"]["type"] == "track_rates":
        return drive_payload(scenario, trace, export_scene)
    series, units = trace.flat_columns(SERIES_DECIMALS)
    m = trace.metrics
    views = {
        "3d": {"type": "meshcat", "caption": "The base (grey body, dark tracks, orange nose) and the reference robot "
                                             "(red outline) on the reference path (red); the base's path in teal."},
        "errors": line_view("Tracking errors", [
            curve("e1", "e1 along", "m"), curve("e2", "e2 lateral", "m"), curve("e3", "e3 heading", "rad", "right")],
            caption="The errors in the robot's frame, eq. (7.6): e1 along the heading, e2 to the left, e3 the "
                    "heading error (right axis)."),
        "path": path_view("Path, top view", [path("x_r", "y_r", "reference", "reference"),
                                             path("x", "y", "base", "robot")],
                          caption="The base's path (x, y) and the reference path (dashed) seen from above."),
        "metrics": {"type": "values", "title": "Result", "items": [
            value_item("tracking_error_final", "final position error", m["tracking_error_final"], "m"),
            value_item("heading_error_final", "final heading error", m["heading_error_final"], "rad"),
            value_item("tracking_error_rms", "RMS position error", m["tracking_error_rms"], "m"),
            value_item("settle_time", "settles into 1 cm / 0.01 rad at", m["settle_time"], "s")]},
    }
    return {"series": series, "units": units, "metrics": m, "status": trace.status,
            "meshcat": export_scene(base_tracking_scene(scenario.values["robot"], trace)),
            "views": views, "default_views": ["3d", "metrics", "errors", "path"]}


SHAPES = {"circle": "a circle", "straight": "a straight line", "still": "a turn in place", "at rest": "at rest"}


def _radius_item(key, label, value, shape):
    """A radius, or the words for a path that has none (a straight line; nothing for a base at rest)."""
    if value is None:
        words = "none: a straight line" if shape == "straight" else "none"
        return {"key": key, "label": label, "value": words, "unit": ""}
    return value_item(key, label, value, "m")


def drive_payload(scenario, trace, export_scene=scene_to_meshcat):
    """An open-loop drive: 3D view, the path, the pose over time, and the measured path beside the prediction."""
    series, units = trace.flat_columns(SERIES_DECIMALS)
    # shown to a nanometre (the fit's rounding, 1e-14 m, would print as noise); trace.metrics keep every digit
    m = {key: round(value, 9) if isinstance(value, float) else value for key, value in trace.metrics.items()}
    shape = m["path_shape"]
    views = {
        "3d": {"type": "meshcat", "caption": "The base (grey body, dark tracks, orange nose) driven by constant "
                                             "sprocket rates from the origin, heading along +x; its path in teal."},
        "path": path_view("Path, top view", [path("x", "y", "base", "robot")],
                          caption="The path of the axle midpoint (x, y) seen from above."),
        "pose": line_view("Pose", [curve("x", "x", "m"), curve("y", "y", "m"), curve("theta", "θ", "rad", "right")],
                          caption="The position x, y and the heading θ (right axis) over time."),
        "metrics": {"type": "values", "title": "Predicted and measured", "items": [
            value_item("v", "v = r (φ̇_R + φ̇_L) / 2", m["v"], "m/s"),
            value_item("omega", "ω = r (φ̇_R − φ̇_L) / W", m["omega"], "rad/s"),
            _radius_item("turning_radius_predicted", "R predicted, (W/2)(φ̇_R + φ̇_L)/(φ̇_R − φ̇_L)",
                         m["turning_radius_predicted"], "at rest" if shape == "at rest" else "straight"),
            {"key": "path_shape", "label": "path driven", "value": SHAPES[shape], "unit": ""},
            _radius_item("turning_radius_measured", "R measured (circle fitted to the path; + left)",
                         m["turning_radius_measured"], shape),
            value_item("centre_x_measured", "centre x measured", m["centre_x_measured"], "m")
            if m["centre_x_measured"] is not None else {"key": "centre_x_measured", "label": "centre x measured",
                                                          "value": "none", "unit": ""},
            value_item("centre_y_measured", "centre y measured", m["centre_y_measured"], "m")
            if m["centre_y_measured"] is not None else {"key": "centre_y_measured", "label": "centre y measured",
                                                          "value": "none", "unit": ""},
            value_item("heading_final", "final heading θ", m["heading_final"], "rad")]},
    }
    return {"series": series, "units": units, "metrics": trace.metrics, "status": trace.status,
            "meshcat": export_scene(base_drive_scene(scenario.values["robot"], trace)),
            "views": views, "default_views": ["3d", "metrics", "path"]}
