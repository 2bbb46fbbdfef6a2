"""What each kind of scenario shows on a page: its data, and the named views over that data.

A builder returns ``{"series", "units", "meshcat", "metrics", "status", "views", "default_views"}``.
``views`` maps a name (what a page's widget block lists) to a view spec (:mod:`mmlab.viz.views`).
"""
from __future__ import annotations

import math

import numpy as np

from ..model import arm as arm_model
from ..model import kinematics, redundancy
from ..scenarios.schema import robot_params
from ..sim.runner import run
from .meshcat import scene_to_meshcat
from .scene import (
    EE_PATH_COLOR, PATH_COLOR, REFERENCE_COLOR, base_tracking_scene, camera_around, ellipsoid_object,
    frame_indices, mobile_manipulator_scene, path_line,
)
from .views import OK, SERIES_DECIMALS, curve, line_view, rounded, significant, value_item


def base_kinematic_payload(scenario):
    trace = run(scenario)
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


def mm_dynamic_payload(scenario):
    trace = run(scenario)
    params = trace.params
    series, units = trace.flat_columns(SERIES_DECIMALS)
    s, m = trace.series, trace.metrics
    series["balance"] = rounded(s["total_energy"] - s["work_in"] + s["work_friction"])
    units.update({"kinetic": "J", "potential": "J", "total_energy": "J", "work_in": "J", "work_friction": "J",
                  "balance": "J", "lambda": "N", "manipulability": "m^3", "distance": "m"})
    ee = s["ee"]
    keep = frame_indices(len(ee), 600)
    extra = [path_line("ee_path", ee[keep, :2], EE_PATH_COLOR, height=0.004),
             path_line("base_path", s["q"][keep, :2], PATH_COLOR)]
    extra[0]["points"] = np.round(ee[keep], 5).tolist()  # the end effector's path in 3D
    scene = mobile_manipulator_scene(params, s["t"], s["q"], extra)
    views = {
        "3d": {"type": "meshcat", "caption": "The robot (reduced model); the end effector's path in purple, the "
                                             "base's in teal."},
        "energy": line_view("Energy: kinetic T, potential P, total T + P, and T + P - work in + friction losses", [
            curve("kinetic", "T", "J"), curve("potential", "P", "J"), curve("total_energy", "T + P", "J"),
            curve("balance", "balance", "J")]),
        "lambda": line_view("Lagrange multiplier: the ground's sideways force on the axle (eq. 5.45)",
                        [curve("lambda", "lambda", "N")]),
        "joints": line_view("Arm joints", [curve("q1", "q1", "rad"), curve("q2", "q2", "rad"), curve("q3", "q3", "rad")]),
        "base": line_view("Base velocities", [curve("v", "v", "m/s"), curve("omega", "omega", "rad/s", "right")]),
        "torques": line_view("Actuator torques", [curve(k, k, "N m") for k in ("tau_R", "tau_L", "tau1", "tau2", "tau3")]),
        "ee": line_view("End effector", [curve("x_e", "x_e", "m"), curve("y_e", "y_e", "m"), curve("z_e", "z_e", "m")]),
        "path": {"type": "path", "title": "Top view: base and end effector", "paths": [
            {"x": "x", "y": "y", "label": "base (axle midpoint)", "color": "#00798c"},
            {"x": "x_e", "y": "y_e", "label": "end effector", "color": "#8f2d56"}]},
    }
    items = [value_item("total_energy_change", "change of T + P", m["total_energy_change"], "J"),
             value_item("energy_balance_error", "work-energy balance error (relative)", m["energy_balance_error"]),
             value_item("max_constraint_force", "largest sideways force", m["max_constraint_force"], "N")]
    if "model_difference" in s:
        series["model_difference"] = significant(np.maximum(s["model_difference"], 1e-16))
        series["constraint_violation"] = significant(np.maximum(s["constraint_violation"], 1e-16))
        units.update({"model_difference": "m, rad", "constraint_violation": "m/s"})
        views["models"] = line_view("Reduced (5.53) against constrained (5.45): largest difference in q, and the "
                                "constrained model's sideways velocity", [
                                    curve("model_difference", "max |q_reduced - q_constrained|", "m, rad"),
                                    curve("constraint_violation", "|A(q) qdot|, constrained", "m/s")], log=True)
        items += [value_item("max_model_difference", "largest difference between the models", m["max_model_difference"],
                        "m, rad"),
                  value_item("max_constraint_violation", "largest sideways velocity (constrained)",
                        m["max_constraint_violation"], "m/s")]
    if "setpoint_error_final" in m:
        items.append(value_item("setpoint_error_final", "final setpoint error", m["setpoint_error_final"], "m, rad"))
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status,
            "meshcat": scene_to_meshcat(scene), "views": views, "default_views": ["3d", "metrics", "energy", "lambda"]}


