"""What a ``team_transport`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`; the top-down view's
spec: :func:`mmlab.viz.topdown.topdown_view`).

The top-down view draws the team, the plate, each robot's commanded force split into the part that moves the
payload (solid) and the internal part (dashed), the communication graph between the bases' look-ahead points with
its delay, and the payload's path against its reference.  Plots: each robot's force, the internal forces, the
object error, the bases' look-ahead velocities and their disagreement, the payload estimates.  No physics here:
the moving part is the commanded force minus its internal part, both recorded by the run.
"""
from __future__ import annotations

import numpy as np

from ..model.planar_manipulator import object_point
from .meshcat import scene_to_meshcat
from .scene import planar_pair_scene
from .topdown import BEAM_COLOR, robot_color, topdown_view
from .views import SERIES_DECIMALS, curve, line_view, run_notes, value_item

ENGINE_LABELS = {"pymunk": "pymunk", "lab": "lab model"}
REFERENCE_COLOR = "#d1495b"
METRIC_LABELS = {
    "object_error_max": ("largest payload position error", "m"),
    "object_error_rms": ("RMS payload position error", "m"),
    "heading_error_max": ("largest payload heading error", "rad"),
    "force_rms_ratio": ("largest over smallest robot's RMS force", ""),
    "force_correlation": ("lowest correlation between two robots' forces", ""),
    "internal_rms_command": ("RMS internal force (commanded)", "N"),
    "internal_rms_measured": ("RMS internal force (at the grasps)", "N"),
    "velocity_disagreement_max": ("largest base velocity disagreement", "m/s"),
    "velocity_disagreement_end": ("base velocity disagreement at the end", "m/s"),
    "base_error_max": ("largest base formation error", "m"),
}


def _padded(array, n):
    array = np.asarray(array, dtype=float)
    if len(array) >= n:
        return array[:n]
    return np.concatenate((array, np.repeat(array[-1:], n - len(array), axis=0)))


