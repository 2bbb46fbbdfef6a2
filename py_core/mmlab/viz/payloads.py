"""What each kind of scenario shows on a page: its data, and the named views over that data.

A builder returns ``{"series", "units", "meshcat", "metrics", "status", "views", "default_views"}``.
``views`` maps a name (what a page's widget block lists) to a view spec the page
renders without knowing any physics:

* ``{"type": "meshcat"}``: the 3D view of ``meshcat`` (with playback when it has frames);
* ``{"type": "line", "title", "x", "x_label", "series": [{"key", "label", "unit", "axis"}], "marker", "log"}``:
  curves over ``series[x]``; ``marker`` is ``"playback"`` (follows the 3D view), a number, or None;
* ``{"type": "path", "title", "paths": [{"x", "y", "label", "color", "dash"}]}``: curves in a plane, equal axes;
* ``{"type": "matrix", "title", "rows", "row_labels", "col_labels", "unit", "caption"}``;
* ``{"type": "values", "title", "items": [{"key", "label", "value", "unit"}]}``.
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

SERIES_DECIMALS = 6  # 1 micrometre / microradian: finer than any plot shows
OK = {"diverged": False, "diverged_at": None, "reason": None}


def _round(values):
    return np.round(np.asarray(values, dtype=float), SERIES_DECIMALS).tolist()


def _significant(values, digits=6):
    """Round to significant digits, for small quantities plotted on log axes (errors, drifts)."""
    values = np.asarray(values, dtype=float)
    return [float("{:.{}g}".format(v, digits)) for v in values]


def _item(key, label, value, unit=""):
    return {"key": key, "label": label, "value": None if value is None else float(value), "unit": unit}


def _line(title, series, x="t", x_label="time", x_unit="s", marker="playback", log=False):
    return {"type": "line", "title": title, "x": x, "x_label": x_label, "x_unit": x_unit, "series": series,
            "marker": marker, "log": log}


def _curve(key, label, unit, axis="left"):
    return {"key": key, "label": label, "unit": unit, "axis": axis}


def base_kinematic_payload(scenario):
    trace = run(scenario)
    series, units = trace.flat_columns(SERIES_DECIMALS)
    m = trace.metrics
    views = {
        "3d": {"type": "meshcat", "caption": "The base (grey body, dark tracks, orange nose) and the reference robot "
                                             "(red outline) on the reference path (red); the base's path in teal."},
        "errors": _line("Tracking errors (robot frame, eq. 7.6)", [
            _curve("e1", "e1 along", "m"), _curve("e2", "e2 lateral", "m"), _curve("e3", "e3 heading", "rad", "right")]),
        "path": {"type": "path", "title": "Path, top view", "paths": [
            {"x": "x_r", "y": "y_r", "label": "reference", "color": "#d1495b", "dash": [6, 4]},
            {"x": "x", "y": "y", "label": "base", "color": "#00798c"}]},
        "metrics": {"type": "values", "title": "Result", "items": [
            _item("tracking_error_final", "final position error", m["tracking_error_final"], "m"),
            _item("heading_error_final", "final heading error", m["heading_error_final"], "rad"),
            _item("tracking_error_rms", "RMS position error", m["tracking_error_rms"], "m"),
            _item("settle_time", "settles into 1 cm / 0.01 rad at", m["settle_time"], "s")]},
    }
    return {"series": series, "units": units, "metrics": m, "status": trace.status,
            "meshcat": scene_to_meshcat(base_tracking_scene(scenario.values["robot"], trace)),
            "views": views, "default_views": ["3d", "metrics", "errors", "path"]}


def mm_dynamic_payload(scenario):
    trace = run(scenario)
    params = trace.params
    series, units = trace.flat_columns(SERIES_DECIMALS)
    s, m = trace.series, trace.metrics
    series["balance"] = _round(s["total_energy"] - s["work_in"] + s["work_friction"])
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
        "energy": _line("Energy: kinetic T, potential P, total T + P, and T + P - work in + friction losses", [
            _curve("kinetic", "T", "J"), _curve("potential", "P", "J"), _curve("total_energy", "T + P", "J"),
            _curve("balance", "balance", "J")]),
        "lambda": _line("Lagrange multiplier: the ground's sideways force on the axle (eq. 5.45)",
                        [_curve("lambda", "lambda", "N")]),
        "joints": _line("Arm joints", [_curve("q1", "q1", "rad"), _curve("q2", "q2", "rad"), _curve("q3", "q3", "rad")]),
        "base": _line("Base velocities", [_curve("v", "v", "m/s"), _curve("omega", "omega", "rad/s", "right")]),
        "torques": _line("Actuator torques", [_curve(k, k, "N m") for k in ("tau_R", "tau_L", "tau1", "tau2", "tau3")]),
        "ee": _line("End effector", [_curve("x_e", "x_e", "m"), _curve("y_e", "y_e", "m"), _curve("z_e", "z_e", "m")]),
        "path": {"type": "path", "title": "Top view: base and end effector", "paths": [
            {"x": "x", "y": "y", "label": "base (axle midpoint)", "color": "#00798c"},
            {"x": "x_e", "y": "y_e", "label": "end effector", "color": "#8f2d56"}]},
    }
    items = [_item("total_energy_change", "change of T + P", m["total_energy_change"], "J"),
             _item("energy_balance_error", "work-energy balance error (relative)", m["energy_balance_error"]),
             _item("max_constraint_force", "largest sideways force", m["max_constraint_force"], "N")]
    if "model_difference" in s:
        series["model_difference"] = _significant(np.maximum(s["model_difference"], 1e-16))
        series["constraint_violation"] = _significant(np.maximum(s["constraint_violation"], 1e-16))
        units.update({"model_difference": "m, rad", "constraint_violation": "m/s"})
        views["models"] = _line("Reduced (5.53) against constrained (5.45): largest difference in q, and the "
                                "constrained model's sideways velocity", [
                                    _curve("model_difference", "max |q_reduced - q_constrained|", "m, rad"),
                                    _curve("constraint_violation", "|A(q) qdot|, constrained", "m/s")], log=True)
        items += [_item("max_model_difference", "largest difference between the models", m["max_model_difference"],
                        "m, rad"),
                  _item("max_constraint_violation", "largest sideways velocity (constrained)",
                        m["max_constraint_violation"], "m/s")]
    if "setpoint_error_final" in m:
        items.append(_item("setpoint_error_final", "final setpoint error", m["setpoint_error_final"], "m, rad"))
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
    series = {"sweep": _round(sweep),
              "w_q3": _round(arm_model.arm_manipulability(along_q3, params)),
              "printed_q3": _round(np.abs(arm_model.thesis_printed_manipulability(along_q3, params))),
              "w_q2": _round(arm_model.arm_manipulability(along_q2, params)),
              "printed_q2": _round(np.abs(arm_model.thesis_printed_manipulability(along_q2, params)))}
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
            _item("ee_x", "end effector x in {0}", ee_arm[0], "m"), _item("ee_y", "end effector y in {0}", ee_arm[1], "m"),
            _item("ee_z", "end effector z in {0}", ee_arm[2], "m"),
            _item("manipulability", "w = |det J|", w, "m^3"),
            _item("manipulability_yoshikawa", "sqrt(det(J J^T))", w_yoshikawa, "m^3"),
            _item("thesis_printed", "thesis's printed l2 l3 (l2 c2 + l3 c23)(-c3)", printed, "m^3"),
            _item("w_ratio", "w / w_max (w_max = {:.5f} m^3)".format(w_max), w / w_max),
            _item("elbow_margin", "elbow singularity margin |sin q3|", elbow),
            _item("shoulder_margin", "shoulder singularity margin |l2 c2 + l3 c23|", reach, "m")]},
        "sweep_q3": _line("Manipulability as q3 varies (q1, q2 as set)", [
            _curve("w_q3", "|det J| (correct)", "m^3"), _curve("printed_q3", "thesis's printed formula", "m^3")],
            x="sweep", x_label="q3", x_unit="rad", marker=float(q_arm[2])),
        "sweep_q2": _line("Manipulability as q2 varies (q1, q3 as set)", [
            _curve("w_q2", "|det J| (correct)", "m^3"), _curve("printed_q2", "thesis's printed formula", "m^3")],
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
    series = {"s": _round(s), "x": _round(path[:, 0]), "y": _round(path[:, 1]), "theta": _round(path[:, 2]),
              "q1": _round(path[:, 3]), "q2": _round(path[:, 4]), "q3": _round(path[:, 5]),
              "ee_drift": _significant(np.maximum(drift, 1e-16))}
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
        "motion": _line("Along the null motion: the configuration", [
            _curve("theta", "theta", "rad"), _curve("q1", "q1", "rad"), _curve("q2", "q2", "rad"),
            _curve("q3", "q3", "rad")], x="s", x_label="s", x_unit=unit),
        "drift": _line("End-effector drift (integration error only)", [_curve("ee_drift", "|p_e(s) - p_e(0)|", "m")],
                       x="s", x_label="s", x_unit=unit, log=True),
        "values": {"type": "values", "title": "Redundancy", "items": [
            _item("rank", "rank of J_v S", metrics["rank"]),
            _item("null_dimension", "dimension of the null space", metrics["null_dimension"]),
            _item("ee_drift_max", "largest end-effector drift", metrics["ee_drift_max"], "m")]},
    }
    return {"series": series, "units": {"s": unit}, "metrics": metrics, "status": status,
            "meshcat": scene_to_meshcat(scene), "views": views,
            "default_views": ["3d", "values", "task_jacobian", "null_basis", "motion", "drift"]}


PAYLOADS = {"base_kinematic": base_kinematic_payload, "mm_dynamic": mm_dynamic_payload,
            "arm_configuration": arm_configuration_payload, "mm_configuration": mm_configuration_payload}