def _configuration_q(values, keys):
    return np.array([values["configuration"][k] for k in keys])


def arm_configuration_payload(scenario):
    """The arm at one configuration: end effector, Jacobian, manipulability and its ellipsoid, two sweeps."""
    params = robot_params(scenario.values, scenario.provenance)
    q_arm = _configuration_q(scenario.values, ("q1", "q2", "q3"))
    q = np.concatenate(([0.0, 0.0, 0.0], q_arm))
    jac = arm_model.arm_jacobian(q_arm, params)
    det = float(arm_model.arm_jacobian_determinant(q_arm, params))
    w = abs(det)
    w_yoshikawa = float(arm_model.arm_manipulability_yoshikawa(q_arm, params))
    printed = float(arm_model.thesis_printed_manipulability(q_arm, params))
    w_max, q3_best, q2_best = arm_model.manipulability_max(params.l2, params.l3)
    elbow, reach = arm_model.arm_singularity_margins(q_arm, params)
    ee_arm = arm_model.arm_position(q_arm, params)
    ee_world = kinematics.ee_position(q, params)
    # the velocity ellipsoid: end-effector velocities for unit joint-rate norm; semi-axes = J's singular values
    u, singular, _ = np.linalg.svd(jac)
    ellipsoid = ellipsoid_object("ellipsoid", ee_world, u * np.maximum(singular, 2e-3), opacity=0.3)

    sweep = np.linspace(-math.pi, math.pi, 361)
    along_q3 = np.stack((np.full_like(sweep, q_arm[0]), np.full_like(sweep, q_arm[1]), sweep), axis=-1)
    along_q2 = np.stack((np.full_like(sweep, q_arm[0]), sweep, np.full_like(sweep, q_arm[2])), axis=-1)
    series = {"sweep": rounded(sweep),
              "w_q3": rounded(arm_model.arm_manipulability(along_q3, params)),
              "printed_q3": rounded(np.abs(arm_model.thesis_printed_manipulability(along_q3, params))),
              "w_q2": rounded(arm_model.arm_manipulability(along_q2, params)),
              "printed_q2": rounded(np.abs(arm_model.thesis_printed_manipulability(along_q2, params)))}
    scene = mobile_manipulator_scene(params, [0.0], q[np.newaxis], [ellipsoid])
    scene["camera"] = camera_around(np.array([[params.arm_offset, 0.0, params.platform_height], ee_world,
                                              [0.0, 0.0, 0.0]]), 1.3)
    singular_now = "elbow (sin q3 = 0)" if elbow < 1e-3 else ("shoulder (wrist on the waist axis)" if reach < 1e-3 else
                                                              "none")
    metrics = {"ee_arm": ee_arm.tolist(), "ee_world": ee_world.tolist(), "det_J": det, "manipulability": w,
               "manipulability_yoshikawa": w_yoshikawa, "thesis_printed": printed, "w_max": w_max,
               "w_ratio": w / w_max, "elbow_margin": float(elbow), "shoulder_margin": float(reach),
               "singular": singular_now, "singular_values": singular.tolist()}
    joints = ["dq1", "dq2", "dq3"]
    views = {
        "3d": {"type": "meshcat", "caption": "The arm on the base; the blue ellipsoid is where the end effector goes "
                                             "in 1 s for joint rates of total size 1 rad/s (its semi-axes are J's "
                                             "singular values)."},
        "jacobian": {"type": "matrix", "title": "Arm Jacobian J = dp/dq (eq. 4.22 corrected)", "unit": "m/rad",
                     "rows": np.round(jac, 5).tolist(), "row_labels": ["x", "y", "z"], "col_labels": joints,
                     "caption": "det J = {:.5f} m^3".format(det)},
        "manipulability": {"type": "values", "title": "Manipulability", "items": [
            value_item("ee_x", "end effector x in {0}", ee_arm[0], "m"), value_item("ee_y", "end effector y in {0}", ee_arm[1], "m"),
            value_item("ee_z", "end effector z in {0}", ee_arm[2], "m"),
            value_item("manipulability", "w = |det J|", w, "m^3"),
            value_item("manipulability_yoshikawa", "sqrt(det(J J^T))", w_yoshikawa, "m^3"),
            value_item("thesis_printed", "thesis's printed l2 l3 (l2 c2 + l3 c23)(-c3)", printed, "m^3"),
            value_item("w_ratio", "w / w_max (w_max = {:.5f} m^3)".format(w_max), w / w_max),
            value_item("elbow_margin", "elbow singularity margin |sin q3|", elbow),
            value_item("shoulder_margin", "shoulder singularity margin |l2 c2 + l3 c23|", reach, "m")]},
        "sweep_q3": line_view("Manipulability as q3 varies (q1, q2 as set)", [
            curve("w_q3", "|det J| (correct)", "m^3"), curve("printed_q3", "thesis's printed formula", "m^3")],
            x="sweep", x_label="q3", x_unit="rad", marker=float(q_arm[2])),
        "sweep_q2": line_view("Manipulability as q2 varies (q1, q3 as set)", [
            curve("w_q2", "|det J| (correct)", "m^3"), curve("printed_q2", "thesis's printed formula", "m^3")],
            x="sweep", x_label="q2", x_unit="rad", marker=float(q_arm[1])),
    }
    return {"series": series, "units": {"sweep": "rad"}, "metrics": metrics, "status": dict(OK),
            "meshcat": scene_to_meshcat(scene), "views": views,
            "default_views": ["3d", "manipulability", "jacobian", "sweep_q3", "sweep_q2"]}


