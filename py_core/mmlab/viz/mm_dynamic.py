"""What an ``mm_dynamic`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

import numpy as np

from .meshcat import scene_to_meshcat
from .scene import EE_PATH_COLOR, PATH_COLOR, frame_indices, mobile_manipulator_scene, path_line
from .views import SERIES_DECIMALS, TORQUE_LABELS, curve, line_view, path, path_view, rounded, significant, value_item


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The robot under torques: 3D view, energy balance, the multiplier, joints, torques, the models compared."""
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
        "energy": line_view("Energy balance", [
            curve("kinetic", "T", "J"), curve("potential", "P", "J"), curve("total_energy", "T + P", "J"),
            curve("balance", "balance", "J")],
            caption="Kinetic energy T, potential P, their sum T + P, and the balance T + P − work in + friction "
                    "losses (constant when the model conserves energy)."),
        "lambda": line_view("Lagrange multiplier λ", [curve("lambda", "λ", "N")],
                            caption="The ground's sideways force on the axle, eq. (5.45): what holds the tracks from "
                                    "slipping."),
        "joints": line_view("Arm joints", [curve("q1", "q1", "rad"), curve("q2", "q2", "rad"), curve("q3", "q3", "rad")],
                            caption="The waist q1, shoulder q2 and elbow q3 angles over time."),
        "base": line_view("Base velocities", [curve("v", "v", "m/s"), curve("omega", "ω", "rad/s", "right")],
                          caption="The base's forward speed v and turning rate ω (right axis)."),
        "torques": line_view("Actuator torques", [curve(k, TORQUE_LABELS[k], "N m") for k in
                                                  ("tau_R", "tau_L", "tau1", "tau2", "tau3")],
                             caption="The sprocket torques τ_R, τ_L and the joint torques τ1, τ2, τ3."),
        "ee": line_view("End effector", [curve("x_e", "x_e", "m"), curve("y_e", "y_e", "m"), curve("z_e", "z_e", "m")],
                        caption="The end effector's position p_e = (x_e, y_e, z_e) in the world frame."),
        "path": path_view("Top view", [path("x", "y", "base (axle midpoint)", "robot"),
                                       path("x_e", "y_e", "end effector", "end_effector")],
                          caption="The paths of the base's axle midpoint and of the end effector seen from above."),
    }
    items = [value_item("total_energy_change", "change of T + P", m["total_energy_change"], "J"),
             value_item("energy_balance_error", "work-energy balance error (relative)", m["energy_balance_error"]),
             value_item("max_constraint_force", "largest sideways force", m["max_constraint_force"], "N")]
    if "model_difference" in s:
        series["model_difference"] = significant(np.maximum(s["model_difference"], 1e-16))
        series["constraint_violation"] = significant(np.maximum(s["constraint_violation"], 1e-16))
        units.update({"model_difference": "m, rad", "constraint_violation": "m/s"})
        views["models"] = line_view("Reduced against constrained", [
                                    curve("model_difference", "max |q_reduced − q_constrained|", "m, rad"),
                                    curve("constraint_violation", "|A(q) q̇|, constrained", "m/s")], log=True,
                                caption="The reduced model (5.53) against the constrained one (5.45), on a log "
                                        "scale: the largest difference in q, and the constrained model's sideways "
                                        "velocity |A(q) q̇|.")
        items += [value_item("max_model_difference", "largest difference between the models", m["max_model_difference"],
                        "m, rad"),
                  value_item("max_constraint_violation", "largest sideways velocity (constrained)",
                        m["max_constraint_violation"], "m/s")]
    if "setpoint_error_final" in m:
        items.append(value_item("setpoint_error_final", "final setpoint error", m["setpoint_error_final"], "m, rad"))
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status,
            "meshcat": export_scene(scene), "views": views, "default_views": ["3d", "metrics", "energy", "lambda"]}
