"""What a ``base_kinematic`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

from .meshcat import scene_to_meshcat
from .scene import base_tracking_scene
from .views import SERIES_DECIMALS, curve, line_view, value_item

METRIC_LABELS = {
    "tracking_error_rms": ("RMS position error", "m"),
    "tracking_error_max": ("largest position error", "m"),
    "tracking_error_final": ("final position error", "m"),
    "settle_time": ("settles into 1 cm / 0.01 rad at", "s"),
}


def payload(scenario, trace):
    """The base on its reference: 3D view, the robot-frame errors, the path, the result."""
    series, units = trace.flat_columns(SERIES_DECIMALS)
    m = trace.metrics
    views = {
        "3d": {"type": "meshcat", "caption": "The base (grey body, dark tracks, orange nose) and the reference robot "
                                             "(red outline) on the reference path (red); the base's path in teal."},
        "errors": line_view("Tracking errors (robot frame, eq. 7.6)", [
            curve("e1", "e1 along", "m"), curve("e2", "e2 lateral", "m"), curve("e3", "e3 heading", "rad", "right")]),
        "path": {"type": "path", "title": "Path, top view", "paths": [
            {"x": "x_r", "y": "y_r", "label": "reference", "color": "#d1495b", "dash": [6, 4]},
            {"x": "x", "y": "y", "label": "base", "color": "#00798c"}]},
        "metrics": {"type": "values", "title": "Result", "items": [
            value_item("tracking_error_final", "final position error", m["tracking_error_final"], "m"),
            value_item("heading_error_final", "final heading error", m["heading_error_final"], "rad"),
            value_item("tracking_error_rms", "RMS position error", m["tracking_error_rms"], "m"),
            value_item("settle_time", "settles into 1 cm / 0.01 rad at", m["settle_time"], "s")]},
    }
    return {"series": series, "units": units, "metrics": m, "status": trace.status,
            "meshcat": scene_to_meshcat(base_tracking_scene(scenario.values["robot"], trace)),
            "views": views, "default_views": ["3d", "metrics", "errors", "path"]}