def _norms(vectors):
    return np.round(np.linalg.norm(np.asarray(vectors, dtype=float), axis=-1), SERIES_DECIMALS).tolist()


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The team and its payload: the top-down view, the 3D scene, forces, internal forces, errors, consensus."""
    s, m, d = trace.series, trace.metrics, trace.details
    params = trace.params
    name = ENGINE_LABELS[d["engine"]]
    n = len(d["grasp_points"])
    count = len(s["t"])
    series, units = trace.flat_columns(SERIES_DECIMALS)
    for k in range(n):
        for key, source in (("force_norm_{}", "force_{}"), ("internal_norm_{}", "internal_command_{}"),
                            ("grasp_force_norm_{}", "grasp_force_{}"), ("internal_measured_norm_{}", "internal_{}")):
            series[key.format(k)] = _norms(s[source.format(k)])
            units[key.format(k)] = "N"
    series["error_norm"] = [float("{:.6g}".format(v)) for v in np.hypot(s["error"][:, 0], s["error"][:, 1])]
    series["disagreement"] = np.round(s["disagreement"], SERIES_DECIMALS).tolist()
    units.update({"error_norm": "m", "disagreement": "m/s"})

    robots, arrows, trails = [], [], []
    for k in range(n):
        color = robot_color(k)
        q = s["q_{}".format(k)]
        robots.append({"name": "robot {}".format(k), "color": color, "q": q, "params": params})
        grasp = object_point(s["payload"], d["grasp_points"][k])  # the pin on the plate, over time
        internal = s["internal_command_{}".format(k)]
        arrows.append({"name": "robot {}".format(k), "color": color, "unit": "N", "at": grasp,
                       "vector": s["force_{}".format(k)] - internal, "moment": None, "scale": None,
                       "group": "moving part"})
        arrows.append({"name": "robot {}".format(k), "color": color, "unit": "N", "at": grasp,
                       "vector": internal, "moment": None, "scale": None, "style": "dashed",
                       "group": "internal part"})
        trails.append({"name": "robot {}'s look-ahead point".format(k), "color": color, "dash": None,
                       "points": s["look_ahead_{}".format(k)]})
    trails.append({"name": "payload reference", "color": REFERENCE_COLOR, "dash": [6, 4],
                   "points": s["reference"][:, :2]})
    trails.append({"name": "payload centre", "color": BEAM_COLOR, "dash": [2, 3], "points": s["payload"][:, :2]})
    edges = [{"from": j, "to": i, "weight": w, "delay": d["delay"]}
             for i, row in enumerate(d["adjacency"]) for j, w in enumerate(row) if w > 0.0]
    graph = {"edges": edges, "anchor": "look_ahead",
             "points": np.stack([s["look_ahead_{}".format(k)] for k in range(n)], axis=1)}
    ghosts, views = [], {}
    compare = d.get("compare")
    if compare is not None:
        other = ENGINE_LABELS[compare["engine"]]
        ghosts.append({"name": "{}'s payload".format(other), "color": "#555555",
                       "pose": _padded(compare["payload"], count)})
        k = min(count, len(compare["t"]))
        diff = np.hypot(*(compare["payload"][:k, :2] - s["payload"][:k, :2]).T)
        series["t_compare"] = np.round(compare["t"][:k], SERIES_DECIMALS).tolist()
        series["payload_difference"] = [float("{:.6g}".format(v)) for v in diff]
        units.update({"t_compare": "s", "payload_difference": "m"})
        views["compare"] = line_view("The two engines' payloads", [
            curve("payload_difference", "|payload position difference|", "m")], x="t_compare", log=True,
            caption="How far the payload of the {} and that of the {} part, on a log scale.".format(name, other))
    else:
        views["compare"] = {"type": "values", "title": "The payload in both engines", "items": [value_item(
            "no_compare", "no second engine in this run (simulation.compare_engine: none; drawn by the {})".format(
                name), None)]}
    pay = d["payload"]
    views["topdown"] = topdown_view(
        "{} robots carry the payload, seen from above ({})".format(n, name),
        ("Each robot's commanded force on the plate, split into the part that moves it (solid) and the internal "
         "part (dashed); the bases' communication graph (delay {:g} s); drawn by {}{}.").format(
            d["delay"], name, "; the outline is the {}'s payload".format(ENGINE_LABELS[compare["engine"]])
            if compare else ""),
        s["t"], robots, {"pose": s["payload"], "length": pay["side"], "width": pay["side"], "name": "plate"},
        arrows=arrows, trails=trails, ghosts=ghosts, graph=graph)
    scene = planar_pair_scene(params, s["t"], [s["q_{}".format(k)] for k in range(n)], s["payload"], pay["side"],
                              pay["side"], names=["robot{}".format(k) for k in range(n)])
    views["3d"] = {"type": "meshcat", "caption": "The team and its payload ({}).".format(name)}
    by = "drawn by the {}".format(name)
    views.update({
        "forces": line_view("Commanded forces |u_k|", [
            curve("force_norm_{}".format(k), "|u_{}|".format(k), "N") for k in range(n)],
            caption="The size of each robot's commanded force on the plate; {}.".format(by)),
        "forces_x": line_view("Commanded forces along x", [
            curve("ux_{}".format(k), "u_x robot {}".format(k), "N") for k in range(n)],
            caption="Each robot's commanded force along x; {}.".format(by)),
        "internal": line_view("Internal forces", [
            curve("internal_norm_{}".format(k), "|F_int,{}|".format(k), "N") for k in range(n)],
            caption="The part of each robot's commanded force that does not move the payload (it squeezes or "
                    "stretches it); {}.".format(by)),
        "grasp_forces": line_view("Grasp forces", [
            curve("grasp_force_norm_{}".format(k), "|f_{}|".format(k), "N") for k in range(n)],
            caption="The forces at the grasps as the engine measures them; {}.".format(by)),
        "error": line_view("Payload tracking error", [
            curve("error_norm", "|e| position", "m"), curve("e_phi", "e heading", "rad", "right")],
            caption="The payload's position error |e| and heading error (right axis); {}.".format(by)),
        "velocities": line_view("Look-ahead velocities", [
            curve("Vpx_{}".format(k), "V_x robot {}".format(k), "m/s") for k in range(n)],
            caption="Each base's look-ahead velocity along x; {}.".format(by)),
        "consensus": line_view("Consensus of the bases", [
            curve("disagreement", "disagreement", "m/s")], log=True,
            caption="How far the bases are from agreeing, max_k |V_k − mean V|, on a log scale; {}.".format(by)),
        "estimate": line_view("Payload estimates", [
            curve("m_o_hat", "m_o estimate", "kg"), curve("I_o_hat", "I_o estimate", "kg m^2", "right")],
            caption="The estimates of the payload's mass m_o and inertia I_o (right axis); {}.".format(by)),
    })

    def item(key, label, unit=""):
        return value_item(key, "{} ({})".format(label, name), m.get(key), unit)

    items = [item(key, label, unit) for key, (label, unit) in METRIC_LABELS.items()]
    items += [item("force_peak", "largest grasp force", "N"), item("torque_peak", "largest torque", "N m"),
              item("grasp_residual_max", "largest grasp residual", "m")]
    if compare is not None:
        both = "{} against {}".format(name, ENGINE_LABELS[compare["engine"]])
        items += [value_item("compare_payload_max", "largest payload position difference ({})".format(both),
                             m.get("compare_payload_max"), "m"),
                  value_item("compare_force_max", "largest grasp force difference ({})".format(both),
                             m.get("compare_force_max"), "N")]
    views["metrics"] = {"type": "values", "title": "Result ({})".format(name), "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "notes": run_notes(m),
            "meshcat": export_scene(scene), "views": views,
            "default_views": ["topdown", "metrics", "forces", "internal"]}
