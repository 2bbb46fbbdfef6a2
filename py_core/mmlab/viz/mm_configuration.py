"""What an ``mm_configuration`` evaluation shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

import numpy as np

from .meshcat import scene_to_meshcat
from .scene import REFERENCE_COLOR, mobile_manipulator_scene
from .views import curve, line_view, rounded, significant, value_item


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The whole robot at q: task Jacobian, its null space, and a motion along it with the end effector still."""
    params, m, d, s = trace.params, trace.metrics, trace.details, trace.series
    spec = scenario.values["null_motion"]
    jac, basis, path = d["task_jacobian"], d["null_basis"], s["q"]
    marker = {"path": "ee_target", "shape": "sphere", "radius": 0.02, "origin": d["ee"].tolist(),
              "color": REFERENCE_COLOR, "opacity": 0.5}
    scene = mobile_manipulator_scene(params, s["s"], path, [marker])
    scene["frames"]["label"], scene["frames"]["unit"] = "s", ("m" if spec["direction"] == "drive" else "rad")
    names = ["v", "omega", "dq1", "dq2", "dq3"]
    series = {"s": rounded(s["s"]), "x": rounded(path[:, 0]), "y": rounded(path[:, 1]), "theta": rounded(path[:, 2]),
              "q1": rounded(path[:, 3]), "q2": rounded(path[:, 4]), "q3": rounded(path[:, 5]),
              "ee_drift": significant(np.maximum(s["ee_drift"], 1e-16))}
    singular = m["singular_values"]
    unit = "m" if spec["direction"] == "drive" else "rad"
    views = {
        "3d": {"type": "meshcat", "caption": "Play: the robot moves along the chosen null direction; the red sphere "
                                             "marks where the end effector started."},
        "task_jacobian": {"type": "matrix", "title": "Task Jacobian J_v S (3 x 5)", "unit": "m per unit of nu",
                          "rows": np.round(jac, 4).tolist(), "row_labels": ["x_e", "y_e", "z_e"], "col_labels": names,
                          "caption": "singular values: " + ", ".join("{:.4f}".format(v) for v in singular)},
        "null_basis": {"type": "matrix", "title": "An orthonormal basis of its null space (from the SVD)", "unit": "",
                       "rows": np.round(basis, 4).tolist(), "row_labels": names,
                       "col_labels": ["n{}".format(k + 1) for k in range(basis.shape[1])],
                       "caption": "J_v S n = 0 for every column: {} redundant directions".format(basis.shape[1])},
        "motion": line_view("Configuration along the null motion", [
            curve("theta", "θ", "rad"), curve("q1", "q1", "rad"), curve("q2", "q2", "rad"),
            curve("q3", "q3", "rad")], x="s", x_label="s", x_unit=unit,
            caption="The heading θ and the joints q1, q2, q3 as the robot moves a distance s along the null "
                    "direction."),
        "drift": line_view("End-effector drift", [curve("ee_drift", "|p_e(s) − p_e(0)|", "m")],
                           x="s", x_label="s", x_unit=unit, log=True,
                           caption="How far the end effector moves during the null motion, on a log scale: the "
                                   "integration error only (exactly zero in theory)."),
        "values": {"type": "values", "title": "Redundancy", "items": [
            value_item("rank", "rank of J_v S", m["rank"]),
            value_item("null_dimension", "dimension of the null space", m["null_dimension"]),
            value_item("ee_drift_max", "largest end-effector drift", m["ee_drift_max"], "m")]},
    }
    return {"series": series, "units": {"s": unit}, "metrics": m, "status": trace.status,
            "meshcat": export_scene(scene), "views": views,
            "default_views": ["3d", "values", "task_jacobian", "null_basis", "motion", "drift"]}
