"""What a ``base_dynamic`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

from .meshcat import scene_to_meshcat
from .scene import DEFAULT_APPEARANCE, base_tracking_scene
from .views import BASE_PATH_COLORS, SERIES_DECIMALS, curve, feedforward_view, line_view, run_notes, value_item

METRIC_LABELS = {
    "tracking_error_rms": ("RMS position error", "m"),
    "tracking_error_max": ("largest position error", "m"),
    "tracking_error_final": ("final position error", "m"),
    "heading_error_max": ("largest heading error", "rad"),
    "settle_time": ("settles into 1 cm / 0.01 rad at", "s"),
    "lap_error_rms": ("RMS position error, lap by lap", "m"),
    "saturated_share": ("share of steps at a torque limit", ""),
    "cmac_weight_norm_final": ("final CMAC weight norm", ""),
}


def payload(scenario, trace):
    """A base run under a torque-level controller: the thesis's Figs. 8.2-8.7 and the controller's insides."""
    series, units = trace.flat_columns(SERIES_DECIMALS)
    m = trace.metrics
    params = trace.params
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
        views["cmac_cells"] = line_view("The active cells at the end of the run: basis xi_j and hashed address "
                                        "a_j of each layer's one cell", [curve("phi", "xi_j", ""),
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
