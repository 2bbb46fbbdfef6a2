"""What a ``base_dynamic`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`)."""
from __future__ import annotations

from .meshcat import scene_to_meshcat
from .scene import DEFAULT_APPEARANCE, base_tracking_scene
from .views import SERIES_DECIMALS, curve, feedforward_view, line_view, path, path_view, run_notes, value_item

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


def payload(scenario, trace, export_scene=scene_to_meshcat):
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
        "path": path_view("Path, top view", [path("x_r", "y_r", "reference", "reference"),
                                             path("x", "y", "base", "robot")],
                          caption="The base's path (x, y) and the reference path (dashed) seen from above; "
                                  "thesis Figs. 8.2 and 8.5."),
        "pose": line_view("Pose and reference", [
            curve("x", "x", "m"), curve("x_r", "x_r", "m", reference_for="x"), curve("y", "y", "m"),
            curve("y_r", "y_r", "m", reference_for="y"), curve("theta", "θ", "rad", "right"),
            curve("theta_r", "θ_r", "rad", "right", reference_for="theta")],
            caption="x, y and the heading θ (right axis) against the reference's x_r, y_r, θ_r (dashed, same colour); "
                    "thesis Figs. 8.3 and 8.6."),
        "errors": line_view("World-frame errors", [
            curve("e_x", "e_x", "m"), curve("e_y", "e_y", "m"), curve("e_theta", "e_θ", "rad", "right")],
            caption="The errors x_r − x, y_r − y and θ_r − θ in the world frame (heading on the right axis); "
                    "thesis Figs. 8.4 and 8.7."),
        "robot_errors": line_view("Robot-frame errors", [
            curve("e1", "e1 along", "m"), curve("e2", "e2 lateral", "m"), curve("e3", "e3 heading", "rad", "right")],
            caption="The tracking errors in the robot's frame, eq. (7.6): e1 along the heading, e2 to the left, "
                    "e3 the heading error (right axis)."),
        "velocities": line_view("Velocities", [
            curve("v", "v", "m/s"), curve("v_c", "v_c", "m/s", reference_for="v"),
            curve("omega", "ω", "rad/s", "right"), curve("omega_c", "ω_c", "rad/s", "right", reference_for="omega")],
            caption="The actual v and ω (right axis) and the kinematic law's commands v_c, ω_c of eq. (7.7) "
                    "(dashed, same colour)."),
        "surface": line_view("Sliding variable s", [curve("s_v", "s_v", "m/s"),
                                                    curve("s_omega", "s_ω", "rad/s", "right")],
                             caption="s = ν_c − ν, eq. (7.12): how far the velocities are from the commanded ones "
                                     "(s_ω on the right axis)."),
        "lyapunov": line_view("Lyapunov function V_s", [curve("lyapunov_surface", "V_s", "J")], log=True,
                              caption="V_s = sᵀ M̄ s / 2 on a log scale: the computable part of eq. (7.14)."),
        "torques": line_view("Sprocket torques", [curve("tau_R", "τ_R", "N m"), curve("tau_L", "τ_L", "N m")],
                             caption="The right and left sprocket torques τ_R, τ_L the controller applies."),
        "feedforward": feedforward_view("Heading force", "force", "N"),
        "feedforward_moment": feedforward_view("Yaw moment", "moment", "N m"),
    }
    items = [value_item("tracking_error_rms", "RMS position error", m["tracking_error_rms"], "m"),
             value_item("tracking_error_final", "final position error", m["tracking_error_final"], "m"),
             value_item("heading_error_final", "final heading error", m["heading_error_final"], "rad"),
             value_item("settle_time", "settles into 1 cm / 0.01 rad at", m["settle_time"], "s"),
             value_item("torque_max", "largest sprocket torque", m["torque_max"], "N m"),
             value_item("saturated_share", "share of steps at the torque limit", m["saturated_share"])]
    if learned:
        views["weights"] = line_view("CMAC weight norm", [curve("weight_norm", "‖W‖", "")],
                                     caption="The norm ‖W‖ of the CMAC's weights as it learns.")
        # the cells the last input activates: one per layer, each with its basis value phi_j and address a_j
        last = trace.series
        active = trace.cmac.activate([last["command"][-1, 0], last["command"][-1, 1], last["command_rate"][-1, 0],
                                      last["command_rate"][-1, 1]])
        series.update({"layer": list(range(len(active.addresses))), "phi": [float("{:.6g}".format(v)) for v in
                                                                              active.basis],
                       "address": [int(a) for a in active.addresses]})
        units.update({"layer": "", "phi": "", "address": ""})
        views["cmac_cells"] = line_view("CMAC active cells", [curve("phi", "ξ_j", ""),
                                                               curve("address", "a_j", "", "right")],
                                        x="layer", x_label="layer j", x_unit="", marker=None,
                                        caption="At the end of the run, each layer's one active cell: its basis "
                                                "value ξ_j and its hashed address a_j (right axis).")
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
            "meshcat": export_scene(base_tracking_scene(robot, trace)),
            "views": views, "default_views": ["3d", "metrics", "errors", "path"]}