def mm_configuration_payload(scenario):
    """The whole robot at q: task Jacobian, its null space, and a motion along it with the end effector still."""
    params = robot_params(scenario.values, scenario.provenance)
    q = _configuration_q(scenario.values, ("x", "y", "theta", "q1", "q2", "q3"))
    spec = scenario.values["null_motion"]
    jac = kinematics.task_jacobian(q, params)
    basis = redundancy.null_space_basis(jac)
    singular = np.linalg.svd(jac, compute_uv=False)
    status = dict(OK)
    try:
        s, path, drift = redundancy.null_motion(q, params, spec["direction"], spec["amount"])
    except ValueError as error:
        s, path, drift = np.zeros(1), q[np.newaxis], np.zeros(1)
        status = {"diverged": False, "diverged_at": None, "reason": str(error)}
    ee = kinematics.ee_position(q, params)
    marker = {"path": "ee_target", "shape": "sphere", "radius": 0.02, "origin": ee.tolist(), "color": REFERENCE_COLOR,
              "opacity": 0.5}
    scene = mobile_manipulator_scene(params, s, path, [marker])
    scene["frames"]["label"], scene["frames"]["unit"] = "s", ("m" if spec["direction"] == "drive" else "rad")
    direction = redundancy.null_direction(q, params, spec["direction"]) if status["reason"] is None else np.zeros(5)
    names = ["v", "omega", "dq1", "dq2", "dq3"]
    series = {"s": rounded(s), "x": rounded(path[:, 0]), "y": rounded(path[:, 1]), "theta": rounded(path[:, 2]),
              "q1": rounded(path[:, 3]), "q2": rounded(path[:, 4]), "q3": rounded(path[:, 5]),
              "ee_drift": significant(np.maximum(drift, 1e-16))}
    metrics = {"ee": ee.tolist(), "rank": int(np.sum(singular > 1e-9)), "singular_values": singular.tolist(),
               "null_dimension": int(basis.shape[1]), "ee_drift_max": float(np.max(drift)),
               "null_direction": direction.tolist()}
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
        "motion": line_view("Along the null motion: the configuration", [
            curve("theta", "theta", "rad"), curve("q1", "q1", "rad"), curve("q2", "q2", "rad"),
            curve("q3", "q3", "rad")], x="s", x_label="s", x_unit=unit),
        "drift": line_view("End-effector drift (integration error only)", [curve("ee_drift", "|p_e(s) - p_e(0)|", "m")],
                       x="s", x_label="s", x_unit=unit, log=True),
        "values": {"type": "values", "title": "Redundancy", "items": [
            value_item("rank", "rank of J_v S", metrics["rank"]),
            value_item("null_dimension", "dimension of the null space", metrics["null_dimension"]),
            value_item("ee_drift_max", "largest end-effector drift", metrics["ee_drift_max"], "m")]},
    }
    return {"series": series, "units": {"s": unit}, "metrics": metrics, "status": status,
            "meshcat": scene_to_meshcat(scene), "views": views,
            "default_views": ["3d", "values", "task_jacobian", "null_basis", "motion", "drift"]}


MODEL_PAYLOADS = {"base_kinematic": base_kinematic_payload, "mm_dynamic": mm_dynamic_payload,
                  "arm_configuration": arm_configuration_payload, "mm_configuration": mm_configuration_payload}


def _all_payloads():
    from .control_payloads import CONTROL_PAYLOADS

    return dict(MODEL_PAYLOADS, **CONTROL_PAYLOADS)


PAYLOADS = _all_payloads()
