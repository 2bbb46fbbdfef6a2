"""What the controller scenarios show on a page (see :mod:`mmlab.viz.payloads` for the contract)."""
from __future__ import annotations

import numpy as np

from ..scenarios.schema import robot_params
from ..sim.runner import run
from .meshcat import scene_to_meshcat
from .scene import (DEFAULT_APPEARANCE, EE_PATH_COLOR, PATH_COLOR, REFERENCE_COLOR, base_tracking_scene,
                    frame_indices, mobile_manipulator_scene, path_line)
from .views import SERIES_DECIMALS, curve, line_view, value_item

BASE_PATH_COLORS = {"reference": "#d1495b", "robot": "#00798c"}


def feedforward_view(what, channel, unit):
    """One channel's unknown dynamics f (from the real robot), the feed-forward f_hat and the feedback."""
    return line_view("{}: the unknown dynamics f, the feed-forward, the feedback".format(what), [
        curve("f_" + channel, "f (true)", unit), curve("ff_" + channel, "feed-forward", unit),
        curve("fb_" + channel, "feedback K_s s + robust", unit)])


def run_notes(metrics):
    """What a student should be told about a run that finished: saturation, chattering, clipped CMAC inputs."""
    notes = [metrics[key] for key in ("saturation_note", "chattering_note") if metrics.get(key)]
    clipped = metrics.get("cmac_clipped_share") or 0.0
    if clipped > 0.0:
        notes.append("{:.1f} % of the CMAC's inputs fell outside its input ranges and were clipped".format(
            100.0 * clipped))
    return notes


def base_dynamic_payload(scenario):
    """A base run under a torque-level controller: the thesis's Figs. 8.2-8.7 and the controller's insides."""
    trace = run(scenario)
    series, units = trace.flat_columns(SERIES_DECIMALS)
    m = trace.metrics
    params = robot_params(scenario.values)
    robot = {"wheel_radius": params.wheel_radius, "track_width": params.track_width, "appearance": DEFAULT_APPEARANCE}
    series["weight_norm"] = [round(v, 6) for v in trace.series["weight_norm"].tolist()]
    series["lyapunov_surface"] = [float("{:.6g}".format(max(v, 1e-12))) for v in trace.series["lyapunov_surface"]]
    units.update({"weight_norm": "", "lyapunov_surface": "J", "lyapunov_kinematic": "m^2"})
    controller = scenario.values["controller"]
    learned = controller["type"] == "sliding_mode" and controller["feedforward"] == "cmac"
    views = {
        "3d": {"type": "meshcat", "caption": "The base and the reference robot (red outline) on the reference path "
                                             "(red); the base's path in teal."},
        "path": {"type": "path", "title": "Path, top view (thesis Figs. 8.2, 8.5)", "paths": [
            {"x": "x_r", "y": "y_r", "label": "reference", "color": BASE_PATH_COLORS["reference"], "dash": [6, 4]},
            {"x": "x", "y": "y", "label": "base", "color": BASE_PATH_COLORS["robot"]}]},
        "pose": line_view("Pose against the reference (thesis Figs. 8.3, 8.6)", [
            curve("x", "x", "m"), curve("x_r", "x_r", "m"), curve("y", "y", "m"), curve("y_r", "y_r", "m"),
            curve("theta", "theta", "rad", "right"), curve("theta_r", "theta_r", "rad", "right")]),
        "errors": line_view("Errors in the world frame (thesis Figs. 8.4, 8.7)", [
            curve("e_x", "e_x", "m"), curve("e_y", "e_y", "m"), curve("e_theta", "e_theta", "rad", "right")]),
        "robot_errors": line_view("Errors in the robot frame (eq. 7.6)", [
            curve("e1", "e1 along", "m"), curve("e2", "e2 lateral", "m"), curve("e3", "e3 heading", "rad", "right")]),
        "velocities": line_view("Velocities: commanded (7.7) and actual", [
            curve("v_c", "v_c", "m/s"), curve("v", "v", "m/s"),
            curve("omega_c", "omega_c", "rad/s", "right"), curve("omega", "omega", "rad/s", "right")]),
        "surface": line_view("Sliding variable s (7.12)", [curve("s_v", "s_v", "m/s"),
                                                           curve("s_omega", "s_omega", "rad/s", "right")]),
        "lyapunov": line_view("Lyapunov: V_s = s^T Mbar s / 2 (the computable part of 7.14)",
                              [curve("lyapunov_surface", "V_s", "J")], log=True),
        "torques": line_view("Sprocket torques", [curve("tau_R", "tau_R", "N m"), curve("tau_L", "tau_L", "N m")]),
        "feedforward": feedforward_view("Force along the heading", "force", "N"),
        "feedforward_moment": feedforward_view("Yaw moment", "moment", "N m"),
    }
    items = [value_item("tracking_error_rms", "RMS position error", m["tracking_error_rms"], "m"),
             value_item("tracking_error_final", "final position error", m["tracking_error_final"], "m"),
             value_item("heading_error_final", "final heading error", m["heading_error_final"], "rad"),
             value_item("settle_time", "settles into 1 cm / 0.01 rad at", m["settle_time"], "s"),
             value_item("torque_max", "largest sprocket torque", m["torque_max"], "N m"),
             value_item("saturated_share", "share of steps at the torque limit", m["saturated_share"])]
    if learned:
        views["weights"] = line_view("CMAC weight norm ||W||", [curve("weight_norm", "||W||", "")])
        # the cells the last input activates: one per layer, each with its basis value phi_j and address a_j
        last = trace.series
        active = trace.cmac.activate([last["command"][-1, 0], last["command"][-1, 1], last["command_rate"][-1, 0],
                                      last["command_rate"][-1, 1]])
        series.update({"layer": list(range(len(active.addresses))), "phi": [float("{:.6g}".format(v)) for v in
                                                                              active.basis],
                       "address": [int(a) for a in active.addresses]})
        units.update({"layer": "", "phi": "", "address": ""})
        views["cmac_cells"] = line_view("The active cells at the end of the run: basis phi_j and hashed address "
                                        "a_j of each layer's one cell", [curve("phi", "phi_j", ""),
                                                                          curve("address", "a_j", "", "right")],
                                        x="layer", x_label="layer j", x_unit="", marker=None)
        items += [value_item("cmac_error_rms", "RMS of f - f_hat (what the CMAC misses)", m["cmac_error_rms"], "N, N m"),
                  value_item("cmac_clipped_share", "share of CMAC inputs clipped to its ranges",
                             m["cmac_clipped_share"]),
                  value_item("cmac_weight_norm_final", "final ||W||", m["cmac_weight_norm_final"])]
    else:  # the CMAC's views stay, saying why they are empty, so a page can switch the feed-forward
        for name, title in (("weights", "CMAC weight norm ||W||"), ("cmac_cells", "The CMAC's active cells")):
            views[name] = {"type": "values", "title": title, "items": [value_item(
                "no_cmac", "no CMAC in this run (feed-forward: {})".format(controller.get("feedforward", "PD loop")),
                None)]}
    if m.get("lap_error_rms"):
        items += [value_item("lap_{}".format(i + 1), "RMS position error, lap {}".format(i + 1), v, "m")
                  for i, v in enumerate(m["lap_error_rms"])]
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "notes": run_notes(m),
            "meshcat": scene_to_meshcat(base_tracking_scene(robot, trace)),
            "views": views, "default_views": ["3d", "metrics", "errors", "path"]}


