"""What the controller scenarios show on a page (see :mod:`mmlab.viz.payloads` for the contract)."""
from __future__ import annotations

from ..scenarios.schema import robot_params
from ..sim.runner import run
from .meshcat import scene_to_meshcat
from .scene import DEFAULT_APPEARANCE, base_tracking_scene
from .views import SERIES_DECIMALS, curve, line_view, value_item

BASE_PATH_COLORS = {"reference": "#d1495b", "robot": "#00798c"}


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
        "feedforward": line_view("Force along the heading: the unknown dynamics f, the feed-forward, the feedback", [
            curve("f_force", "f (true)", "N"), curve("ff_force", "feed-forward", "N"),
            curve("fb_force", "feedback K_s s + robust", "N")]),
        "feedforward_moment": line_view("Yaw moment: the unknown dynamics f, the feed-forward, the feedback", [
            curve("f_moment", "f (true)", "N m"), curve("ff_moment", "feed-forward", "N m"),
            curve("fb_moment", "feedback K_s s + robust", "N m")]),
    }
    items = [value_item("tracking_error_rms", "RMS position error", m["tracking_error_rms"], "m"),
             value_item("tracking_error_final", "final position error", m["tracking_error_final"], "m"),
             value_item("heading_error_final", "final heading error", m["heading_error_final"], "rad"),
             value_item("settle_time", "settles into 1 cm / 0.01 rad at", m["settle_time"], "s"),
             value_item("torque_max", "largest sprocket torque", m["torque_max"], "N m"),
             value_item("saturated_share", "share of steps at the torque limit", m["saturated_share"])]
    if learned:
        views["weights"] = line_view("CMAC weight norm ||W||", [curve("weight_norm", "||W||", "")])
        items += [value_item("cmac_error_rms", "RMS of f - f_hat (what the CMAC misses)", m["cmac_error_rms"], "N, N m"),
                  value_item("cmac_clipped_share", "share of CMAC inputs clipped to its ranges",
                             m["cmac_clipped_share"]),
                  value_item("cmac_weight_norm_final", "final ||W||", m["cmac_weight_norm_final"])]
    if m.get("lap_error_rms"):
        items += [value_item("lap_{}".format(i + 1), "RMS position error, lap {}".format(i + 1), v, "m")
                  for i, v in enumerate(m["lap_error_rms"])]
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status,
            "meshcat": scene_to_meshcat(base_tracking_scene(robot, trace)),
            "views": views, "default_views": ["3d", "metrics", "errors", "path"]}


CONTROL_PAYLOADS = {"base_dynamic": base_dynamic_payload}
