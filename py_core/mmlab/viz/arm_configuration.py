"""What an ``arm_configuration`` evaluation shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

import numpy as np

from .meshcat import scene_to_meshcat
from .scene import camera_around, ellipsoid_object, mobile_manipulator_scene
from .views import curve, line_view, rounded, value_item


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The arm at one configuration: end effector, Jacobian, manipulability and its ellipsoid, two sweeps."""
    params, m, d = trace.params, trace.metrics, trace.details
    q, jac, w, w_max = d["q"], d["jacobian"], m["manipulability"], m["w_max"]
    ee_arm, ee_world = m["ee_arm"], np.array(m["ee_world"])
    series = {name: rounded(values) for name, values in trace.series.items()}
    scene = mobile_manipulator_scene(params, [0.0], q[np.newaxis], [
        ellipsoid_object("ellipsoid", ee_world, d["ellipsoid_axes"], opacity=0.3)])
    scene["camera"] = camera_around(np.array([[params.arm_offset, 0.0, params.platform_height], ee_world,
                                              [0.0, 0.0, 0.0]]), 1.3)
    joints = ["dq1", "dq2", "dq3"]
    views = {
        "3d": {"type": "meshcat", "caption": "The arm on the base; the blue ellipsoid is where the end effector goes "
                                             "in 1 s for joint rates of total size 1 rad/s (its semi-axes are J's "
                                             "singular values)."},
        "jacobian": {"type": "matrix", "title": "Arm Jacobian J = dp/dq (eq. 4.22 corrected)", "unit": "m/rad",
                     "rows": np.round(jac, 5).tolist(), "row_labels": ["x", "y", "z"], "col_labels": joints,
                     "caption": "det J = {:.5f} m^3".format(m["det_J"])},
        "manipulability": {"type": "values", "title": "Manipulability", "items": [
            value_item("ee_x", "end effector x in {0}", ee_arm[0], "m"),
            value_item("ee_y", "end effector y in {0}", ee_arm[1], "m"),
            value_item("ee_z", "end effector z in {0}", ee_arm[2], "m"),
            value_item("manipulability", "w = |det J|", w, "m^3"),
            value_item("manipulability_yoshikawa", "sqrt(det(J J^T))", m["manipulability_yoshikawa"], "m^3"),
            value_item("thesis_printed", "thesis's printed l2 l3 (l2 c2 + l3 c23)(-c3)", m["thesis_printed"], "m^3"),
            value_item("w_ratio", "w / w_max (w_max = {:.5f} m^3)".format(w_max), m["w_ratio"]),
            value_item("elbow_margin", "elbow singularity margin |sin q3|", m["elbow_margin"]),
            value_item("shoulder_margin", "shoulder singularity margin |l2 c2 + l3 c23|", m["shoulder_margin"], "m")]},
        "sweep_q3": line_view("Manipulability over q3", [
            curve("w_q3", "|det J| (correct)", "m^3"), curve("printed_q3", "thesis's printed formula", "m^3")],
            x="sweep", x_label="q3", x_unit="rad", marker=float(q[5]),
            caption="w = |det J| as the elbow q3 sweeps (q1, q2 as set), beside the thesis's printed formula; the "
                    "line marks the q3 set."),
        "sweep_q2": line_view("Manipulability over q2", [
            curve("w_q2", "|det J| (correct)", "m^3"), curve("printed_q2", "thesis's printed formula", "m^3")],
            x="sweep", x_label="q2", x_unit="rad", marker=float(q[4]),
            caption="w = |det J| as the shoulder q2 sweeps (q1, q3 as set), beside the thesis's printed formula; the "
                    "line marks the q2 set."),
    }
    return {"series": series, "units": {"sweep": "rad"}, "metrics": m, "status": trace.status,
            "meshcat": export_scene(scene), "views": views,
            "default_views": ["3d", "manipulability", "jacobian", "sweep_q3", "sweep_q2"]}
