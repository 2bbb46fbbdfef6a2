"""What an ``mm_tracking`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

import numpy as np

from .meshcat import scene_to_meshcat
from .scene import EE_PATH_COLOR, PATH_COLOR, REFERENCE_COLOR, frame_indices, mobile_manipulator_scene, path_line
from .views import (SERIES_DECIMALS, TORQUE_LABELS, curve, feedforward_view, line_view, path, path_view, run_notes,
                    value_item)

METRIC_LABELS = {
    "ee_error_rms": ("RMS end-effector error", "m"),
    "ee_error_rms_after_transient": ("RMS end-effector error after the first tenth", "m"),
    "ee_error_xy_rms": ("RMS error in x-y", "m"),
    "ee_error_z_rms": ("RMS error in z", "m"),
    "ee_error_max": ("largest end-effector error", "m"),
    "saturated_share": ("share of steps at a torque limit", ""),
    "joint_rate_roughness": ("joint-rate roughness (0 smooth, 4 chattering)", ""),
    "cmac_weight_norm_final": ("final CMAC weight norm", ""),
}


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The end effector following its reference: the thesis's Figs. 8.9-8.19 and the controller's insides."""
    params = trace.params
    series, units = trace.flat_columns(SERIES_DECIMALS)
    s, m = trace.series, trace.metrics
    series["weight_norm"] = [round(v, 6) for v in s["weight_norm"].tolist()]
    series["lyapunov_surface"] = [float("{:.6g}".format(max(v, 1e-12))) for v in s["lyapunov_surface"]]
    series["manipulability"] = [round(v, 7) for v in s["manipulability"].tolist()]
    series["mu"] = [round(v, 6) for v in s["mu"].tolist()]
    series["ee_error_norm"] = [float("{:.6g}".format(max(v, 1e-9))) for v in np.linalg.norm(s["ee_error"], axis=-1)]
    units.update({"weight_norm": "", "lyapunov_surface": "J", "manipulability": "m^3", "mu": "", "ee_error_norm": "m"})
    keep = frame_indices(len(s["t"]), 600)
    ee_path = path_line("ee_path", s["ee"][keep, :2], EE_PATH_COLOR, height=0.004)
    ee_path["points"] = np.round(s["ee"][keep], 5).tolist()
    reference = path_line("reference/path", s["ee_ref"][keep, :2], REFERENCE_COLOR)
    reference["points"] = np.round(s["ee_ref"][keep], 5).tolist()
    scene = mobile_manipulator_scene(params, s["t"], s["q"], [ee_path, reference,
                                                                path_line("base_path", s["q"][keep, :2], PATH_COLOR)])
    learned = scenario.values["controller"]["feedforward"] == "cmac"

    def plane(title, a, b, figure):
        return path_view(title, [path(a + "_d", b + "_d", "reference", "reference"),
                                 path(a + "_e", b + "_e", "end effector", "end_effector")],
                         caption="The end effector's path and its reference (dashed) in the {}-{} plane; thesis "
                                 "Fig. {}.".format(a, b, figure))

    views = {
        "3d": {"type": "meshcat", "caption": "The robot; the end-effector reference in red, the end effector's path in "
                                             "purple, the base's in teal."},
        "ee": line_view("End effector and reference", [
            curve("x_e", "x", "m"), curve("x_d", "x_d", "m", reference_for="x_e"), curve("y_e", "y", "m"),
            curve("y_d", "y_d", "m", reference_for="y_e"), curve("z_e", "z", "m"),
            curve("z_d", "z_d", "m", reference_for="z_e")],
            caption="The end effector's x, y, z against the reference p_d = (x_d, y_d, z_d) (dashed, same colour); "
                    "thesis Figs. 8.10 and 8.17."),
        "ee_error": line_view("End-effector error", [
            curve("ex", "e_x", "m"), curve("ey", "e_y", "m"), curve("ez", "e_z", "m")],
            caption="The components of e = p_d − p_e, the reference minus the end effector's position."),
        "ee_error_log": line_view("End-effector error, log scale", [
            curve("ee_error_norm", "|e|", "m")], log=True,
            caption="The size |e| = |p_d − p_e| of the end-effector error on a log scale."),
        "top": plane("Top view, x-y", "x", "y", "8.13"),
        "side": plane("Side view, x-z", "x", "z", "8.14"),
        "front": plane("Front view, y-z", "y", "z", "8.15"),
        "joints": line_view("Joint positions", [
            curve("q1", "q1", "rad"), curve("q2", "q2", "rad"), curve("q3", "q3", "rad")],
            caption="The waist q1, shoulder q2 and elbow q3 angles; thesis Figs. 8.11 and 8.18."),
        "joint_rates": line_view("Joint velocities", [
            curve("dq1", "q̇1", "rad/s"), curve("dq2", "q̇2", "rad/s"), curve("dq3", "q̇3", "rad/s")],
            caption="The joint rates q̇1, q̇2, q̇3; thesis Figs. 8.12 and 8.19."),
        "base": line_view("Base velocities", [
            curve("v", "v", "m/s"), curve("v_ref", "v_ref", "m/s", reference_for="v"),
            curve("omega", "ω", "rad/s", "right"), curve("omega_ref", "ω_ref", "rad/s", "right", reference_for="omega")],
            caption="The base's v and ω (right axis) against their references v_ref, ω_ref (dashed, same "
                    "colour)."),
        "manipulability": line_view("Arm manipulability", [
            curve("manipulability", "w", "m^3"), curve("mu", "μ", "", "right")],
            caption="The arm's manipulability w and its share μ = w / w_max (right axis)."),
        "surface": line_view("Sliding variables s", [curve("s_" + k, "s_" + k, "") for k in
                                                     ("distance", "heading", "q1", "q2", "q3")],
                             caption="The sliding variables of eq. (7.36), one per channel: distance, heading and "
                                     "the three joints."),
        "lyapunov": line_view("Lyapunov function V_s", [curve("lyapunov_surface", "V_s", "J")], log=True,
                              caption="V_s = sᵀ M̄ s / 2 on a log scale."),
        "torques": line_view("Actuator torques", [curve(k, TORQUE_LABELS[k], "N m") for k in
                                                  ("tau_R", "tau_L", "tau1", "tau2", "tau3")],
                             caption="The sprocket torques τ_R, τ_L and the joint torques τ1, τ2, τ3."),
        "feedforward": feedforward_view("Shoulder", "q2", "N m"),
    }
    items = [value_item("ee_error_rms", "RMS end-effector error", m["ee_error_rms"], "m"),
             value_item("ee_error_xy_rms", "RMS error in x-y", m["ee_error_xy_rms"], "m"),
             value_item("ee_error_z_rms", "RMS error in z", m["ee_error_z_rms"], "m"),
             value_item("ee_error_final", "final end-effector error", m["ee_error_final"], "m"),
             value_item("manipulability_min", "lowest manipulability", m["manipulability_min"], "m^3"),
             value_item("mu_mean", "mean share mu", m["mu_mean"]),
             value_item("saturated_share", "share of steps at a torque limit", m["saturated_share"]),
             value_item("joint_rate_roughness", "joint-rate roughness (0 smooth, about 4 chattering)",
                        m["joint_rate_roughness"])]
    if learned:
        views["weights"] = line_view("CMAC weight norm", [curve("weight_norm", "‖W‖", "")],
                                     caption="The norm ‖W‖ of the CMAC's weights as it learns.")
        items += [value_item("cmac_error_rms", "RMS of f - f_hat", m["cmac_error_rms"], "N, N m"),
                  value_item("cmac_clipped_share", "share of CMAC inputs clipped", m["cmac_clipped_share"])]
    else:
        views["weights"] = {"type": "values", "title": "CMAC weight norm ||W||", "items": [value_item(
            "no_cmac", "no CMAC in this run (feed-forward: {})".format(scenario.values["controller"]["feedforward"]),
            None)]}
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "notes": run_notes(m),
            "meshcat": export_scene(scene), "views": views, "default_views": ["3d", "metrics", "ee", "top"]}