CONTROL_PAYLOADS = {"base_dynamic": base_dynamic_payload}


def mm_tracking_payload(scenario):
    """The end effector following its reference: the thesis's Figs. 8.9-8.19 and the controller's insides."""
    trace = run(scenario)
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
    ref_color, ee_color = BASE_PATH_COLORS["reference"], "#8f2d56"

    def plane(title, a, b):
        return {"type": "path", "title": title, "paths": [
            {"x": a + "_d", "y": b + "_d", "label": "reference", "color": ref_color, "dash": [6, 4]},
            {"x": a + "_e", "y": b + "_e", "label": "end effector", "color": ee_color}]}

    views = {
        "3d": {"type": "meshcat", "caption": "The robot; the end-effector reference in red, the end effector's path in "
                                             "purple, the base's in teal."},
        "ee": line_view("End effector against the reference (thesis Figs. 8.10, 8.17)", [
            curve("x_e", "x", "m"), curve("x_d", "x_d", "m"), curve("y_e", "y", "m"), curve("y_d", "y_d", "m"),
            curve("z_e", "z", "m"), curve("z_d", "z_d", "m")]),
        "ee_error": line_view("End-effector error x_d - x_e", [
            curve("ex", "e_x", "m"), curve("ey", "e_y", "m"), curve("ez", "e_z", "m")]),
        "ee_error_log": line_view("End-effector error |x_d - x_e| (log scale)", [
            curve("ee_error_norm", "|e|", "m")], log=True),
        "top": plane("Top view, x-y (thesis Fig. 8.13)", "x", "y"),
        "side": plane("Side view, x-z (thesis Fig. 8.14)", "x", "z"),
        "front": plane("Front view, y-z (thesis Fig. 8.15)", "y", "z"),
        "joints": line_view("Joint positions (thesis Figs. 8.11, 8.18)", [
            curve("q1", "q1", "rad"), curve("q2", "q2", "rad"), curve("q3", "q3", "rad")]),
        "joint_rates": line_view("Joint velocities (thesis Figs. 8.12, 8.19)", [
            curve("dq1", "dq1", "rad/s"), curve("dq2", "dq2", "rad/s"), curve("dq3", "dq3", "rad/s")]),
        "base": line_view("Base velocities: reference and actual", [
            curve("v_ref", "v_ref", "m/s"), curve("v", "v", "m/s"),
            curve("omega_ref", "omega_ref", "rad/s", "right"), curve("omega", "omega", "rad/s", "right")]),
        "manipulability": line_view("Arm manipulability w and the share mu = w / w_max", [
            curve("manipulability", "w", "m^3"), curve("mu", "mu", "", "right")]),
        "surface": line_view("Sliding variables s (7.36)", [curve("s_" + k, "s_" + k, "") for k in
                                                            ("distance", "heading", "q1", "q2", "q3")]),
        "lyapunov": line_view("Lyapunov: V_s = s^T Mbar s / 2", [curve("lyapunov_surface", "V_s", "J")], log=True),
        "torques": line_view("Actuator torques", [curve(k, k, "N m") for k in ("tau_R", "tau_L", "tau1", "tau2",
                                                                                "tau3")]),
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
        views["weights"] = line_view("CMAC weight norm ||W||", [curve("weight_norm", "||W||", "")])
        items += [value_item("cmac_error_rms", "RMS of f - f_hat", m["cmac_error_rms"], "N, N m"),
                  value_item("cmac_clipped_share", "share of CMAC inputs clipped", m["cmac_clipped_share"])]
    else:
        views["weights"] = {"type": "values", "title": "CMAC weight norm ||W||", "items": [value_item(
            "no_cmac", "no CMAC in this run (feed-forward: {})".format(scenario.values["controller"]["feedforward"]),
            None)]}
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "notes": run_notes(m),
            "meshcat": scene_to_meshcat(scene), "views": views, "default_views": ["3d", "metrics", "ee", "top"]}


CONTROL_PAYLOADS["mm_tracking"] = mm_tracking_payload
